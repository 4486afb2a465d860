// ScenarioOptions::friction native: the scenarios with Bullet's own friction on the fingertips
// (the comparison users make: the engine's contact against ours). The fingertips get the spinning
// friction the model gives at the grip force, and with it Bullet's Coulomb friction releases the
// box where m g / (2 mu) says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

// From urdf/gripper_hemisphere.urdf's fingertips: R 10 mm, E 1 MPa, nu 0.5, mu 0.8, k 2.
constexpr double kRadius = 0.01, kModulus = 1.0e6, kPoisson = 0.5, kMu = 0.8;

// Spinning friction lambda a mu of a hemisphere at N, from the textbook: Hertz's disc radius
// a = (3 N R / (4 E*))^(1/3), E* = E / (1 - nu^2), and the disc's pitch 3 pi / 16 at k = 2.
double hemisphere_spinning_friction(double N) {
  const double effective = kModulus / (1.0 - kPoisson * kPoisson);
  const double a = std::cbrt(3.0 * N * kRadius / (4.0 * effective));
  return 3.0 * std::numbers::pi / 16.0 * a * kMu;
}

TEST(NativeFriction, FingertipsGetTheModelsSpinningFrictionAtTheGripForce) {
  sim::ScenarioOptions o = scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  o.friction = plugin::ContactFriction::native;
  o.grip_force = 6.0;
  const sim::ScenarioResult r = sim::run_scenario(o);
  EXPECT_EQ(r.friction, plugin::ContactFriction::native);
  EXPECT_FALSE(r.joint_coupling);  // the coupling is the soft finger's
  EXPECT_NEAR(r.native_spinning_friction, hemisphere_spinning_friction(6.0),
              1e-9 * hemisphere_spinning_friction(6.0));
  EXPECT_EQ(r.native_rolling_friction, r.native_spinning_friction);  // as pinch sets it
}

// Bullet's Coulomb friction at the fingertips' mu (the object's Bullet friction is 1) with two
// friction directions: at 100 iterations, with a rolling friction too small to hold the
// fingertips' rotation, the box slides out where the model says (measured +0.28 %).
TEST(NativeFriction, ReleaseOnsetIsCoulombsAtHundredIterations) {
  sim::ScenarioOptions o = scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  o.friction = plugin::ContactFriction::native;
  o.native_rolling_friction = 1e-9;
  o.solver_iterations = 100;
  const sim::ScenarioResult r = sim::run_scenario(o);
  ASSERT_TRUE(r.slipped);
  const double predicted = oracle::release_onset_grip_force(oracle_mass(o), kMu);
  EXPECT_NEAR(onset_force(r) / predicted, 1.0, 0.0085);  // 3 x measured
}

TEST(NativeFriction, RollingFrictionNeedsNativeFrictionAndAPositiveValue) {
  sim::ScenarioOptions o = scenario(sim::Scenario::release, models::FingertipShape::hemisphere);
  o.native_rolling_friction = 1e-3;
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);  // soft friction
  o.friction = plugin::ContactFriction::native;
  o.native_rolling_friction = 0.0;
  EXPECT_THROW(sim::run_scenario(o), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::test
