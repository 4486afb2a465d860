// hold (scenarios.hpp): the object held against gravity at the set grip force for kHoldS.
// Prediction: each patch carries W / 2 (and W e / 2 for the bar, e the centre of mass's horizontal
// distance from the grip point, which a perturbed grasp moves): utilisation from the ellipse,
// slip iff it exceeds 1. Measured: the mean patch utilisation the solver reports over the second
// half of the hold, and how far the object moved in the grasp.
#include <algorithm>
#include <cmath>

#include "scenario_scene.hpp"

namespace softfinger::sim::detail {
namespace {
constexpr double kHoldS = 1.0;
}  // namespace

HoldMeasurement hold_and_measure(ScenarioScene& scene, double seconds, double predicted_utilisation,
                                 ScenarioResult& result) {
  const long steps = std::lround(seconds / scene.time_step());
  double sum = 0.0, largest_speed = 0.0, largest_spin = 0.0;
  long counted = 0;
  for (long i = 0; i < steps; ++i) {
    scene.step();
    if (2 * i >= steps) {
      sum += snapshot(scene).mean_utilisation;
      ++counted;
      // A settled grasp is still in both fingertips: any motion here is a solver artefact (a
      // limit cycle or creep), not slip.
      for (const FingerSide side : {FingerSide::left, FingerSide::right}) {
        const RelativeMotion in_tip = scene.relative_motion(side);
        largest_speed = std::max(largest_speed, in_tip.speed);
        largest_spin = std::max(largest_spin, in_tip.spin);
      }
    }
  }
  const RelativeMotion m = scene.relative_motion();
  const HoldMeasurement measured{.utilisation = counted > 0 ? sum / double(counted) : 0.0,
                                 .slide_m = m.slide,
                                 .turn_rad = m.turn,
                                 .largest_relative_speed_m_per_s = largest_speed,
                                 .largest_relative_spin_rad_per_s = largest_spin};
  result.slipped = m.slide > kGrossSlide || m.turn > kGrossTurn;
  // Above 1 the model says the grasp slips and the solver caps the utilisation at 1: no ratio.
  if (predicted_utilisation > 0.0 && predicted_utilisation <= 1.0)
    result.ratio = measured.utilisation / predicted_utilisation;
  return measured;
}

void run_hold(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), grip_force);
  const double half_weight = 0.5 * scene.weight();
  const double utilisation =
      ellipse_utilisation(capacity, half_weight, half_weight * std::abs(result.centre_of_mass_x));
  HoldOutcome outcome;
  outcome.predicted = {.utilisation = utilisation,
                       .slips = utilisation > 1.0,
                       .release_onset_grip_force_N = release_onset_force(scene.fingertip().mu, scene.weight())};
  scene.grasp(grip_force);
  outcome.measured = hold_and_measure(scene, kHoldS, utilisation, result);
  result.outcome = outcome;
}

}  // namespace softfinger::sim::detail
