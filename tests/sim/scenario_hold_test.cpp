// hold and lift: the utilisation the solver reports while the object is held against the
// oracle's W / (2 mu N), and no slip.
#include <gtest/gtest.h>

#include <cstdio>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

class HoldAndLift
    : public ::testing::TestWithParam<std::tuple<sim::Scenario, models::FingertipShape, double>> {};

TEST_P(HoldAndLift, HoldsWithTheModelsUtilisation) {
  auto [kind, shape, grip] = GetParam();
  sim::ScenarioOptions o = scenario(kind, shape);
  o.grip_force = grip;
  const sim::ScenarioResult r = sim::run_scenario(o);
  EXPECT_FALSE(r.slipped) << "slide " << hold_measurement(r).slide_m << " m";
  const double utilisation = oracle::hold_utilisation(oracle_mass(o), oracle_fingertip(o).mu, grip);
  // The library predicts from the loaded body's mass, a float in Bullet: 6e-8 of rounding.
  const double predicted = kind == sim::Scenario::lift ? outcome_of<sim::LiftOutcome>(r).predicted.utilisation
                                                       : outcome_of<sim::HoldOutcome>(r).predicted.utilisation;
  EXPECT_NEAR(predicted / utilisation, 1.0, 1e-7);
  if (kind == sim::Scenario::lift) {
    // The object went up with the gripper: within 1 mm of the 50 mm (slip is checked above).
    const sim::LiftOutcome& lift = outcome_of<sim::LiftOutcome>(r);
    EXPECT_NEAR(lift.measured.lift_m, lift.predicted.lift_m, 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BothShapesTwoGripForces, HoldAndLift,
    ::testing::Combine(::testing::Values(sim::Scenario::hold, sim::Scenario::lift),
                       ::testing::ValuesIn(kShapes), ::testing::Values(2.0, 5.0)));

class HoldUtilisation : public HoldAndLift {};

TEST_P(HoldUtilisation, MatchesTheOracle) {
  auto [kind, shape, grip] = GetParam();
  sim::ScenarioOptions o = scenario(kind, shape);
  o.grip_force = grip;
  const sim::ScenarioResult r = sim::run_scenario(o);
  const double utilisation = oracle::hold_utilisation(oracle_mass(o), oracle_fingertip(o).mu, grip);
  const double measured = hold_measurement(r).utilisation;
  std::printf("%s %s %g N: measured / oracle - 1 = %+.5f %%\n", sim::to_string(kind).data(),
              models::to_string(shape).data(), grip, 100.0 * (measured / utilisation - 1.0));
  // Measured: hold within 6e-7 (both shapes, 2 and 5 N); lift +1e-5 to +2.3e-4, the largest
  // at 5 N (hemisphere), the box still settling on the fingertips after the lift's deceleration.
  // Bounded at about three times the largest of each: 2e-6 and 7e-4.
  EXPECT_NEAR(measured / utilisation, 1.0, kind == sim::Scenario::hold ? 2e-6 : 7e-4);
}

INSTANTIATE_TEST_SUITE_P(
    BothShapesTwoGripForces, HoldUtilisation,
    ::testing::Combine(::testing::Values(sim::Scenario::hold, sim::Scenario::lift),
                       ::testing::ValuesIn(kShapes), ::testing::Values(2.0, 5.0)));

}  // namespace
}  // namespace softfinger::test
