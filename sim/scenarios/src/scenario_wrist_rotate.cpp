// wrist-rotate (scenarios.hpp): the bar hangs below the grip axis and the wrist turns it about
// the grip axis towards horizontal. Angle theta from hanging: the gravity moment on the pair is
// W e sin(theta), the tangential load W at every angle, its direction in the patch turning with the
// wrist. Prediction: the theta* at which the fingertip's limit surface (ellipse or integrated) is
// reached at the set grip force (wrist_rotate_onset_angle), the other surface's next to it.
//
// What is measured. Unlike release and pivot, slip here limits itself: past theta* the bar swings
// back towards hanging as it slips (a pendulum with Coulomb friction at the grip), so the grasp
// stick-slips and the back-dated start of the motion (OnsetDetector) is broken up by the stick
// phases. The measurement is the bar's own angle from hanging (its axis against the vertical, in
// the world) when it has turned by kGrossTurn in the grasp: the largest angle the grasp holds the
// bar at. Its error is the bar's overshoot past theta*: it arrives turning with the wrist at
// omega and is decelerated by a moment excess that starts at zero, which carries it
// omega / sqrt(W e cos(theta*) / I) beyond theta* (I about the grip axis): 0.02 rad at 0.1 rad/s
// (measured 1.5 % for the hemisphere at 10 N), hence the slow final rate below.
//
// A perturbed grasp (scenarios.hpp). The centre of mass, at c in the palm's x-z plane, is at the
// angle theta + delta from hanging when the wrist has turned by theta (delta the angle of c from
// the palm's x), so the moment per patch is W |c| |sin(theta + delta)| / 2 and the wrist's theta*
// comes from wrist_rotate_onset_angle with that arm and phase. The bar (its x axis) is turned by
// phi in the grasp, so its own angle from hanging is theta - phi: the prediction is theta* - phi,
// and the measurement is then signed (negative behind the vertical, where a turn phi > 0 starts).
// A shift along x or a turn alone leaves delta + phi = 0 and the bar's slip angle is that of
// the arm |c|; a shift dz along the bar's z puts the centre of mass atan(dz / (e + dx)) ahead of
// the bar's axis, and the bar slips that much earlier in its own angle.

// Held at a wrist angle (ScenarioOptions::wrist_angle_deg): the same turn, braked at
// kWristAcceleration so that the wrist comes to rest at that angle, then held there for
// kWristHoldS. Slipped iff the onset is detected by the end; predicted to slip iff the angle is
// above theta*. Past theta* the bar slips back towards hanging and sticks again about as far below
// theta* as the wrist is above it (the pendulum above), so a wrist within kGrossTurn / 2 of
// theta* may turn the bar in the grasp by less than kGrossTurn and count as held.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "scenario_scene.hpp"

namespace softfinger::sim::detail {
namespace {

// The turn. The wrist's rate follows a target that falls from kFastWristRate to kSlowWristRate
// over the last kWristSlowingWidth of the mean patch utilisation (a speed choice only: the onset
// is detected from motion), and never changes faster than kWristAcceleration. The bound on the
// angular acceleration matters as soon as the grasp is stiff: the fingertips have to turn the bar
// with the wrist, and the moment I alpha that takes comes off (or on top of) the gravity moment
// the patches hold. A wrist that brakes hard just before theta* carries the bar past it on the
// moment its own braking takes off the patches, and the bar slips late (measured +4 % for the
// hemisphere at e = 30 mm with a 0.1 s braking from 0.3 rad/s). The slow rate sets the overshoot
// of the bar past theta* (see above): omega / sqrt(W e cos(theta*) / I).
constexpr double kFastWristRate = 0.1;       // rad/s
constexpr double kSlowWristRate = 0.02;      // rad/s
constexpr double kWristAcceleration = 0.1;   // rad/s^2, largest change of the rate
constexpr double kWristSlowingWidth = 0.35;  // of the utilisation, below 1
constexpr double kWristHoldS = 1.0;          // s at a held wrist angle
// After a slip the wrist goes on turning for this many steps, so that the trace shows the slip.
constexpr int kStepsAfterSlip = 500;

// The bar's angle from hanging: its axis against the vertical, in the world.
double bar_angle(const ScenarioScene& scene) {
  const btVector3 axis = scene.object_link_pose().getBasis().getColumn(0);
  return std::atan2(std::hypot(double(axis.x()), double(axis.y())), -double(axis.z()));
}

// The same, negative while the axis is behind the vertical (world -x, where a grasp turned by a
// positive angle starts): the wrist turns the bar towards +x.
double signed_bar_angle(const ScenarioScene& scene) {
  const double angle = bar_angle(scene);
  return scene.object_link_pose().getBasis().getColumn(0).x() < 0 ? -angle : angle;
}

}  // namespace

void run_wrist_rotate(ScenarioScene& scene, double grip_force, ScenarioResult& result) {
  // The weight's direction in the patch when the bar hangs and when it is level (the wrist turned
  // back by pi/2): the integrated surface of a hemicylinder depends on it.
  const InPlaneDirection hanging = result.weight_direction;
  const InPlaneDirection level = scene.gravity_in_patch(scene.wrist_pitch() - 0.5 * std::numbers::pi);
  result.weight_direction_level = level;
  // The centre of mass turns with the wrist at its distance from the grip point, ahead of the wrist
  // by its phase (0 unless a perturbed grasp moves it off the bar's axis: scenarios.hpp). The
  // wrist's theta* is where the patches reach their limit; the bar's own angle is then
  // theta* - phi, phi the grasp's turn (0 unperturbed: the bar hangs straight at theta = 0).
  const TurnArm arm = result.grasp.perturbed() ? wrist_rotate_arm(result.centre_of_mass_x, result.centre_of_mass_z)
                                               : TurnArm{result.offset, 0.0};
  const double grasp_turn = result.grasp.angle_deg * std::numbers::pi / 180.0;
  // The wrist's theta* on a surface, and the bar's own angle there.
  const auto wrist_onset_on = [&](models::LimitSurfaceKind surface) {
    return wrist_rotate_onset_angle(with_limit_surface(scene.fingertip(), surface), scene.contact_length(),
                                    scene.weight(), arm.distance, grip_force, hanging, level, arm.phase);
  };
  const auto bar_angle_of = [grasp_turn](std::optional<double> wrist) {
    return wrist ? std::optional<double>(*wrist - grasp_turn) : std::nullopt;
  };
  const std::optional<double> wrist_on_ellipse = wrist_onset_on(models::LimitSurfaceKind::ellipse);
  const std::optional<double> wrist_on_integrated = wrist_onset_on(models::LimitSurfaceKind::integrated);
  const std::optional<double> wrist_predicted =
      scene.fingertip().limit_surface == models::LimitSurfaceKind::ellipse ? wrist_on_ellipse : wrist_on_integrated;
  const std::optional<double> on_ellipse = bar_angle_of(wrist_on_ellipse);
  const std::optional<double> on_integrated = bar_angle_of(wrist_on_integrated);
  const std::optional<double> predicted = bar_angle_of(wrist_predicted);
  const PatchCapacity capacity =
      patch_capacity(scene.fingertip(), scene.contact_length(), grip_force);
  const std::optional<double> hold_angle =
      result.wrist_angle_deg ? std::optional<double>(*result.wrist_angle_deg * std::numbers::pi / 180.0)
                             : std::nullopt;
  WristRotateOutcome outcome;
  outcome.predicted = {.onset_angle_rad = predicted,
                       .half_width_m = capacity.half_width,
                       .beta = capacity.beta,
                       .pitch = capacity.pitch,
                       .moment_capacity_pair_N_m = 2.0 * capacity.moment_limit,
                       .onset_angle_ellipse_rad = on_ellipse,
                       .onset_angle_integrated_rad = on_integrated,
                       .load_angle_from_axis_hanging_rad = load_angle_from_axis(hanging),
                       // A held wrist angle against the wrist's theta* (0: the grasp cannot carry the
                       // weight at all).
                       .slips = hold_angle ? std::optional<bool>(wrist_predicted && (*wrist_predicted == 0.0 ||
                                                                                     *hold_angle > *wrist_predicted))
                                           : std::nullopt};
  const double last_angle = hold_angle.value_or(0.5 * std::numbers::pi);
  scene.grasp(grip_force);

  const double start_pitch = scene.wrist_pitch();  // pi/2: hanging
  const double start_bar_angle = bar_angle(scene);
  const double dt = scene.time_step();
  OnsetDetector detector;
  double theta = 0.0, rate = 0.0;
  bool found = false;
  while (!found && theta < last_angle) {
    const double margin =
        std::clamp((1.0 - snapshot(scene).mean_utilisation) / kWristSlowingWidth, 0.0, 1.0);
    const double target = kSlowWristRate + (kFastWristRate - kSlowWristRate) * margin;
    rate = std::clamp(target, rate - kWristAcceleration * dt, rate + kWristAcceleration * dt);
    // At rest on arrival: no faster than a stop at kWristAcceleration allows.
    if (hold_angle) rate = std::min(rate, std::sqrt(2.0 * kWristAcceleration * (last_angle - theta)));
    theta = std::min(theta + rate * dt, last_angle);
    scene.set_wrist_pitch(start_pitch - theta);
    scene.step();
    found = detector.update(scene, theta);
  }
  const long hold_steps = hold_angle ? std::lround(kWristHoldS / dt) : 0;
  for (long i = 0; !found && i < hold_steps; ++i) {
    scene.step();
    found = detector.update(scene, theta);
  }
  result.slipped = found;
  if (found) {
    record_patches(detector, result);
    const double bar_angle_now = result.grasp.perturbed() ? signed_bar_angle(scene) : bar_angle(scene);
    outcome.measured.onset = WristRotateOnset{.onset_angle_rad = bar_angle_now,
                                              .bar_angle_at_start_rad = start_bar_angle,
                                              .wrist_angle_at_motion_start_rad = *detector.onset(),
                                              .onset_time_s = detector.onset_time()};
    if (predicted && *predicted != 0.0) result.ratio = bar_angle_now / *predicted;
  }
  // The wrist turns on for a while so that the trace shows the slip (a held angle stays held).
  if (hold_angle) rate = 0.0;
  for (int i = 0; found && i < kStepsAfterSlip && (hold_angle || theta < 0.5 * std::numbers::pi); ++i) {
    theta = std::min(theta + rate * dt, 0.5 * std::numbers::pi);
    scene.set_wrist_pitch(start_pitch - theta);
    scene.step();
  }
  outcome.measured.final_angle_rad = theta;
  outcome.measured.turn_rad = scene.relative_motion().turn;
  result.outcome = outcome;
}

}  // namespace softfinger::sim::detail
