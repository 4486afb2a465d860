#pragma once
// Headless grasp scenarios: the gripper of urdf/gripper_<shape>.urdf holds an object
// of urdf/ under gravity (z down, 9.81 m/s^2), with the soft-finger plugin on both fingertips.
// Each scenario computes a model prediction from models/ (docs/model.md sections 3, 5 and 6; never
// from the plugin) and measures the same quantity in the simulation.
//
//   hold          the box (default) held at the grip force for hold_s; prediction: each patch
//                 carries m g / 2, utilisation u = m g / (2 mu N), slip iff u > 1.
//                 Measured: the mean patch utilisation reported by the solver over the last half
//                 of the hold, and how far the object slid relative to the fingertips.
//   release       the box held, then the grip force ramped down until the object slides out;
//                 prediction N* = m g / (2 mu) (docs/model.md section 6 with m_z = 0).
//   pivot         the bar gripped at distance e from its centre of mass, held horizontal with the
//                 grip axis horizontal; the grip force ramped down until the bar moves in the
//                 grasp. Per patch f_t = m g / 2 and m_z = m g e / 2; prediction: the N* at which
//                 (f_t / (mu N))^2 + (m_z / (lambda(k, beta(N)) a(N) mu N))^2 = 1.
//   wrist-rotate  the bar hanging below the grip axis (centre of mass straight down), turned by
//                 the wrist about the grip axis towards horizontal; the gravity moment on the
//                 patches is m g e sin(theta) (theta from hanging). Prediction: the theta* at
//                 which the ellipse above is reached at the set grip force. Measured: the bar's
//                 own angle from hanging when it has slipped in the grasp
//                 (scenario_wrist_rotate.cpp explains why not the start of the motion).
//                 With a wrist angle (ScenarioOptions::wrist_angle_deg, `simulate --wrist-angle`)
//                 the wrist turns as before but stops at that angle and holds it for 1 s: slipped
//                 iff the onset is detected before the end; prediction: slips iff the angle is
//                 above theta* at the set grip force (a stability map's trial, sweep.hpp).
//   lift          the box resting on a table (Bullet's own friction, coefficient 0.5) is
//                 gripped, lifted 50 mm and held; prediction as for hold with the lift's
//                 largest upward acceleration added to g.
//
// Objects. The built-in objects are urdf/box.urdf, cylinder.urdf and bar.urdf, each with its link
// frame at the grip point (the bar's centre of mass moved to --offset along its x). Any other URDF
// object file (one or more links, no softfinger:fingertip) is grasped as follows:
//   - the grasped link is its root link; the weight is that of all its links, the mass and inertia
//     those of the file (<inertial>, or the closed collision mesh at the loader's density);
//   - it is placed in the palm's orientation (its x along the palm's x, its y along the grip axis)
//     with the grip point at its centre of mass (all links) along x and z and at the middle of its
//     collision geometry's extent along the grip axis, so that both fingertips reach it together;
//     pivot and wrist-rotate grip it at --offset (default 0.02 m) from its centre of mass along -x,
//     as they grip the bar, and refuse an object too short for that (the grip point must be at
//     least kGripEdgeMargin inside its collision geometry along x); hold takes --offset too;
//   - its grasped width is the extent of its collision geometry along the grip axis, and the
//     hemicylinder's contact length the part of the fingertip's length within its extent along the
//     fingertip axis; every prediction is computed from these and the mass, as for the built-ins.
// A centre of mass off the grasped faces' mid-plane (along the grip axis) tilts the patches, which
// the predictions leave out.
//
// Perturbed grasps (ScenarioOptions::grasp; `simulate --grasp-shift-x/-z, --grasp-angle`, the sweep
// spec's random `perturbation`). The object is moved in the grasp by (dx, dz) along its own x and z
// (the face the fingertips close on; the grip point moves by -dx, -dz on the object) and then turned
// by phi about the grip axis (the palm's y, right-handed: with the wrist level, phi > 0 turns the
// object's +x down). Its centre of mass, (e, 0) from the grip point in the object's x-z plane
// without a perturbation (e the offset), is then at
//   c = R_y(phi) (e + dx, dz) = ((e + dx) cos phi + dz sin phi, -(e + dx) sin phi + dz cos phi)
// in the palm's x-z plane, and every prediction follows from c (docs/model.md section 6): hold,
// release, pivot and lift hold the wrist level, so the moment arm is c_x (pivot at a shift dx is
// pivot at the offset e + dx; a turn alone makes it e cos phi; release and lift with c_x != 0 are
// predicted as pivot is); wrist-rotate turns c with the wrist, the moment per patch is
// W |c| |sin(theta + delta)| / 2 with delta the angle of c from the palm's x, and the bar's own angle
// at slip is the wrist's theta* - phi. The hemicylinder's contact length is the part of the
// fingertip's axis within the object's extent in its x-z plane (shorter where a perturbed contact
// runs past an edge). Refused with a message naming the option: a shift that takes the grip point
// less than kGripEdgeMargin inside the object's collision geometry along x or z, a turn beyond
// kMaxGraspAngleDeg, a shift across or a turn of the cylinder (round across the grip), a turn in
// lift (the box stands on the table), and an object that the perturbation puts into the gripper.
//
// Onset detection (release, pivot, wrist-rotate). The measurement is the value of the ramped
// quantity (grip force or wrist angle) at the start of the motion that carries the object out
// of the grasp: the first step of an unbroken run in which the object moves relative to the
// fingertips (relative speed of its material point at the grip centre above kSlipSpeed, or
// relative spin above kSlipSpin) and which ends in gross slip (sim/scenarios/src/scenario_scene.hpp,
// OnsetDetector: micro-slips of one patch that the other patch catches are not the onset).
// Below onset the plugin holds the object without creep, so the thresholds only have to exceed
// the solver's noise. The ramp is fast while the mean patch utilisation reported by the solver
// is below kSlowRampUtilisation (a speed choice only: the onset itself is always detected from
// motion), with the joint coupling and the soft finger at an intermediate rate up to
// kFineRampUtilisation, and slow after; the detection lag at the slow rate is derived in
// scenario_scene.hpp.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/soft_finger_solver.hpp"
#include "softfinger/sim/scenario_results.hpp"

namespace softfinger::sim {

enum class Scenario { hold, release, pivot, wrist_rotate, lift };
enum class GraspObject { box, cylinder, bar };

// The object a scenario grasps: a built-in object or a URDF object file of one's own (see
// "Objects" above). Converts from GraspObject, so `options.object = GraspObject::bar` still reads.
class ScenarioObject {
 public:
  ScenarioObject(GraspObject builtin = GraspObject::box) : builtin_(builtin) {}  // NOLINT: implicit
  static ScenarioObject from_file(std::filesystem::path urdf_file);

  bool is_file() const { return !builtin_.has_value(); }
  std::optional<GraspObject> builtin() const { return builtin_; }
  const std::filesystem::path& file() const { return file_; }  // empty for a built-in
  bool operator==(const ScenarioObject&) const = default;

 private:
  std::optional<GraspObject> builtin_;
  std::filesystem::path file_;
};

std::string_view to_string(
    Scenario scenario);  // "hold", "release", "pivot", "wrist-rotate", "lift"
std::string_view to_string(GraspObject object);  // "box", "cylinder", "bar"
std::string to_string(const ScenarioObject& object);  // the built-in's name, or the file's path
// Throw std::invalid_argument "<option>: unknown scenario '<name>' (expected ...)".
Scenario parse_scenario(std::string_view name, std::string_view option);
GraspObject parse_grasp_object(std::string_view name, std::string_view option);
// A built-in object's name, or a URDF object file: text that ends in ".urdf" or holds a '/' is a
// file, a relative one relative to `relative_to` (empty: the current directory). Throws
// std::invalid_argument "<option>: ..." for an unknown name and for a file that does not exist or
// is not a regular file (what is in the file is checked by run_scenario, naming the option).
ScenarioObject parse_scenario_object(std::string_view text, std::string_view option,
                                     const std::filesystem::path& relative_to = {});

// A URDF object is gripped at least this far inside its collision geometry along x (pivot and
// wrist-rotate): the fingertips' radius in urdf/, and the bar's own margin (--offset up to 0.14 m
// in its 0.15 m half-length).
inline constexpr double kGripEdgeMargin = 0.01;  // m

// The largest turn of a perturbed grasp about the grip axis (ScenarioOptions::grasp): the bar turned
// further would reach up into the palm near its ends' reach.
inline constexpr double kMaxGraspAngleDeg = 45.0;

inline constexpr double kGravity = 9.81;    // m/s^2
inline constexpr double kSlipSpeed = 2e-4;  // m/s, onset threshold on relative speed
inline constexpr double kSlipSpin = 2e-3;   // rad/s, onset threshold on relative spin
// Where the grip-force ramps turn slow. The fast part is there for throughput: from 0.9 to 0.95
// (with the fast rate from 0.5 to 2 per second) pivot trials take 1.6 to 1.9 times fewer steps
// and release trials 2, and over Bullet's settings (tests/sim/settings_matrix.cpp, pivot and
// release, 192 runs) the largest onset error moved from 0.32 % to 0.35 % (pivot) and stayed at
// 0.11 % (release). Higher is not safe: with the patches solved alone (--joint-coupling off, 100
// iterations) the mean utilisation is 0.96 to 0.97 when the bar starts to turn, so at 0.98 the
// onset was taken on the fast ramp, 2.7 % and 5.8 % late.
inline constexpr double kSlowRampUtilisation = 0.95;
// Where the ramps take their slowest rate with the solver's joint coupling and the soft finger:
// from kSlowRampUtilisation to here an intermediate one (scenario_scene.hpp, grip_ramp_rate). It
// took pivot trials from 4227 to 3314 steps (hemicylinder) and 3415 to 2720 (hemisphere) at the
// default settings; over the settings matrix (pivot and release, 192 runs) onsets moved by up to
// 0.22 % (the pivot's stick-slip before onset, -0.2 %, coming or going) and the largest error
// went from 0.35 % to 0.28 %.
inline constexpr double kFineRampUtilisation = 0.99;

// How the object sits in the grasp relative to where the scenario grips it (see "Perturbed grasps"
// above): all zero is the scenario's own grasp.
struct GraspPerturbation {
  double shift_x = 0.0;    // m, the object moved along its own x (the grip point by -shift_x)
  double shift_z = 0.0;    // m, and along its own z
  double angle_deg = 0.0;  // deg, then turned about the grip axis (palm y, right-handed)
  bool perturbed() const { return shift_x != 0.0 || shift_z != 0.0 || angle_deg != 0.0; }
  bool operator==(const GraspPerturbation&) const = default;
};

// What the user (command line, tests) asks for. Empty optionals take the scenario's default.
struct ScenarioOptions {
  Scenario scenario = Scenario::release;
  models::FingertipShape shape = models::FingertipShape::hemicylinder;
  std::filesystem::path urdf_dir;      // where gripper_*.urdf, box.urdf, bar.urdf ... are
  std::filesystem::path gripper_urdf;  // empty: urdf_dir / "gripper_<shape>.urdf"
  // default: box (hold, release, lift), bar (pivot, wrist); or a URDF object file (see Objects)
  std::optional<ScenarioObject> object;
  std::optional<double> grip_force;    // N per fingertip; hold, lift, wrist-rotate: the set
                                       // force; release, pivot: where the ramp starts
  std::optional<double> mu;            // overrides the URDF fingertips' mu
  std::optional<double> k;             // overrides the URDF fingertips' k
  std::optional<double> mass;          // kg, overrides the object's URDF mass (inertia scaled)
  // m, the bar and URDF object files (hold, pivot, wrist-rotate): centre of mass from the grip point
  std::optional<double> offset;
  // wrist-rotate only: the wrist angle from hanging to turn to and hold (degrees, 0 to 90, as
  // given on the command line); empty: turn on to horizontal.
  std::optional<double> wrist_angle_deg;
  // Overrides the URDF fingertips' limit surface (ellipse or integrated, docs/model.md sections 6
  // and 10); the predictions are on the surface the fingertips have, and on the other one too.
  std::optional<models::LimitSurfaceKind> limit_surface;
  GraspPerturbation grasp;             // the object's shift and turn in the grasp
  double time_step = 1e-3;             // s
  // Bullet's solver settings (btContactSolverInfo), at Bullet's own defaults: 10 iterations,
  // warm starting on, split impulse on, the rows in their given order; and the solver's joint
  // coupling, without which the sequential-impulse solution of the gripper (fingertips on fixed
  // joints on force-controlled fingers, the object closing the loop) has not converged at 10
  // iterations (the held object creeps and slips early). tests/sim/settings_matrix.cpp measures
  // every setting.
  int solver_iterations = 10;
  bool warm_starting = true;
  bool randomize_order = false;  // SOLVER_RANDMIZE_ORDER
  bool split_impulse = true;
  bool joint_coupling = true;   // plugin::SoftFingerSolver::set_joint_coupling
  // soft: the plugin. native: Bullet's own friction on the fingertips, as `pinch --friction
  // native` sets it: the fingertip's mu, and spinning (and rolling) friction lambda a mu at the
  // scenario's grip force, so that Bullet's moment limit per newton, spinning * N, is the soft
  // finger's at that force (it stays constant while the grip force ramps, where the soft
  // finger's m_z,max / N = lambda a mu falls with a = c N^gamma). The predictions stay the
  // model's; the patch reports measure Bullet's friction against them.
  plugin::ContactFriction friction = plugin::ContactFriction::soft;
  // native: Bullet's rolling friction of the fingertips (m); default the spinning friction, as
  // pinch sets it. Bullet makes spinning rows only where it is > 0. In the gripper it ties each
  // light fingertip's rotation to the object's, which the joint rows do not hold: a tiny value
  // (1e-9) keeps the spinning rows without that.
  std::optional<double> native_rolling_friction;
  bool record_trace = false;
};

// A direction in the patch plane: components along the hemicylinder's axis and across it (the
// integrated surface's x and y; any length but zero). The disc's surface is the same in every
// direction, and so is the ellipse.
struct InPlaneDirection {
  double along_axis = 1.0;
  double across_axis = 0.0;
};
// One row of the time series (--trace).
struct TracePatch {
  double normal_force = 0.0;      // N
  double tangential_force = 0.0;  // |f_t| (N)
  double moment = 0.0;            // m_z about the patch normal (N m)
  double utilisation = 0.0;
  bool slipping = false;
  bool outside_model = false;  // PatchReport::outside_model
  double centre_offset[3] = {0, 0, 0};  // patch centre minus the grip centre, world (m)
  // What the solver took the patch to be (PatchReport): its shape, a and b (m), and what it read
  // of the object's surface there.
  models::PatchShape shape = models::PatchShape::disc;
  double half_width = 0.0, semi_minor = 0.0;
  plugin::ObjectSurfaceReading object_surface = plugin::ObjectSurfaceReading::flat;
  bool cut_by_edge = false;
  double half_length = 0.0;  // l (m), a rectangle's
  double indentation = 0.0;  // PatchReport::indentation (m)
};
struct TraceSample {
  double time = 0.0;         // s
  double grip_force = 0.0;   // setpoint (N)
  double wrist_angle = 0.0;  // wrist pitch (rad)
  double slide = 0.0;        // object displacement relative to the left fingertip (m)
  double spin = 0.0;         // object rotation relative to the left fingertip (rad)
  TracePatch patches[2];     // left, right fingertip
};

// One fingertip's patch on the object as the solver took it (plugin::PatchReport), for the
// report: what the patch assumed (docs/model.md section 8, "In the solver").
struct ScenarioPatch {
  // rectangle (a hemicylinder), disc (a hemisphere), or on a curved object the Hertz contact's
  // disc, ellipse or line contact's rectangle
  models::PatchShape shape = models::PatchShape::disc;
  double half_width = 0.0;   // a (m): the rectangle's half-width, the disc's radius, an ellipse's
                             // major semi-axis
  double semi_minor = 0.0;   // b (m): an ellipse's minor semi-axis; a for a disc, 0 for a rectangle
  double half_length = 0.0;  // l (m): the rectangle's half-length (the part in contact)
  double beta = 1.0;         // l / a for a rectangle, 1 for a disc (PatchReport::beta)
  double pitch = 0.0;        // lambda, m_z,max / (a mu N)
  double centre[3] = {0, 0, 0};      // m, world
  double major_axis[3] = {0, 0, 0};  // unit, world, the ellipse's major axis (zero otherwise)
  double normal_force = 0.0;         // N
  plugin::ObjectSurfaceReading object_surface = plugin::ObjectSurfaceReading::flat;
  bool cut_by_edge = false;    // l and the centre are the part of the length over the face
  bool outside_model = false;  // PatchReport::outside_model
  double indentation = 0.0;    // a line contact's at its deeper end (m; PatchReport::indentation)
  // The separate regions the fingertip touches the object in (PatchReport::regions); the patch
  // reported is the one with the largest normal force.
  int regions = 1;
};
ScenarioPatch scenario_patch(const plugin::PatchReport& report);
// "flat", "curved", "edge", "unread" (the trace's and the JSON's names).
std::string_view to_string(plugin::ObjectSurfaceReading reading);

// Which step ScenarioResult::patches are from.
enum class PatchesAt {
  before_onset,  // the last step before the motion of the onset began (release, pivot, wrist-rotate)
  onset,         // the first step watched, already moving (a ramp slipping at its start)
  end,           // the run's last step: no onset (hold, lift, a ramp that held)
};
std::string_view to_string(PatchesAt at);  // "before_onset", "onset", "end"

struct ScenarioResult {
  Scenario scenario = Scenario::release;
  ScenarioObject object = GraspObject::box;
  std::filesystem::path gripper_urdf, object_urdf;  // the files the scene was built from
  std::string grasped_link;    // the object's link the fingertips close on (its root link)
  int object_links = 1;        // links in the object's URDF
  double grasped_width = 0.0;  // m, the object's collision geometry's extent along the grip axis
  plugin::FingertipDescription fingertip;  // as registered (overrides applied)
  double contact_length = 0.0;             // hemicylinder length in contact (m); 0 for a hemisphere
  double mass = 0.0;                       // kg, of every link of the object
  double offset = 0.0;                     // m, of the centre of mass from the grip point along x
  GraspPerturbation grasp;                 // as asked (ScenarioOptions::grasp)
  // m, the centre of mass from the grip point in the palm's x-z plane with the grasp perturbed
  // (c of "Perturbed grasps"; (offset, 0) without a perturbation): every moment arm comes from it.
  double centre_of_mass_x = 0.0, centre_of_mass_z = 0.0;
  double grip_force = 0.0;                 // N, the set or starting grip force
  std::optional<double> wrist_angle_deg;   // the held wrist angle (ScenarioOptions), if any
  // The simulation settings it ran with (ScenarioOptions).
  int solver_iterations = 100;
  double time_step = 1e-3;  // s
  bool warm_starting = true, randomize_order = false, split_impulse = true;
  bool joint_coupling = false;
  plugin::ContactFriction friction = plugin::ContactFriction::soft;
  double native_spinning_friction = 0.0;  // m, Bullet's spinning friction of the fingertips (native)
  double native_rolling_friction = 0.0;   // m, their rolling friction (native)
  // Steps in which a fingertip patch was outside the model (its half-width above R/3 or a point
  // deeper than R/5: interference, not a soft contact); the JSON's "outside_model" is their
  // number > 0.
  long steps_outside_model = 0;
  // The weight's direction in the patch plane (gravity_in_patch of the scene) at the start of the
  // scenario and, for wrist-rotate, with the bar level: what the integrated surface of a
  // hemicylinder depends on.
  InPlaneDirection weight_direction, weight_direction_level;
  // The scenario's prediction and measurement (scenario_results.hpp): the alternative of the
  // scenario that ran.
  ScenarioOutcome outcome;
  // measured / predicted of the scenario's main quantity (onset force or angle; utilisation for
  // hold and lift); empty when the prediction is 0 or not defined (no onset found).
  std::optional<double> ratio;
  bool slipped = false;
  // Each fingertip's patch on the object (left, right; empty where it has none) at the step
  // patches_at says, which was at patches_time_s.
  std::optional<ScenarioPatch> patches[2];
  PatchesAt patches_at = PatchesAt::end;
  double patches_time_s = 0.0;
  double sim_time_s = 0.0;
  long steps = 0;
  double wall_s = 0.0;
  std::vector<TraceSample> trace;  // with ScenarioOptions::record_trace
};

// Validates (std::invalid_argument naming the option: "--mass: ...", "--object: ...", or the
// URDF loader's "<file>: ..." for the gripper; an object file that the loader refuses, that has no
// collision geometry or fingertips, or that overlaps the open gripper: "--object: <file>: ..."),
// builds the scene, runs it.
ScenarioResult run_scenario(const ScenarioOptions& options);

// The report object of `softfinger simulate --format json`.
nlohmann::json scenario_json(const ScenarioResult& result);
// The same as plain text.
std::string scenario_text(const ScenarioResult& result);

// Writes the trace as CSV to a temporary file next to `path`, then renames it, so a failure
// never leaves a half-written file. Throws std::runtime_error if it cannot write.
// std::invalid_argument (naming --trace) if path exists and is not a regular file
// (cli_format.hpp, require_replaceable_file): a device, FIFO or directory is never replaced.
void write_trace_csv(const std::vector<TraceSample>& trace, const std::filesystem::path& path);

// ---- Model predictions (scenario_predictions.cpp), all from models/ -----------------------------
//
// Each prediction is on the fingertip's own limit surface (FingertipDescription::limit_surface):
// the ellipse of docs/model.md section 6, or the integrated surface of section 10, evaluated by
// integration (models::LimitSurface::boundary_along), not by the solver's table. For both, call
// with a copy of the fingertip whose limit_surface is switched.

// The fingertip with another limit surface (for the other surface's prediction).
plugin::FingertipDescription with_limit_surface(plugin::FingertipDescription fingertip,
                                                models::LimitSurfaceKind surface);

// One patch at normal force N: a = c N^gamma, beta = l / a (hemicylinder) or 1, lambda by
// integration, limits mu N and lambda a mu N (docs/model.md section 6).
struct PatchCapacity {
  double half_width = 0.0;  // a (m)
  double beta = 1.0;
  double pitch = 0.0;         // lambda
  double force_limit = 0.0;   // mu N (N)
  double moment_limit = 0.0;  // lambda a mu N (N m)
};
// contact_length: the hemicylinder's length in contact (m, l = contact_length / 2).
PatchCapacity patch_capacity(const plugin::FingertipDescription& fingertip, double contact_length,
                             double normal_force);

// Ellipse utilisation of one patch carrying tangential force f_t (N) and moment m_z (N m).
double ellipse_utilisation(const PatchCapacity& capacity, double tangential_force, double moment);

// The load one patch carries: tangential force f_t (N) in a direction, moment m_z (N m).
struct PatchLoad {
  double tangential_force = 0.0;
  InPlaneDirection direction;
  double moment = 0.0;
};
// The load's utilisation on the fingertip's limit surface at normal force N: its distance from the
// origin over the surface's radius in its direction (the ellipse's level for the ellipse).
double patch_utilisation(const plugin::FingertipDescription& fingertip, double contact_length,
                         double normal_force, const PatchLoad& load);

// release: N* = W / (2 mu), W = m g (N).
double release_onset_force(double mu, double weight);
// pivot: the N* where one patch carrying W / 2 (in load_direction) and W e / 2 reaches the
// fingertip's limit surface (bisection on N).
double pivot_onset_force(const plugin::FingertipDescription& fingertip, double contact_length,
                         double weight, double offset, InPlaneDirection load_direction = {});
// wrist-rotate: the wrist's theta* (rad from hanging) at grip force N; empty if the grasp holds up
// to horizontal (pi/2), 0 if it cannot even hold the object at the start. Per patch the moment is
// W offset |sin(theta + phase)| / 2: offset is the centre of mass's distance from the grip point in
// the plane of the turn, phase its angle ahead of the wrist (0 for a centre of mass on the bar's
// axis, which then hangs straight down at theta = 0). The weight's direction in the patch turns
// with the wrist about the patch normal, from `hanging` (theta = 0) to `level` (theta = pi/2, at
// right angles to it); only the integrated surface of a hemicylinder depends on it.
std::optional<double> wrist_rotate_onset_angle(const plugin::FingertipDescription& fingertip,
                                               double contact_length, double weight, double offset,
                                               double grip_force, InPlaneDirection hanging = {},
                                               InPlaneDirection level = {0.0, 1.0}, double phase = 0.0);

// The centre of mass's distance and phase for wrist_rotate_onset_angle from its place (x, z) in
// the palm's x-z plane: |(x, z)|, and its angle from the palm's x reduced to (-pi/2, pi/2] (only
// |sin| enters); (|x|, 0) exactly when z is 0.
struct TurnArm {
  double distance = 0.0;  // m
  double phase = 0.0;     // rad
};
TurnArm wrist_rotate_arm(double centre_of_mass_x, double centre_of_mass_z);

}  // namespace softfinger::sim
