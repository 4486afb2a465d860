// pivot (scenarios.hpp): the bar gripped at distance e from its centre of mass, held horizontal
// with the grip axis horizontal; the grip force is ramped down until the bar moves in the grasp.
// Each patch carries half the weight as tangential force and half the moment W e about the grip
// axis (the patch normal; e the centre of mass's horizontal distance from the grip point, which a
// perturbed grasp moves: scenarios.hpp); the prediction is the N* at which the fingertip's limit surface (the
// ellipse of docs/model.md section 6, or the integrated surface of section 10) is reached with both
// loads, and the other surface's N* is reported next to it.
#include <cmath>

#include "scenario_scene.hpp"

namespace softfinger::sim::detail {

void run_pivot(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  // The moment arm: the centre of mass's horizontal distance from the grip point (the wrist is
  // level), the offset unless the grasp is perturbed.
  const double offset = result.centre_of_mass_x;
  const InPlaneDirection load_direction = result.weight_direction;
  const auto onset_on = [&](models::LimitSurfaceKind surface) {
    return pivot_onset_force(with_limit_surface(scene.fingertip(), surface), scene.contact_length(),
                             scene.weight(), offset, load_direction);
  };
  const double on_ellipse = onset_on(models::LimitSurfaceKind::ellipse);
  const double on_integrated = onset_on(models::LimitSurfaceKind::integrated);
  const double predicted =
      scene.fingertip().limit_surface == models::LimitSurfaceKind::ellipse ? on_ellipse : on_integrated;
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), predicted);
  PivotOutcome outcome;
  outcome.predicted = {.onset_grip_force_N = predicted,
                       .half_width_m = capacity.half_width,
                       .beta = capacity.beta,
                       .pitch = capacity.pitch,
                       .moment_capacity_pair_N_m = 2.0 * capacity.moment_limit,
                       .release_onset_grip_force_N = release_onset_force(scene.fingertip().mu, scene.weight()),
                       .onset_grip_force_ellipse_N = on_ellipse,
                       .onset_grip_force_integrated_N = on_integrated,
                       .load_angle_from_axis_rad = load_angle_from_axis(load_direction)};
  scene.grasp(grip_force);
  const Onset onset = ramp_grip_force_down(scene, grip_force, 0.1 * predicted);
  outcome.measured.ramp =
      record_grip_force_onset(onset, grip_force, predicted, onset.before.mean_utilisation, result);
  outcome.measured.turn_rad = scene.relative_motion().turn;
  result.outcome = outcome;
}

}  // namespace softfinger::sim::detail
