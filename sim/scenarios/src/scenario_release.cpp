// release (scenarios.hpp): the object held at the grip force, which is then ramped down until
// the object slides out of the grasp. Prediction N* = m g / (2 mu): each of the two patches
// carries half the weight as tangential force and no moment (docs/model.md section 6).
#include "scenario_scene.hpp"

namespace softfinger::sim::detail {

void run_release(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  const double predicted = release_onset_force(scene.fingertip().mu, scene.weight());
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), predicted);
  // Without a moment both surfaces end at the same force limit mu N: one prediction for both.
  ReleaseOutcome outcome;
  outcome.predicted = {.onset_grip_force_N = predicted,
                       .half_width_m = capacity.half_width,
                       .beta = capacity.beta,
                       .onset_grip_force_ellipse_N = predicted,
                       .onset_grip_force_integrated_N = predicted};
  scene.grasp(grip_force);
  // Floor: a tenth of the prediction, far below any plausible onset (a grasp that holds there
  // is reported as no onset, which the tests flag).
  const Onset onset = ramp_grip_force_down(scene, grip_force, 0.1 * predicted);
  outcome.measured.ramp = record_grip_force_onset(onset, grip_force, predicted, onset.before.utilisation, result);
  // Let it slide a little so that the trace and the slide show the release.
  for (int i = 0; i < 100; ++i) scene.step();
  outcome.measured.slide_m = scene.relative_motion().slide;
  result.outcome = outcome;
}

}  // namespace softfinger::sim::detail
