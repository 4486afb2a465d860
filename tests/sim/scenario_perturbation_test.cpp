// Perturbed grasps (scenarios.hpp, Perturbed grasps): the object shifted and turned in the grasp,
// its onset against the oracle's prediction for the perturbed geometry, worked out here from the
// test's own inputs (the offset, the shift, the turn) and the URDF files' values; never from the
// scene's or the result's numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

constexpr double kOffset = 0.02;  // m, the bar's centre of mass from the grip point

sim::ScenarioResult run(sim::Scenario kind, models::FingertipShape shape, std::optional<double> offset,
                        const sim::GraspPerturbation& grasp, std::optional<double> grip_force = std::nullopt) {
  sim::ScenarioOptions o = scenario(kind, shape);
  o.offset = offset;
  o.grasp = grasp;
  o.grip_force = grip_force;
  return sim::run_scenario(o);
}

double oracle_pivot_onset(models::FingertipShape shape, double arm) {
  const sim::ScenarioOptions o = scenario(sim::Scenario::pivot, shape);
  return oracle::pivot_onset_grip_force(oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, arm);
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

class PerturbedPivot : public ::testing::TestWithParam<models::FingertipShape> {};

// The bar shifted by dx along its axis is gripped dx further from its centre of mass: it slips
// where the unperturbed bar gripped at the offset e + dx does (same weight, arm and inertia about
// the centre of mass; only the bar's geometry sits dx further along, which the 300 mm bar's
// contact does not see).
TEST_P(PerturbedPivot, AShiftAlongTheBarIsAnOffset) {
  const models::FingertipShape shape = GetParam();
  for (const double shift : {0.01, -0.005}) {
    const sim::ScenarioResult shifted = run(sim::Scenario::pivot, shape, kOffset, {.shift_x = shift});
    const sim::ScenarioResult moved = run(sim::Scenario::pivot, shape, kOffset + shift, {});
    ASSERT_TRUE(shifted.slipped && moved.slipped) << "no onset found at " << shift;
    EXPECT_NEAR(outcome_of<sim::PivotOutcome>(shifted).predicted.onset_grip_force_N /
                    oracle_pivot_onset(shape, kOffset + shift),
                1.0, 1e-7);
    const double difference = onset_force(shifted) / onset_force(moved) - 1.0;
    std::printf("pivot %s shift %g: shifted / offset e + dx - 1 = %+.2e\n", models::to_string(shape).data(), shift,
                difference);
    // Measured: hemicylinder 0 (10 mm) and -2.3e-4 (-5 mm), eight steps of the slow ramp (with the
    // ramp's intermediate band: before it +3.0e-5 and -6.0e-5); hemisphere 0 at both. Bounded at
    // 7e-4, about three times the largest. (At +5 mm the
    // hemicylinder's two differ by 2.0e-3: the unshifted bar at 25 mm stick-slips just before its
    // onset, -0.16 % from the oracle against the shifted bar's +0.04 %, both inside pivot's own
    // bound of 0.55 %.)
    EXPECT_NEAR(difference, 0.0, 7e-4);
  }
}

// The bar turned by phi about the grip axis: its centre of mass is e cos(phi) from the grip point
// horizontally, and the onset is the oracle's at that arm, within pivot's own bounds (PivotOnset).
TEST_P(PerturbedPivot, ATurnShortensTheArmToECosPhi) {
  const models::FingertipShape shape = GetParam();
  for (const double degrees : {25.0, -25.0}) {
    const sim::ScenarioResult r = run(sim::Scenario::pivot, shape, kOffset, {.angle_deg = degrees});
    ASSERT_TRUE(r.slipped) << "no onset found at " << degrees << " deg";
    const double onset = oracle_pivot_onset(shape, kOffset * std::cos(radians(degrees)));
    EXPECT_NEAR(outcome_of<sim::PivotOutcome>(r).predicted.onset_grip_force_N / onset, 1.0, 1e-7);
    const double error = onset_force(r) / onset - 1.0;
    std::printf("pivot %s turned %g deg: measured / oracle - 1 = %+.4f %%\n", models::to_string(shape).data(), degrees,
                100.0 * error);
    // Measured: hemicylinder -0.160 % (+25 deg), -0.131 % (-25 deg); hemisphere -0.012 %, +0.028 %:
    // as the unturned bar (PivotOnset), and bounded as it is, at 0.55 % and 0.17 %.
    const double bound = shape == models::FingertipShape::hemicylinder ? 0.0055 : 0.0017;
    EXPECT_NEAR(error, 0.0, bound) << "measured " << onset_force(r) << " N, oracle " << onset << " N";
  }
}

INSTANTIATE_TEST_SUITE_P(BothShapes, PerturbedPivot, ::testing::ValuesIn(kShapes));

// wrist-rotate with the bar shifted by dz across its axis and turned by phi: the centre of mass is
// r = |(e, dz)| from the grip point and atan(dz / e) ahead of the bar's axis, so the bar (whose own
// angle the scenario measures) slips atan(dz / e) before its angle reaches the oracle's theta*
// for an arm r; the turn phi moves the wrist's angle at slip, not the bar's.
TEST(PerturbedWristRotate, TheBarSlipsAtItsOwnAngleForTheShiftedCentreOfMass) {
  constexpr double kShiftZ = 0.005, kTurn = 10.0, kGrip = 4.0;
  const models::FingertipShape shape = models::FingertipShape::hemicylinder;
  const sim::ScenarioResult r =
      run(sim::Scenario::wrist_rotate, shape, kOffset, {.shift_z = kShiftZ, .angle_deg = kTurn}, kGrip);
  ASSERT_TRUE(r.slipped) << "the bar was held up to horizontal";
  const sim::ScenarioOptions o = scenario(sim::Scenario::wrist_rotate, shape);
  const std::optional<double> theta = oracle::wrist_rotate_onset_angle(
      oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, std::hypot(kOffset, kShiftZ), kGrip);
  ASSERT_TRUE(theta.has_value());
  const double onset = *theta - std::atan2(kShiftZ, kOffset);
  EXPECT_NEAR(outcome_of<sim::WristRotateOutcome>(r).predicted.onset_angle_rad.value() / onset, 1.0, 1e-7);
  const double error = onset_angle(r) / onset - 1.0;
  std::printf("wrist-rotate hemicylinder %g N, dz %g, turned %g deg: measured / oracle - 1 = %+.4f %%\n", kGrip,
              kShiftZ, kTurn, 100.0 * error);
  // Measured: +0.43 %, the bar's overshoot past theta* as unperturbed (+0.31 % at 4 N); bounded
  // as wrist-rotate's own for the hemicylinder (WristRotateOnset), at 1.0 %.
  EXPECT_NEAR(error, 0.0, 0.010) << "measured " << onset_angle(r) << " rad, oracle " << onset << " rad";
}

// hold: the box shifted along x carries the moment W dx / 2 per patch, which the prediction (the
// ellipse) adds to the force; the solver's utilisation agrees as it does unshifted.
TEST(PerturbedHold, AShiftedBoxCarriesTheMomentOfItsArm) {
  constexpr double kShift = 0.01, kGrip = 3.0;
  const models::FingertipShape shape = models::FingertipShape::hemicylinder;
  const sim::ScenarioResult r = run(sim::Scenario::hold, shape, std::nullopt, {.shift_x = kShift}, kGrip);
  EXPECT_FALSE(r.slipped);
  const sim::ScenarioOptions o = scenario(sim::Scenario::hold, shape);
  const oracle::Fingertip tip = oracle_fingertip(o);
  const double half_weight = 0.5 * oracle_mass(o) * oracle::kGravity;
  const double utilisation = oracle::ellipse_level(oracle::patch_at(tip, kGrip), half_weight, half_weight * kShift);
  EXPECT_NEAR(outcome_of<sim::HoldOutcome>(r).predicted.utilisation / utilisation, 1.0, 1e-6);
  const double error = hold_measurement(r).utilisation / utilisation - 1.0;
  std::printf("hold hemicylinder %g N, dx %g: measured / oracle - 1 = %+.2e\n", kGrip, kShift, error);
  // Measured: -1.0e-7 (unshifted, within 6e-7); bounded at 5e-7, about five times that.
  EXPECT_NEAR(error, 0.0, 5e-7);
}

}  // namespace
}  // namespace softfinger::test
