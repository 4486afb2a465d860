// lift (scenarios.hpp): the object rests on a table (Bullet's own friction), the gripper closes,
// lifts it by kLiftHeight along a smooth cosine profile over kLiftS and holds it for kHoldS.
// Prediction: the largest load during the lift is m (g + a_max) per pair, a_max = (pi / T)^2 h / 2,
// so the grasp holds iff N >= m (g + a_max) / (2 mu); the hold utilisation is W / (2 mu N).
#include <cmath>
#include <numbers>

#include "scenario_scene.hpp"

namespace softfinger::sim::detail {

namespace {
constexpr double kLiftHeight = 0.05;  // m
constexpr double kLiftS = 1.0;        // s
constexpr double kHoldS = 0.5;        // s
}  // namespace

void run_lift(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  const double mu = scene.fingertip().mu;
  const double peak_acceleration = std::pow(std::numbers::pi / kLiftS, 2) * 0.5 * kLiftHeight;
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), grip_force);
  const double utilisation = 0.5 * scene.weight() / capacity.force_limit;
  LiftOutcome outcome;
  outcome.predicted = {.utilisation = utilisation,
                       .required_grip_force_N = scene.mass() * (kGravity + peak_acceleration) / (2.0 * mu),
                       .lift_m = kLiftHeight};
  scene.grasp(grip_force);
  const double z0 = double(scene.object().getCenterOfMassPosition().z());
  const long steps = std::lround(kLiftS / scene.time_step());
  for (long i = 1; i <= steps; ++i) {
    const double s = double(i) / double(steps);
    scene.set_lift(kLiftHeight * (0.5 - 0.5 * std::cos(std::numbers::pi * s)));
    scene.step();
  }
  outcome.measured.hold = hold_and_measure(scene, kHoldS, utilisation, result);
  outcome.measured.lift_m = double(scene.object().getCenterOfMassPosition().z()) - z0;
  result.outcome = outcome;
}

}  // namespace softfinger::sim::detail
