// pivot (scenarios.hpp): the bar gripped at distance e from its centre of mass, held horizontal
// with the grip axis horizontal; the grip force is ramped down until the bar moves in the grasp.
// Each patch carries half the weight as tangential force and half the moment W e about the grip
// axis (the patch normal); the prediction is the N* at which the ellipse of docs/model.md section 6
// is reached with both loads.
#include <cmath>

#include "scenario_scene.hpp"

namespace softfinger::sim::detail {

void run_pivot(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  const double offset = result.offset;
  const double predicted =
      pivot_onset_force(scene.fingertip(), scene.contact_length(), scene.weight(), offset);
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), predicted);
  result.predicted = {
      {"onset_grip_force", predicted},
      {"half_width", capacity.half_width},
      {"beta", capacity.beta},
      {"pitch", capacity.pitch},
      {"moment_capacity_pair", 2.0 * capacity.moment_limit},
      {"release_onset_grip_force", release_onset_force(scene.fingertip().mu, scene.weight())}};
  scene.grasp(grip_force);
  const Onset onset = ramp_grip_force_down(scene, grip_force, 0.1 * predicted);
  record_grip_force_onset(onset, grip_force, predicted, onset.before.mean_utilisation, result);
  result.measured.emplace_back("turn_rad", scene.relative_motion().turn);
}

}  // namespace softfinger::sim::detail
