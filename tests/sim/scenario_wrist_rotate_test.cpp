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
