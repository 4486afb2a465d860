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
  // The scenarios' defaults, set here so that the oracle has them as inputs.
  if (kind == sim::Scenario::hold) o.grip_force = 5.0;
  if (kind == sim::Scenario::wrist_rotate) o.grip_force = 8.0, o.offset = 0.02;
  if (kind == sim::Scenario::pivot) o.offset = 0.02;
  o.solver_iterations = 10;
  o.time_step = 1e-3;
  o.joint_coupling = true;
  return o;
}

double oracle_wrist_onset(const sim::ScenarioOptions& o) {
  return oracle::wrist_rotate_onset_angle(oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, *o.offset,
                                          *o.grip_force)
      .value();
}

class JointCoupling : public ::testing::TestWithParam<models::FingertipShape> {};

TEST_P(JointCoupling, HoldsWithoutCreepAtTenIterations) {
  const sim::ScenarioResult r = sim::run_scenario(at_ten_iterations(sim::Scenario::hold, GetParam()));
  ASSERT_TRUE(r.joint_coupling);
  EXPECT_FALSE(r.slipped);
  const sim::ScenarioOptions o = at_ten_iterations(sim::Scenario::hold, GetParam());
  const double predicted =
      oracle::hold_utilisation(oracle_mass(o), oracle_fingertip(o).mu, *o.grip_force);
  // Measured: -0.0001 % (hemicylinder), -0.0000 % (hemisphere); without the coupling the
  // reported utilisation is 2.9 and 3.3 times the prediction.
  EXPECT_NEAR(hold_measurement(r).utilisation / predicted, 1.0, 2e-6);
  // The limits for "no limit cycle" are 1e-3 rad/s and 1e-4 m/s. Measured: 1.1e-7 rad/s
  // and 4e-9 m/s (hemicylinder), 6e-9 rad/s (hemisphere); without the coupling 0.10 and
  // 6.9 rad/s.
  EXPECT_LT(hold_measurement(r).largest_relative_spin_rad_per_s, 1e-5);
  EXPECT_LT(hold_measurement(r).largest_relative_speed_m_per_s, 1e-6);
}

TEST_P(JointCoupling, ReleaseOnsetAtTenIterations) {
  const sim::ScenarioOptions o = at_ten_iterations(sim::Scenario::release, GetParam());
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped);
  const double onset = oracle::release_onset_grip_force(oracle_mass(o), oracle_fingertip(o).mu);
  // Measured: -0.11 % for both shapes, as at 100 iterations; without the coupling the hemisphere
  // finds no onset.
  EXPECT_NEAR(onset_force(r) / onset, 1.0, 0.0033);
}

TEST_P(JointCoupling, WristRotateOnsetAtTenIterations) {
  sim::ScenarioOptions o = at_ten_iterations(sim::Scenario::wrist_rotate, GetParam());
  // Measured: +0.37 % (hemicylinder, 4 N), +0.32 % (hemisphere); without the coupling the bar
  // slips at 0.08 and 0.05 of the predicted angle. Bounded at 1 %.
  // At the default 8 N the hemicylinder holds the bar up to horizontal (no onset).
  if (GetParam() == models::FingertipShape::hemicylinder) o.grip_force = 4.0;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped);
  EXPECT_NEAR(onset_angle(r) / oracle_wrist_onset(o), 1.0, 0.01)
      << "measured " << onset_angle(r) << " rad";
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
  ASSERT_TRUE(r.slipped);
  const double onset = oracle::pivot_onset_grip_force(oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, *o.offset);
  EXPECT_NEAR(onset_force(r) / onset, 1.0, 0.0025);  // measured +0.08 %
}

TEST(JointCouplingNormal, WristRotateInRandomOrderAtTenIterations) {
  sim::ScenarioOptions o =
      at_ten_iterations(sim::Scenario::wrist_rotate, models::FingertipShape::hemisphere);
  o.randomize_order = true;
  o.time_step = 0.002;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped);
  EXPECT_NEAR(onset_angle(r) / oracle_wrist_onset(o), 1.0, 0.0085);  // measured +0.28 %
}

}  // namespace
}  // namespace softfinger::test
