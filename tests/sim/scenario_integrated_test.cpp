// The gripper scenarios with fingertips on the integrated limit surface: pivot and wrist-rotate
// onsets against the integrated surface's own prediction, both shapes, with the ellipse's
// prediction next to it. The oracle is integration (models::LimitSurface::boundary_along), from the
// URDF's fingertip and the object's weight; the test checks the prediction from its definition
// with its own call of boundary_along.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario_test_support.hpp"
#include "softfinger/models/limit_surface.hpp"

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

// The load of one patch over the integrated surface's radius along it, by integration: the weight
// W / 2 at the angle the scenario reports from the cylinder axis and the moment.
double integrated_level(const sim::ScenarioResult& r, double grip_force, double angle_from_axis,
                        double moment) {
  const sim::PatchCapacity cap = sim::patch_capacity(r.fingertip, r.contact_length, grip_force);
  const bool rectangle = r.fingertip.shape == models::FingertipShape::hemicylinder;
  const models::LimitSurface surface =
      models::LimitSurface::for_shape(r.fingertip.shape, r.fingertip.k, rectangle ? cap.beta : 1.0);
  const double f = 0.5 * r.mass * sim::kGravity / cap.force_limit;
  const models::Wrench q{f * std::cos(angle_from_axis), f * std::sin(angle_from_axis),
                         moment / (cap.half_width * cap.force_limit)};
  const models::Wrench w = surface.boundary_along(q);
  return std::sqrt((q.fx * q.fx + q.fy * q.fy + q.mz * q.mz) / (w.fx * w.fx + w.fy * w.fy + w.mz * w.mz));
}

class IntegratedPivot : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(IntegratedPivot, GripForceAtOnsetOnTheIntegratedSurface) {
  auto [shape, offset] = GetParam();
  const sim::ScenarioResult r = run_integrated(sim::Scenario::pivot, shape, offset);
  ASSERT_TRUE(r.slipped) << "no onset found";
  EXPECT_EQ(r.fingertip.limit_surface, models::LimitSurfaceKind::integrated);
  const double predicted = value(r.predicted, "onset_grip_force");
  EXPECT_EQ(predicted, value(r.predicted, "onset_grip_force_integrated"));
  // The gripper holds the bar with its axis vertical: the weight along the hemicylinder's axis.
  const double angle = value(r.predicted, "load_angle_from_axis_rad");
  if (shape == models::FingertipShape::hemicylinder) {
    EXPECT_NEAR(angle, 0.0, 1e-9);
  }
  const double W = r.mass * sim::kGravity;
  EXPECT_NEAR(integrated_level(r, predicted, angle, 0.5 * W * offset), 1.0, 1e-7);
  const double measured = value(r.measured, "onset_grip_force");
  // Measured (10 iterations with the joint coupling): hemicylinder -0.18 % (20 mm), -0.13 % (30 mm),
  // hemisphere +0.015 % (20 mm), +0.057 % (30 mm).
  EXPECT_NEAR(measured / predicted, 1.0, 0.006)
      << "measured " << measured << " N, predicted " << predicted << " N (ellipse "
      << value(r.predicted, "onset_grip_force_ellipse") << " N)";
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
    const double predicted = value(release.predicted, "onset_grip_force");
    EXPECT_EQ(predicted, value(release.predicted, "onset_grip_force_ellipse"));
    EXPECT_EQ(predicted, value(release.predicted, "onset_grip_force_integrated"));
    EXPECT_NEAR(value(release.measured, "onset_grip_force") / predicted, 1.0, 0.004);
    const sim::ScenarioResult hold = run_integrated(sim::Scenario::hold, shape);
    EXPECT_FALSE(hold.slipped);
    ASSERT_TRUE(hold.ratio.has_value());
    EXPECT_NEAR(*hold.ratio, 1.0, 1e-4);
    EXPECT_LT(value(hold.measured, "slide_m"), 1e-9);
  }
}

class IntegratedWristRotate
    : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(IntegratedWristRotate, AngleAtOnsetOnTheIntegratedSurfaceNotTheEllipse) {
  auto [shape, grip] = GetParam();
  const double offset = 0.02;
  const sim::ScenarioResult r = run_integrated(sim::Scenario::wrist_rotate, shape, offset, grip);
  ASSERT_TRUE(r.slipped) << "the bar was held up to horizontal";
  const double predicted = value(r.predicted, "onset_angle_rad");
  const double on_ellipse = value(r.predicted, "onset_angle_rad_ellipse");
  EXPECT_EQ(predicted, value(r.predicted, "onset_angle_rad_integrated"));
  // Hanging, the weight is across the hemicylinder's axis; it turns with the wrist towards the axis.
  const double hanging = value(r.predicted, "load_angle_from_axis_hanging_rad");
  if (shape == models::FingertipShape::hemicylinder) {
    EXPECT_NEAR(hanging, 0.5 * M_PI, 1e-9);
  }
  const double W = r.mass * sim::kGravity;
  EXPECT_NEAR(integrated_level(r, grip, hanging - predicted, 0.5 * W * offset * std::sin(predicted)), 1.0, 1e-7);
  const double measured = value(r.measured, "onset_angle_rad");
  // Measured: hemicylinder +0.40 % (3 N), +0.37 % (4 N); hemisphere +0.59 % (4 N), +0.32 % (8 N),
  // the bar's overshoot past theta* as with the ellipse (scenario_wrist_rotate.cpp).
  EXPECT_NEAR(measured / predicted, 1.0, 0.015)
      << "measured " << measured << " rad, predicted " << predicted << " rad (ellipse " << on_ellipse << ")";
  // Where the two surfaces differ by more than that tolerance (the hemicylinder at 3 N: the
  // ellipse's angle is 6 % larger), the grasp follows the integrated one.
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
