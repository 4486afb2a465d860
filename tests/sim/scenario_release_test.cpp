// release: grip force at slip onset against m g / (2 mu) (within 1 %), both shapes, two
// masses; determinism; bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

class ReleaseOnset : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(ReleaseOnset, GripForceAtSlipWithinOnePercentOfModel) {
  auto [shape, mass] = GetParam();
  sim::ScenarioOptions o = scenario(sim::Scenario::release, shape);
  o.mass = mass;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped) << "no onset found";
  const double predicted = value(r.predicted, "onset_grip_force");
  // The prediction, recomputed here from the definition: m g / (2 mu).
  EXPECT_NEAR(predicted, mass * sim::kGravity / (2.0 * r.fingertip.mu), 1e-6 * predicted);
  const double measured = value(r.measured, "onset_grip_force");
  // Release within 1 %. Measured (10 solver iterations with the joint coupling, dt 1 ms): -0.11 %
  // for both shapes and masses; the detection lag of the ramp is ~0.1 % (scenario_scene.hpp).
  // At 100 iterations without the coupling it was +0.04 to +0.18 %.
  EXPECT_NEAR(measured / predicted, 1.0, 0.01)
      << "measured " << measured << " N, predicted " << predicted << " N";
}

INSTANTIATE_TEST_SUITE_P(BothShapesTwoMasses, ReleaseOnset,
                         ::testing::Combine(::testing::ValuesIn(kShapes),
                                            ::testing::Values(0.15, 0.3)));

TEST(Release, IsDeterministic) {
  const sim::ScenarioOptions o =
      scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  const sim::ScenarioResult a = sim::run_scenario(o), b = sim::run_scenario(o);
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_EQ(value(a.measured, "onset_grip_force"), value(b.measured, "onset_grip_force"));
  EXPECT_EQ(value(a.measured, "slide_m"), value(b.measured, "slide_m"));
}

TEST(Release, RefusesBadInputNamingTheOption) {
  sim::ScenarioOptions o = scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  o.mass = -1.0;
  EXPECT_THROW(
      try { sim::run_scenario(o); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--mass"), std::string::npos) << e.what();
        throw;
      },
      std::invalid_argument);
  o.mass.reset();
  o.grip_force = -2.0;
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);
  o.grip_force = 50.0;  // beyond the gripper's <limit effort> of 20 N
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);
  o.grip_force.reset();
  o.offset = 0.01;  // the box has no offset
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);
  o.offset.reset();
  o.gripper_urdf = std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf/malformed.urdf";
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);
}

TEST(ScenarioNames, ParseAndRefuse) {
  EXPECT_EQ(sim::parse_scenario("wrist-rotate", "--scenario"), sim::Scenario::wrist_rotate);
  EXPECT_THROW(sim::parse_scenario("juggle", "--scenario"), std::invalid_argument);
  EXPECT_THROW(sim::parse_grasp_object("sphere", "--object"), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::test
