#pragma once
// The scene every grasp scenario shares (private to sim/src/scenario_*.cpp): a Bullet world with
// the soft-finger solver, the gripper URDF (fixed base, kinematic wrist, force-controlled
// fingers), the object URDF placed at the grip point, optionally a table, and the per-step
// measurements (relative motion of the object in the grasp, patch reports, trace).
//
// Grasping (grasp()): while the fingers close and the grip force builds up, the object is held
// in place (linear and angular factors 0, no gravity) so that the first, one-sided contact cannot
// push or tilt it; then it is released and gravity is faded in smoothly, so that the grasp takes
// the weight without a jolt. The lift scenario skips the holding: its object rests on the table.
#include <memory>
#include <optional>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "softfinger/plugin/soft_finger_solver.hpp"
#include "softfinger/sim/gripper_handle.hpp"
#include "softfinger/sim/scenarios.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim::detail {

// The options with every default filled in and checked.
struct ResolvedScenario {
  ScenarioOptions options;
  GraspObject object = GraspObject::box;
  std::filesystem::path gripper_urdf, object_urdf;
  double offset = 0.0;  // m (bar)
  bool table = false;
  btTransform wrist_start = btTransform::getIdentity();  // base pose of the gripper
  double pitch_start = 0.0;                              // rad
};
ResolvedScenario resolve(const ScenarioOptions& options);

// Motion of the object relative to the left fingertip since the grasp was completed.
struct RelativeMotion {
  double speed = 0.0;  // m/s, of the object's material point at the grip centre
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
  double mass() const { return mass_; }
  double weight() const { return mass_ * kGravity; }
  const plugin::FingertipDescription& fingertip() const { return fingertip_; }
  double contact_length() const { return contact_length_; }
  double wrist_pitch() const { return pitch_; }
  void set_wrist_pitch(double pitch);
  void set_lift(double z);

  RelativeMotion relative_motion() const;
  // Patch reports of this step between a fingertip and the object (left, right; empty if none).
  std::optional<plugin::PatchReport> patch(FingerSide side) const;
  double largest_utilisation() const;
  bool moving_in_grasp() const;  // relative speed or spin above the onset thresholds

  std::vector<TraceSample>& trace() { return trace_; }

 private:
  void record_trace();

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
  btRigidBody* object_body_ = nullptr;
  btRigidBody* tips_[2] = {nullptr, nullptr};
  plugin::FingertipDescription fingertip_;
  double contact_length_ = 0.0;
  double mass_ = 0.0;
  double pitch_ = 0.0;
  btTransform reference_in_tip_ = btTransform::getIdentity();  // object in the left tip frame
  btVector3 grip_centre_in_object_{0, 0, 0};                    // object frame
  long steps_ = 0;
  std::vector<TraceSample> trace_;
};

}  // namespace softfinger::sim::detail
