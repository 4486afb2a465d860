#pragma once
// The scene every grasp scenario shares (private to sim/scenarios/src/scenario_*.cpp): a Bullet world with
// the soft-finger solver, the gripper URDF (fixed base, kinematic wrist, force-controlled
// fingers), the object URDF placed at the grip point, optionally a table, and the per-step
// measurements (relative motion of the object in the grasp, patch reports, trace).
//
// Grasping (grasp()): while the fingers close and the grip force builds up, the object is held
// in place (linear and angular factors 0, no gravity) so that the first, one-sided contact cannot
// push or tilt it; the fingers have closed when both fingertips have a patch, or one has and the
// fingers have stopped (on the held object the coupled fingers' push can all go to one side);
// then it is released and gravity is faded in smoothly, so that the grasp takes the weight
// without a jolt. The lift scenario skips the holding: its object rests on the table.
#include <btBulletDynamicsCommon.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softfinger/plugin/soft_finger_solver.hpp"
#include "softfinger/sim/gripper_handle.hpp"
#include "softfinger/sim/scenarios.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim::detail {

// A URDF object file as the scenarios grasp it (scenarios.hpp, Objects), measured with the object
// loaded alone at the origin, where its root link's frame is the world's.
struct ObjectGeometry {
  std::string root_link;
  int links = 0;
  double mass = 0.0;                     // kg, every link
  btVector3 centre_of_mass{0, 0, 0};     // every link's, root link frame
  // The extent of the collision geometry along the root link's axes (margins included; from the
  // shapes' supporting points, so exact for a shape turned in its link, unlike an AABB).
  btVector3 low{0, 0, 0}, high{0, 0, 0};
};
// Loads `file` into a scratch world. Throws std::invalid_argument "<option>: <why>" for a file the
// loader refuses (its message names the file), one without collision geometry, and a gripper (one
// with softfinger:fingertip elements).
ObjectGeometry measure_object_file(const std::filesystem::path& file, std::string_view option);
using ObjectGeometries = std::map<std::filesystem::path, ObjectGeometry>;

// The extent [low, high] of a body's collision shape along a unit direction of the world, from its
// supporting points (exact for convex shapes and compounds of them); empty for an empty shape.
std::optional<std::pair<double, double>> extent_along(const btCollisionObject& body,
                                                      const btVector3& direction);

// The options with every default filled in and checked.
struct ResolvedScenario {
  ScenarioOptions options;
  ScenarioObject object = GraspObject::box;
  std::optional<ObjectGeometry> object_geometry;  // an object file's
  std::filesystem::path gripper_urdf, object_urdf;
  double offset = 0.0;  // m (bar, object files): centre of mass from the grip point along x
  // The object's root link frame in the grip frame (the palm's): identity for the built-ins, whose
  // link frame is the grip point; with a perturbed grasp (ScenarioOptions::grasp) shifted and turned
  // in the grip frame.
  btTransform object_in_grip = btTransform::getIdentity();
  // m, the centre of mass from the grip point in the palm's x-z plane, perturbation included
  // (scenarios.hpp, Perturbed grasps): (offset, 0) for an unperturbed grasp.
  double centre_of_mass_x = 0.0, centre_of_mass_z = 0.0;
  double grip_force = 0.0;  // N: the set force, or where a ramp starts
  bool table = false;
  btTransform wrist_start = btTransform::getIdentity();  // base pose of the gripper
  double pitch_start = 0.0;                              // rad
};
// Measures an object file (measure_object_file, option "--object") unless `measured` has it, and
// adds it there.
ResolvedScenario resolve(const ScenarioOptions& options, ObjectGeometries* measured = nullptr);

// Each fingertip's patch on the object at one step (left, right; empty where it has none).
struct PatchesAtStep {
  std::optional<ScenarioPatch> sides[2];
  double time = 0.0;  // s
};

// Motion of the object relative to the left fingertip since the grasp was completed.
struct RelativeMotion {
  // m/s, of the object's material point at the grip centre, across the grip axis
  double speed = 0.0;
  double spin = 0.0;   // rad/s, relative angular velocity
  double slide = 0.0;  // m, displacement of that point
  double turn = 0.0;   // rad, rotation
};

class ScenarioScene {
 public:
  explicit ScenarioScene(const ResolvedScenario& scenario);
  ~ScenarioScene();
  ScenarioScene(const ScenarioScene&) = delete;
  ScenarioScene& operator=(const ScenarioScene&) = delete;

  // Closes the fingers at `grip_force` and hands the object's weight to the grasp (see above);
  // afterwards the relative-motion reference is the object's pose in the grasp.
  void grasp(double grip_force);
  // One step of dt with the gripper's current setpoints; records a trace row if asked.
  void step();

  GripperHandle& gripper() { return *handle_; }
  btRigidBody& object() { return *object_body_; }
  double time_step() const { return dt_; }
  double time() const { return double(steps_) * dt_; }
  long steps() const { return steps_; }
  // Steps in which a fingertip patch was outside the model (PatchReport::outside_model).
  long steps_outside_model() const { return steps_outside_model_; }
  double mass() const { return mass_; }
  double weight() const { return mass_ * kGravity; }
  const plugin::FingertipDescription& fingertip() const { return fingertip_; }
  double contact_length() const { return contact_length_; }
  // Bullet's spinning friction set on the fingertips (m), 0 unless the friction is native.
  double native_spinning_friction() const { return native_spinning_friction_; }
  // Whether the patches' reported utilisation reaches 1 at the onset: soft-finger patches with the
  // solver's joint coupling (see grip_ramp_rate).
  bool onset_at_full_utilisation() const {
    return scenario_.options.joint_coupling && scenario_.options.friction == plugin::ContactFriction::soft;
  }
  double native_rolling_friction() const { return native_rolling_friction_; }
  double wrist_pitch() const { return pitch_; }
  void set_wrist_pitch(double pitch);
  void set_lift(double z);
  // The direction of gravity in the patch plane (along the fingertip's cylinder axis, across it)
  // with the wrist at `pitch` (roll 0), from the gripper's kinematics alone; for the predictions,
  // before grasp(): it moves the wrist there and back.
  InPlaneDirection gravity_in_patch(double pitch);

  // Relative to the left fingertip (the slide and turn since grasp(), speed and spin now), or
  // speed and spin relative to the given fingertip (slide and turn then 0).
  RelativeMotion relative_motion() const;
  RelativeMotion relative_motion(FingerSide side) const;
  // The object's grasped (root) URDF link frame in the world (the bar's axis is its x).
  btTransform object_link_pose() const;
  const std::string& grasped_link() const { return object_link_; }
  int object_links() const { return int(object_bodies_.size()); }
  double grasped_width() const { return grasped_width_; }  // m, along the grip axis
  // Patch reports of this step between a fingertip and the object (left, right; empty if none).
  std::optional<plugin::PatchReport> patch(FingerSide side) const;
  // Both, for the report, with this step's time.
  PatchesAtStep patches() const;
  double largest_utilisation() const;
  bool moving_in_grasp() const;  // relative speed or spin above the onset thresholds

  std::vector<TraceSample>& trace() { return trace_; }

 private:
  void record_trace();
  void record_patch_frame_in_palm();
  void use_native_friction();
  void load_object(const btTransform& grip_frame);
  void set_object_mass(double mass);
  void require_object_clear_of_gripper() const;
  void measure_object_in_grasp(const btTransform& grip_frame);
  double contact_length_on_face(const btTransform& grip_frame) const;
  std::pair<double, double> object_extent(const btVector3& direction) const;
  bool is_object(const btCollisionObject* body) const;
  // Unit vector along the line through both fingertips (zero if they coincide). Relative motion
  // along it is the fingertips' indentation changing, not slip, and is left out of speed and
  // slide.
  btVector3 grip_axis() const;

  ResolvedScenario scenario_;
  double dt_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<plugin::SoftFingerSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::optional<UrdfModel> gripper_model_, object_model_;
  std::unique_ptr<GripperHandle> handle_;
  std::unique_ptr<btCollisionShape> table_shape_;
  std::unique_ptr<btRigidBody> table_;
  btRigidBody* object_body_ = nullptr;      // the grasped (root) link
  std::vector<btRigidBody*> object_bodies_;  // every link of the object, the root first
  std::string object_link_;
  double grasped_width_ = 0.0;
  double object_bottom_ = 0.0;  // m, world z of the object's lowest point (lift's table top)
  btRigidBody* tips_[2] = {nullptr, nullptr};
  plugin::FingertipDescription fingertip_;
  double contact_length_ = 0.0;
  btVector3 tip_axis_in_palm_{0, 0, 1}, grip_normal_in_palm_{0, 1, 0};  // unit, palm frame
  btVector3 tip_centre_in_palm_{0, 0, 0};  // the left fingertip's centre as loaded, palm frame
  double native_spinning_friction_ = 0.0, native_rolling_friction_ = 0.0;
  double mass_ = 0.0;
  double pitch_ = 0.0;
  btTransform reference_in_tip_ = btTransform::getIdentity();  // object in the left tip frame
  btVector3 grip_centre_in_object_{0, 0, 0};                   // object frame
  long steps_ = 0;
  long steps_outside_model_ = 0;
  std::vector<TraceSample> trace_;
};

}  // namespace softfinger::sim::detail

namespace softfinger::sim::detail {

// The protocol of each scenario (scenario_<name>.cpp): fills the outcome (its prediction and
// measurement), ratio and slipped of `result` (the caller fills the rest).
void run_hold(ScenarioScene& scene, double grip_force, ScenarioResult& result);
void run_release(ScenarioScene& scene, double grip_force, ScenarioResult& result);
void run_pivot(ScenarioScene& scene, double grip_force, ScenarioResult& result);
void run_wrist_rotate(ScenarioScene& scene, double grip_force, ScenarioResult& result);
void run_lift(ScenarioScene& scene, double grip_force, ScenarioResult& result);

// hold and lift: holds for `seconds` and returns the measured utilisation (mean over the second
// half), slide and turn; sets result's slipped (gross slip) and its ratio against
// `predicted_utilisation`.
HoldMeasurement hold_and_measure(ScenarioScene& scene, double seconds, double predicted_utilisation,
                                 ScenarioResult& result);

// The angle of a direction in the patch plane from the cylinder axis, in [0, pi/2] (the surfaces
// are symmetric about the axis and across it).
double load_angle_from_axis(InPlaneDirection direction);

// Default grip force (N) of a scenario when --grip-force is not given.
double default_grip_force(Scenario scenario);

// Mean of the two patches' normal forces and largest utilisation this step (0 if a patch is
// missing).
struct GraspSnapshot {
  double normal_force = 0.0;
  double utilisation = 0.0;       // largest of the two
  double mean_utilisation = 0.0;  // mean of the two
};
GraspSnapshot snapshot(const ScenarioScene& scene);

}  // namespace softfinger::sim::detail

namespace softfinger::sim::detail {

// Relative ramp rates of the grip force (1/s, dN/dt = -rate N): fast while the mean patch
// utilisation is below kSlowRampUtilisation, slow after. The detection lag at the slow rate:
// once N falls below the onset N*, the excess load grows like q r t (q = d ln capacity / d ln N,
// 1 for release, 1 + gamma for a pure moment) and the object reaches the threshold speed v after
// t = sqrt(2 v / (acc q r)), i.e. N lags by r t = sqrt(2 v r / (acc q)). For release (acc = g,
// v = kSlipSpeed, r = 0.03) that is 1.1e-3 of N*; for the pivot's spin (angular acceleration per
// unit excess W e / I ~ 25 rad/s^2 for the default bar, q = 1.5, v = kSlipSpin) 1.8e-3.
// With the solver's joint coupling and the soft-finger patches, the ramp runs at an intermediate
// rate between kSlowRampUtilisation and kFineRampUtilisation: there the onsets come at a mean
// utilisation of 0.9988 to 1 (pivot and release at every setting of tests/sim/settings_matrix.cpp,
// measured), so they are still measured at the slow rate. Without the coupling the patches have not converged and the
// onset comes at a utilisation of 0.96 to 0.97, inside the band, where the intermediate rate made
// it 2 % late (hemisphere pivot, 100 iterations); with Bullet's own friction the reported
// utilisation is the model's measure of another law. Those keep the slow rate from
// kSlowRampUtilisation.
inline constexpr double kFastGripRate = 2.0;  // 0.2 % a 1 ms step, quasi-static for the grasp
inline constexpr double kApproachGripRate = 0.1;
inline constexpr double kSlowGripRate = 0.03;

// The ramp rate at a mean patch utilisation (the last step's before the motion began);
// approach_band: whether the intermediate band applies (above).
inline double grip_ramp_rate(double mean_utilisation, bool approach_band) {
  if (mean_utilisation < kSlowRampUtilisation) return kFastGripRate;
  if (approach_band && mean_utilisation < kFineRampUtilisation) return kApproachGripRate;
  return kSlowGripRate;
}

// The outcome of ramping a quantity until the object moves in the grasp.
struct Onset {
  std::optional<double> value;  // the ramped quantity at the first moving step; empty: none
  GraspSnapshot before;         // the grasp at the last step before the motion began
  double time = 0.0;            // s
  // The patches there (OnsetDetector::patches_before), with an onset.
  std::optional<PatchesAtStep> patches_before;
  PatchesAt patches_at = PatchesAt::before_onset;
};

// Onset of gross slip while a quantity (grip force, wrist angle) is ramped. The grasp is
// statically indeterminate: the solver shares the load between the two patches unevenly, so one
// patch can reach its limit and let go by a micrometre while the other takes the difference and
// the grasp holds on. Such a micro-slip is not the onset. The onset is the start of the motion
// that carries the object out of the grasp: the value of the ramped quantity at the first step of
// an unbroken run of steps moving above kSlipSpeed / kSlipSpin that ends with the object moved
// by more than kGrossSlide or turned by more than kGrossTurn relative to the fingertips.
// (Tolerating short still gaps inside the run was tried and is worse: the solver's jitter during
// the fast part of a ramp then starts the run far too early, +6 % to +38 % in pivot.) Near onset
// the grasp can stick-slip, which breaks the run and makes the onset late: pivot -0.5 % to
// -0.65 % (measured), while both patches report utilisation 1 within 0.05 % of the predicted N*.
inline constexpr double kGrossSlide = 0.5e-3;  // m
inline constexpr double kGrossTurn = 0.01;     // rad

class OnsetDetector {
 public:
  // Call once per step with the ramped value of that step; true once gross slip is reached.
  bool update(const ScenarioScene& scene, double value);
  bool moving() const { return streak_start_.has_value(); }
  std::optional<double> onset() const { return onset_; }
  double onset_time() const { return onset_time_; }
  // The patches at the last step watched that was not moving (once the onset is found: the step
  // before its motion began), or, if every step watched so far was moving, at the first step of
  // the motion (patches_at() onset). Empty before the first update.
  const std::optional<PatchesAtStep>& patches_before() const { return patches_before_; }
  PatchesAt patches_at() const { return patches_at_; }

 private:
  std::optional<double> streak_start_, onset_;
  double streak_time_ = 0.0, onset_time_ = 0.0;
  std::optional<PatchesAtStep> patches_before_;
  PatchesAt patches_at_ = PatchesAt::before_onset;
};

// Sets result's patches, patches_at and patches_time_s.
void record_patches(const PatchesAtStep& patches, PatchesAt at, ScenarioResult& result);
// The detector's patches_before (an onset's), if it has them.
void record_patches(const OnsetDetector& detector, ScenarioResult& result);

// Ramps the grip force down from `start` (N) until the object moves in the grasp or the force
// reaches `floor` (N). Onset at the start itself (moving already) gives value = start.
Onset ramp_grip_force_down(ScenarioScene& scene, double start, double floor);

// A grip-force ramp's onset (release and pivot): the measured onset force with the grasp's state
// just before it; sets result's slipped and measured / predicted, and with an onset its patches
// (record_patches). utilisation_before is the patch utilisation that scenario reports (one
// patch's, or the mean of the two).
GripForceRampMeasurement record_grip_force_onset(const Onset& onset, double start, double predicted,
                                                 double utilisation_before, ScenarioResult& result);

}  // namespace softfinger::sim::detail
