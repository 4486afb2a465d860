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
  // A perturbed grasp with the centre of mass off the grip point horizontally (arm e) adds the
  // moment W e / 2 per patch: utilisation on the ellipse, as hold, and the required force pivot's.
  const double arm = result.centre_of_mass_x;
  const double half_weight = 0.5 * scene.weight();
  const double utilisation = arm == 0.0 ? half_weight / capacity.force_limit
                                        : ellipse_utilisation(capacity, half_weight, half_weight * std::abs(arm));
  const double peak_weight = scene.mass() * (kGravity + peak_acceleration);
  const double required =
      arm == 0.0 ? peak_weight / (2.0 * mu)
                 : pivot_onset_force(with_limit_surface(scene.fingertip(), models::LimitSurfaceKind::ellipse),
                                     scene.contact_length(), peak_weight, arm, result.weight_direction);
  LiftOutcome outcome;
  outcome.predicted = {.utilisation = utilisation, .required_grip_force_N = required, .lift_m = kLiftHeight};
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
