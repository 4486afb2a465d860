#pragma once
// The parallel gripper of urdf/gripper_*.urdf as the simulation drives it: a kinematic wrist
// (lift along the base z, roll about the approach axis, pitch about the grip axis through both
// fingertips) and two force-controlled fingers.
//
// A gripper URDF must have (the names are the contract, checked by the constructor):
//   kinematic joints  lift (prismatic), wrist_roll, wrist_pitch (revolute)
//   effort joints     left_finger, right_finger (prismatic; +position closes; <limit effort> is
//                     the largest grip force)
//   fingertips        left_fingertip, right_fingertip (softfinger:fingertip elements)
//   optionally        <mimic joint="left_finger"/> on right_finger (urdf/ grippers have it)
// and be loaded with UrdfLoadOptions::fixed_base.
//
// The grip force is an exact setpoint: each finger's motor pushes towards closing with a force
// bounded by it and a target speed it does not reach while the fingertips press on an object, so
// every step it applies exactly the setpoint (see UrdfModel::set_joint_effort).
#include <array>
#include <string_view>

#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim {

enum class FingerSide { left, right };

class GripperHandle {
 public:
  static constexpr std::string_view kLiftJoint = "lift";
  static constexpr std::string_view kRollJoint = "wrist_roll";
  static constexpr std::string_view kPitchJoint = "wrist_pitch";
  static constexpr std::string_view kLeftFingerJoint = "left_finger";
  static constexpr std::string_view kRightFingerJoint = "right_finger";
  static constexpr std::string_view kLeftFingertip = "left_fingertip";
  static constexpr std::string_view kRightFingertip = "right_fingertip";

  // Keeps a reference: the model must outlive the handle. Throws std::invalid_argument
  // "<file>: gripper: <what is missing>" if the model is not a gripper as described above.
  explicit GripperHandle(UrdfModel& gripper);

  // Each finger presses with `newtons` (N, 0 to the finger's <limit effort>); 0 lets go of the
  // fingers (no force, they stay where they are).
  void set_grip_force(double newtons);
  double grip_force() const;
  // Drives both fingers apart with `newtons` (N, > 0, up to the limit) until they are fully open.
  void open(double newtons);

  // Wrist roll about the approach axis and pitch about the grip axis (rad, within the joints'
  // limits), and lift along the base z (m). They move the kinematic wrist at once; ramp them once
  // per step for a smooth motion (see UrdfModel::set_joint_position).
  void set_wrist_angles(double roll, double pitch);
  void set_lift(double z);
  std::array<double, 2> wrist_angles() const;  // {roll, pitch}, rad
  double lift() const;                         // m

  // Whether right_finger follows left_finger (its <mimic>; on after loading, and a no-op for a
  // gripper URDF without the mimic). On keeps a grasp of a free object centred with each fingertip
  // at exactly the grip force; off lets each finger press on a fixed object with exactly the grip
  // force (coupled, the two share twice the grip force there in an undetermined split).
  void set_finger_coupling(bool coupled);

  double finger_position(FingerSide side) const;  // m, 0 fully open
  const LoadedFingertip& fingertip(FingerSide side) const;
  UrdfModel& model() const { return *gripper_; }

 private:
  UrdfModel* gripper_;
};

}  // namespace softfinger::sim
