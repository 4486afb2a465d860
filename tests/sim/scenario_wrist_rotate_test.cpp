// wrist-rotate: the bar's angle from hanging at which it slips in the grasp against the ellipse
// prediction (within 2 %), both shapes, two grip forces each.
#include <gtest/gtest.h>

#include <numbers>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

class WristRotateOnset
    : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(WristRotateOnset, AngleWithinTwoPercentOfEllipse) {
  auto [shape, grip] = GetParam();
  sim::ScenarioOptions o = scenario(sim::Scenario::wrist_rotate, shape);
  o.grip_force = grip;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped) << "the bar was held up to horizontal";
  const double predicted = value(r.predicted, "onset_angle_rad");
  const double measured = value(r.measured, "onset_angle_rad");
  EXPECT_LT(measured, 0.5 * std::numbers::pi);
  // Within 2 %. Measured (slow final turn at 0.02 rad/s, the wrist's angular acceleration
  // bounded; 10 iterations with the joint coupling): hemicylinder +0.37 % (3 N), +0.37 % (4 N);
  // hemisphere +0.58 % (4 N), +0.32 % (8 N).
  // The remaining error is the bar's overshoot past theta* (scenario_wrist_rotate.cpp).
  EXPECT_NEAR(measured / predicted, 1.0, 0.02)
      << "measured " << measured << " rad, predicted " << predicted << " rad";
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
