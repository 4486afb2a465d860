// The scenarios at Bullet's default 10 solver iterations with the solver's joint coupling on
// (SoftFingerSolver::set_joint_coupling): the grasp holds without creep and slips where the model
// says. Tolerances sit a few times above the errors measured at these settings (dt 1 ms), which
// are the same as at 100 iterations (tests/sim/settings_matrix.cpp measures the other settings).
#include <gtest/gtest.h>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

sim::ScenarioOptions at_ten_iterations(sim::Scenario kind, models::FingertipShape shape) {
  sim::ScenarioOptions o = scenario(kind, shape);
  o.solver_iterations = 10;
  o.time_step = 1e-3;
  o.joint_coupling = true;
  return o;
}

class JointCoupling : public ::testing::TestWithParam<models::FingertipShape> {};

TEST_P(JointCoupling, HoldsWithoutCreepAtTenIterations) {
  const sim::ScenarioResult r = sim::run_scenario(at_ten_iterations(sim::Scenario::hold, GetParam()));
  ASSERT_TRUE(r.joint_coupling);
  EXPECT_FALSE(r.slipped);
  // W / (2 mu N) from the input's own values: the hold URDF object's mass is the scenario's.
  const double predicted = value(r.predicted, "utilisation");
  // Measured: -0.0001 % (hemicylinder), -0.0000 % (hemisphere); without the coupling the
  // reported utilisation is 2.9 and 3.3 times the prediction.
  EXPECT_NEAR(value(r.measured, "utilisation") / predicted, 1.0, 2e-3);
  // The limits for "no limit cycle" are 1e-3 rad/s and 1e-4 m/s. Measured: 1.1e-7 rad/s
  // and 4e-9 m/s (hemicylinder), 6e-9 rad/s (hemisphere); without the coupling 0.10 and
  // 6.9 rad/s.
  EXPECT_LT(value(r.measured, "largest_relative_spin_rad_per_s"), 1e-5);
  EXPECT_LT(value(r.measured, "largest_relative_speed_m_per_s"), 1e-6);
}

TEST_P(JointCoupling, ReleaseOnsetAtTenIterations) {
  const sim::ScenarioResult r = sim::run_scenario(at_ten_iterations(sim::Scenario::release, GetParam()));
  ASSERT_TRUE(r.ratio);
  // Measured: -0.11 % for both shapes, as at 100 iterations; without the coupling the hemisphere
  // finds no onset.
  EXPECT_NEAR(*r.ratio, 1.0, 0.004);
}

TEST_P(JointCoupling, WristRotateOnsetAtTenIterations) {
  sim::ScenarioOptions o = at_ten_iterations(sim::Scenario::wrist_rotate, GetParam());
  // At the default 8 N the hemicylinder holds the bar up to horizontal (no onset).
  if (GetParam() == models::FingertipShape::hemicylinder) o.grip_force = 4.0;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.ratio);
  // Measured: +0.37 % (hemicylinder, 4 N), +0.32 % (hemisphere); without the coupling the bar
  // slips at 0.08 and 0.05 of the predicted angle.
  EXPECT_NEAR(*r.ratio, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(BothShapes, JointCoupling, ::testing::ValuesIn(kShapes));

// Without warm starting, or with the rows in random order, the patch's normal force still
// reaches the grip force in 10 sweeps: its normal rows are also solved as one row together with
// the joint rows behind the fingertip (SoftFingerSolver::solve_chained_normal). Each of Bullet's
// normal rows alone moves only the 5 g fingertip, and passes on a small part of the 50 g finger's
// push per sweep: before, the hemisphere's pivot patch carried 15.4 N of a 17.4 N grip without
// warm starting (onset +63 %), and wrist-rotate in random order slipped 3.7 % early (dt 2 ms).
TEST(JointCouplingNormal, PivotWithoutWarmStartingAtTenIterations) {
  sim::ScenarioOptions o = at_ten_iterations(sim::Scenario::pivot, models::FingertipShape::hemisphere);
  o.warm_starting = false;
  o.time_step = 0.002;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.ratio);
  EXPECT_NEAR(*r.ratio, 1.0, 0.004);  // measured +0.08 %
}

TEST(JointCouplingNormal, WristRotateInRandomOrderAtTenIterations) {
  sim::ScenarioOptions o =
      at_ten_iterations(sim::Scenario::wrist_rotate, models::FingertipShape::hemisphere);
  o.randomize_order = true;
  o.time_step = 0.002;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.ratio);
  EXPECT_NEAR(*r.ratio, 1.0, 0.01);  // measured +0.28 %
}

}  // namespace
}  // namespace softfinger::test
