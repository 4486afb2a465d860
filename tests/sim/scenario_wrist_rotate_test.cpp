// wrist-rotate: the bar's angle from hanging at which it slips in the grasp against the oracle's
// ellipse, both shapes, two grip forces each.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <optional>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

class WristRotateOnset
    : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(WristRotateOnset, AngleOnTheOraclesEllipse) {
  auto [shape, grip] = GetParam();
  sim::ScenarioOptions o = scenario(sim::Scenario::wrist_rotate, shape);
  o.grip_force = grip;
  o.offset = 0.02;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped) << "the bar was held up to horizontal";
  const std::optional<double> onset = oracle::wrist_rotate_onset_angle(
      oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, *o.offset, grip);
  ASSERT_TRUE(onset.has_value());
  EXPECT_NEAR(outcome_of<sim::WristRotateOutcome>(r).predicted.onset_angle_rad.value() / *onset, 1.0, 1e-7);
  const double measured = onset_angle(r);
  EXPECT_LT(measured, 0.5 * std::numbers::pi);
  std::printf("wrist-rotate %s %g N: measured / oracle - 1 = %+.4f %%\n", models::to_string(shape).data(),
              grip, 100.0 * (measured / *onset - 1.0));
  // Measured (slow final turn at 0.02 rad/s, the wrist's angular acceleration bounded; 10
  // iterations with the joint coupling): hemicylinder +0.34 % (3 N), +0.31 % (4 N); hemisphere
  // +0.58 % (4 N), +0.32 % (8 N): the bar's overshoot past theta* (scenario_wrist_rotate.cpp).
  // Bounded at three times each shape's largest: 1.0 % and 1.7 %.
  const double bound = shape == models::FingertipShape::hemicylinder ? 0.010 : 0.017;
  EXPECT_NEAR(measured / *onset, 1.0, bound) << "measured " << measured << " rad, oracle " << *onset << " rad";
}

// Grip forces between each shape's release onset (1.23 N) and pivot onset (hemicylinder 4.96 N,
// hemisphere 10.7 N for the default 0.2 kg bar at e = 20 mm), so that the bar slips before
// horizontal; theta* from 15 degrees (hemisphere, 4 N) to 53 degrees (hemicylinder, 4 N).
INSTANTIATE_TEST_SUITE_P(Hemicylinder, WristRotateOnset,
                         ::testing::Combine(::testing::Values(models::FingertipShape::hemicylinder),
                                            ::testing::Values(3.0, 4.0)));
INSTANTIATE_TEST_SUITE_P(Hemisphere, WristRotateOnset,
                         ::testing::Combine(::testing::Values(models::FingertipShape::hemisphere),
                                            ::testing::Values(4.0, 8.0)));

}  // namespace
}  // namespace softfinger::test

namespace softfinger::test {
namespace {

// wrist-rotate held at a wrist angle (--wrist-angle): held a margin below the oracle's theta*,
// slipped a margin above it, each predicted so, with the prediction the oracle's theta*.
class WristAngleHold : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

constexpr double kDegrees = 180.0 / std::numbers::pi;
// Measured (hemicylinder 3 N, theta* 0.6013 rad; hemisphere 4 N, 0.2611 rad): 0.002 rad below
// theta* both hold with no turn in the grasp; above it the bar slips back and sticks again, turned
// by twice the excess (0.0041 rad at +0.002, 0.0092 at +0.005), so it counts as slipped only once
// that passes kGrossTurn (0.01 rad): from +0.006 rad (hemisphere) and +0.007 rad (hemicylinder).
// The margin is three times the larger.
constexpr double kWristAngleMargin = 0.02;  // rad

TEST_P(WristAngleHold, HoldsBelowThePredictedAngleAndSlipsAbove) {
  auto [shape, grip] = GetParam();
  sim::ScenarioOptions o = scenario(sim::Scenario::wrist_rotate, shape);
  o.grip_force = grip;
  o.offset = 0.02;
  const std::optional<double> onset = oracle::wrist_rotate_onset_angle(
      oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, *o.offset, grip);
  ASSERT_TRUE(onset.has_value());
  for (const double side : {-1.0, 1.0}) {
    o.wrist_angle_deg = kDegrees * (*onset + side * kWristAngleMargin);
    const sim::ScenarioResult r = sim::run_scenario(o);
    const sim::WristRotateOutcome& outcome = outcome_of<sim::WristRotateOutcome>(r);
    const bool above = side > 0.0;
    EXPECT_NEAR(outcome.predicted.onset_angle_rad.value() / *onset, 1.0, 1e-7);
    ASSERT_TRUE(outcome.predicted.slips.has_value());
    EXPECT_EQ(*outcome.predicted.slips, above);
    EXPECT_EQ(r.slipped, above) << *o.wrist_angle_deg << " deg, theta* " << kDegrees * *onset << " deg, bar turned "
                                << outcome.measured.turn_rad << " rad in the grasp";
    // The wrist stopped at the angle (or, slipping above it, on the way there).
    EXPECT_LE(outcome.measured.final_angle_rad, *o.wrist_angle_deg / kDegrees + 1e-12);
    if (!above) {
      EXPECT_NEAR(outcome.measured.final_angle_rad * kDegrees, *o.wrist_angle_deg, 1e-9);
    }
    std::printf("wrist angle %s %g N at theta* %+g rad: slipped %d, turn in the grasp %.4g rad\n",
                models::to_string(shape).data(), grip, side * kWristAngleMargin, int(r.slipped),
                outcome.measured.turn_rad);
  }
}

INSTANTIATE_TEST_SUITE_P(BothShapes, WristAngleHold,
                         ::testing::Values(std::tuple{models::FingertipShape::hemicylinder, 3.0},
                                           std::tuple{models::FingertipShape::hemisphere, 4.0}));

}  // namespace
}  // namespace softfinger::test
