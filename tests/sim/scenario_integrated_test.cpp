// The gripper scenarios with fingertips on the integrated limit surface: pivot and wrist-rotate
// onsets against the integrated surface's own prediction, both shapes, with the ellipse's
// prediction next to it. The test checks the library's prediction against the oracle
// (tests/oracle/soft_finger_oracle.hpp: the surface by its own integration, from the URDF files'
// fingertip and mass), then the measurement against the prediction.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

sim::ScenarioResult run_integrated(sim::Scenario kind, models::FingertipShape shape,
                                   std::optional<double> offset = std::nullopt,
                                   std::optional<double> grip_force = std::nullopt) {
  sim::ScenarioOptions o = scenario(kind, shape);
  o.offset = offset;
  o.grip_force = grip_force;
  o.limit_surface = models::LimitSurfaceKind::integrated;
  return sim::run_scenario(o);
}

// The oracle's level of one patch's load on the integrated surface at grip force N: half the
// weight at `angle_from_axis` from the hemicylinder's axis, and the moment.
double oracle_level(const sim::ScenarioOptions& o, double grip_force, double angle_from_axis, double moment) {
  const double half_weight = 0.5 * oracle_mass(o) * oracle::kGravity;
  return oracle::integrated_level(oracle::patch_at(oracle_fingertip(o), grip_force),
                                  half_weight * std::cos(angle_from_axis),
                                  half_weight * std::sin(angle_from_axis), moment);
}

sim::ScenarioOptions integrated_options(sim::Scenario kind, models::FingertipShape shape) {
  sim::ScenarioOptions o = scenario(kind, shape);
  o.limit_surface = models::LimitSurfaceKind::integrated;
  return o;
}

class IntegratedPivot : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(IntegratedPivot, GripForceAtOnsetOnTheIntegratedSurface) {
  auto [shape, offset] = GetParam();
  const sim::ScenarioResult r = run_integrated(sim::Scenario::pivot, shape, offset);
  ASSERT_TRUE(r.slipped) << "no onset found";
  EXPECT_EQ(r.fingertip.limit_surface, models::LimitSurfaceKind::integrated);
  const sim::PivotPrediction& prediction = outcome_of<sim::PivotOutcome>(r).predicted;
  const double predicted = prediction.onset_grip_force_N;
  EXPECT_EQ(predicted, prediction.onset_grip_force_integrated_N);
  // The gripper holds the bar with its axis vertical: the weight along the hemicylinder's axis.
  const double angle = prediction.load_angle_from_axis_rad;
  if (shape == models::FingertipShape::hemicylinder) {
    EXPECT_NEAR(angle, 0.0, 1e-9);
  }
  // The oracle: the gripper holds the bar with the hemicylinder's axis vertical (the weight along
  // it, checked above); the disc is the same in every direction.
  const double W = oracle_mass(integrated_options(sim::Scenario::pivot, shape)) * oracle::kGravity;
  EXPECT_NEAR(oracle_level(integrated_options(sim::Scenario::pivot, shape), predicted, 0.0, 0.5 * W * offset),
              1.0, 1e-6);
  const double measured = onset_force(r);
  // Measured (10 iterations with the joint coupling): hemicylinder -0.18 % (20 mm), -0.13 % (30 mm),
  // hemisphere +0.015 % (20 mm), +0.057 % (30 mm). Bounded at about three times each shape's
  // largest: 0.55 % and 0.17 %.
  EXPECT_NEAR(measured / predicted, 1.0, shape == models::FingertipShape::hemicylinder ? 0.0055 : 0.0017)
      << "measured " << measured << " N, predicted " << predicted << " N (ellipse "
      << prediction.onset_grip_force_ellipse_N << " N)";
}

INSTANTIATE_TEST_SUITE_P(BothShapesTwoOffsets, IntegratedPivot,
                         ::testing::Combine(::testing::ValuesIn(kShapes), ::testing::Values(0.02, 0.03)));

// Without a moment (release, hold) both surfaces end at the same force limit mu N: one prediction,
// and the integrated fingertips release there and hold without creep as the ellipse's do.
// Measured: release -0.11 % for both shapes; hold utilisation within 1e-6 of m g / (2 mu N) with
// the object still (slide below 1e-16 m).
TEST(IntegratedWithoutMoment, ReleaseAtTheForceLimitAndHoldStill) {
  for (const models::FingertipShape shape : kShapes) {
    SCOPED_TRACE(std::string(models::to_string(shape)));
    const sim::ScenarioResult release = run_integrated(sim::Scenario::release, shape);
    ASSERT_TRUE(release.slipped);
    const sim::ReleasePrediction& prediction = outcome_of<sim::ReleaseOutcome>(release).predicted;
    const double predicted = prediction.onset_grip_force_N;
    EXPECT_EQ(predicted, prediction.onset_grip_force_ellipse_N);
    EXPECT_EQ(predicted, prediction.onset_grip_force_integrated_N);
    EXPECT_NEAR(onset_force(release) / predicted, 1.0, 0.0033);
    const sim::ScenarioResult hold = run_integrated(sim::Scenario::hold, shape);
    EXPECT_FALSE(hold.slipped);
    ASSERT_TRUE(hold.ratio.has_value());
    EXPECT_NEAR(*hold.ratio, 1.0, 1e-4);
    EXPECT_LT(hold_measurement(hold).slide_m, 1e-9);
  }
}

class IntegratedWristRotate
    : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(IntegratedWristRotate, AngleAtOnsetOnTheIntegratedSurfaceNotTheEllipse) {
  auto [shape, grip] = GetParam();
  const double offset = 0.02;
  const sim::ScenarioResult r = run_integrated(sim::Scenario::wrist_rotate, shape, offset, grip);
  ASSERT_TRUE(r.slipped) << "the bar was held up to horizontal";
  const sim::WristRotatePrediction& prediction = outcome_of<sim::WristRotateOutcome>(r).predicted;
  ASSERT_TRUE(prediction.onset_angle_rad && prediction.onset_angle_ellipse_rad);
  const double predicted = *prediction.onset_angle_rad;
  const double on_ellipse = *prediction.onset_angle_ellipse_rad;
  EXPECT_EQ(prediction.onset_angle_rad, prediction.onset_angle_integrated_rad);
  // Hanging, the weight is across the hemicylinder's axis; it turns with the wrist towards the axis.
  const double hanging = prediction.load_angle_from_axis_hanging_rad;
  if (shape == models::FingertipShape::hemicylinder) {
    EXPECT_NEAR(hanging, 0.5 * M_PI, 1e-9);
  }
  // The oracle: hanging, the weight is across the hemicylinder's axis (checked above), and it
  // turns towards the axis with the wrist.
  const sim::ScenarioOptions o = integrated_options(sim::Scenario::wrist_rotate, shape);
  const double W = oracle_mass(o) * oracle::kGravity;
  EXPECT_NEAR(oracle_level(o, grip, 0.5 * M_PI - predicted, 0.5 * W * offset * std::sin(predicted)), 1.0, 1e-6);
  const double measured = onset_angle(r);
  // Measured: hemicylinder +0.40 % (3 N), +0.37 % (4 N); hemisphere +0.59 % (4 N), +0.32 % (8 N),
  // the bar's overshoot past theta* as with the ellipse (scenario_wrist_rotate.cpp). Bounded at
  // three times each shape's largest: 1.2 % and 1.8 %.
  EXPECT_NEAR(measured / predicted, 1.0, shape == models::FingertipShape::hemicylinder ? 0.012 : 0.018)
      << "measured " << measured << " rad, predicted " << predicted << " rad (ellipse " << on_ellipse << ")";
  // Where the two surfaces differ by more than 1.5 % (the hemicylinder at 3 N: the ellipse's
  // angle is 6 % larger), the grasp follows the integrated one.
  if (std::abs(on_ellipse / predicted - 1.0) > 0.015) {
    EXPECT_LT(std::abs(measured / predicted - 1.0), std::abs(measured / on_ellipse - 1.0));
  }
}

INSTANTIATE_TEST_SUITE_P(Hemicylinder, IntegratedWristRotate,
                         ::testing::Combine(::testing::Values(models::FingertipShape::hemicylinder),
                                            ::testing::Values(3.0, 4.0)));
INSTANTIATE_TEST_SUITE_P(Hemisphere, IntegratedWristRotate,
                         ::testing::Combine(::testing::Values(models::FingertipShape::hemisphere),
                                            ::testing::Values(4.0, 8.0)));

}  // namespace
}  // namespace softfinger::test
