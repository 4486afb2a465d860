// release (scenarios.hpp): the object held at the grip force, which is then ramped down until
// the object slides out of the grasp. Prediction N* = m g / (2 mu): each of the two patches
// carries half the weight as tangential force and no moment (docs/model.md section 6). A
// perturbed grasp that moves the centre of mass off the grip point horizontally (arm e) adds the
// moment W e / 2 per patch, and N* is then pivot's at that arm.
#include "scenario_scene.hpp"

namespace softfinger::sim::detail {

void run_release(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  const double arm = result.centre_of_mass_x;
  const auto onset_on = [&](models::LimitSurfaceKind surface) {
    return pivot_onset_force(with_limit_surface(scene.fingertip(), surface), scene.contact_length(),
                             scene.weight(), arm, result.weight_direction);
  };
  // Without a moment both surfaces end at the same force limit mu N: one prediction for both.
  const double force_only = release_onset_force(scene.fingertip().mu, scene.weight());
  const double on_ellipse = arm == 0.0 ? force_only : onset_on(models::LimitSurfaceKind::ellipse);
  const double on_integrated = arm == 0.0 ? force_only : onset_on(models::LimitSurfaceKind::integrated);
  const double predicted =
      scene.fingertip().limit_surface == models::LimitSurfaceKind::ellipse ? on_ellipse : on_integrated;
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), predicted);
  ReleaseOutcome outcome;
  outcome.predicted = {.onset_grip_force_N = predicted,
                       .half_width_m = capacity.half_width,
                       .beta = capacity.beta,
                       .onset_grip_force_ellipse_N = on_ellipse,
                       .onset_grip_force_integrated_N = on_integrated};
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
