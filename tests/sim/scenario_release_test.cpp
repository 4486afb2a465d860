// release: grip force at slip onset against the oracle's m g / (2 mu), both shapes, two masses;
// determinism; bad input.
#include <gtest/gtest.h>

#include <cstdio>


#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

class ReleaseOnset : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(ReleaseOnset, GripForceAtSlipOnTheOraclesOnset) {
  auto [shape, mass] = GetParam();
  sim::ScenarioOptions o = scenario(sim::Scenario::release, shape);
  o.mass = mass;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped) << "no onset found";
  // The oracle: m g / (2 mu) from the option's mass and the URDF's mu.
  const double onset = oracle::release_onset_grip_force(oracle_mass(o), oracle_fingertip(o).mu);
  // The library predicts from the loaded body's mass, a float in Bullet: 6e-8 of rounding.
  EXPECT_NEAR(outcome_of<sim::ReleaseOutcome>(r).predicted.onset_grip_force_N / onset, 1.0, 1e-7);
  const double measured = onset_force(r);
  std::printf("release %s %g kg: measured / oracle - 1 = %+.4f %%\n", models::to_string(shape).data(), mass,
              100.0 * (measured / onset - 1.0));
  // Measured (10 solver iterations with the joint coupling, dt 1 ms): -0.109 % for both shapes and
  // masses, the same to 5e-6 in every case: the detection lag of the ramp (scenario_scene.hpp).
  // Bounded at 0.33 %, three times that.
  EXPECT_NEAR(measured / onset, 1.0, 0.0033) << "measured " << measured << " N, oracle " << onset << " N";
}

INSTANTIATE_TEST_SUITE_P(BothShapesTwoMasses, ReleaseOnset,
                         ::testing::Combine(::testing::ValuesIn(kShapes),
                                            ::testing::Values(0.15, 0.3)));

TEST(Release, IsDeterministic) {
  const sim::ScenarioOptions o =
      scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  const sim::ScenarioResult a = sim::run_scenario(o), b = sim::run_scenario(o);
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_EQ(onset_force(a), onset_force(b));
  EXPECT_EQ(outcome_of<sim::ReleaseOutcome>(a).measured.slide_m, outcome_of<sim::ReleaseOutcome>(b).measured.slide_m);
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
