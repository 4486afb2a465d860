#include "softfinger/sim/gripper_handle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace softfinger::sim {
namespace {

[[noreturn]] void refuse(const UrdfModel& gripper, const std::string& problem) {
  throw std::invalid_argument(gripper.source() + ": gripper: " + problem);
}

bool has(const std::vector<std::string>& names, std::string_view name) {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

void require_joint(const UrdfModel& gripper, const std::vector<std::string>& joints,
                   std::string_view joint, JointType type, JointDrive drive) {
  if (!has(joints, joint)) refuse(gripper, "needs joint '" + std::string(joint) + "'");
  const bool type_ok =
      gripper.joint_type(joint) == type ||
      (type == JointType::revolute && gripper.joint_type(joint) == JointType::continuous);
  if (!type_ok)
    refuse(gripper, "joint '" + std::string(joint) + "' must be " +
                        (type == JointType::prismatic ? "prismatic" : "revolute"));
  if (gripper.joint_drive(joint) != drive)
    refuse(gripper, "joint '" + std::string(joint) + "' needs a softfinger:drive with mode " +
                        (drive == JointDrive::kinematic ? "kinematic" : "effort") +
                        (drive == JointDrive::kinematic ? " (and the model a fixed base)" : ""));
}

std::string_view finger_joint(FingerSide side) {
  return side == FingerSide::left ? GripperHandle::kLeftFingerJoint
                                  : GripperHandle::kRightFingerJoint;
}

}  // namespace

GripperHandle::GripperHandle(UrdfModel& gripper) : gripper_(&gripper) {
  const std::vector<std::string> joints = gripper.joint_names();
  require_joint(gripper, joints, kLiftJoint, JointType::prismatic, JointDrive::kinematic);
  require_joint(gripper, joints, kRollJoint, JointType::revolute, JointDrive::kinematic);
  require_joint(gripper, joints, kPitchJoint, JointType::revolute, JointDrive::kinematic);
  require_joint(gripper, joints, kLeftFingerJoint, JointType::prismatic, JointDrive::effort);
  require_joint(gripper, joints, kRightFingerJoint, JointType::prismatic, JointDrive::effort);
  for (const std::string_view tip : {kLeftFingertip, kRightFingertip}) {
    bool found = false;
    for (const auto& f : gripper.fingertips()) found = found || f.link == tip;
    if (!found)
      refuse(gripper, "needs a softfinger:fingertip element for link '" + std::string(tip) + "'");
  }
}

void GripperHandle::set_grip_force(double newtons) {
  if (!(newtons >= 0.0))
    throw std::invalid_argument(gripper_->source() + ": grip force: must be >= 0 N (got " +
                                std::to_string(newtons) + ")");
  // set_joint_effort checks the upper bound against each finger's <limit effort>.
  gripper_->set_joint_effort(kLeftFingerJoint, newtons);
  gripper_->set_joint_effort(kRightFingerJoint, newtons);
}

double GripperHandle::grip_force() const {
  return std::max(0.0, gripper_->joint_effort(kLeftFingerJoint));
}

void GripperHandle::open(double newtons) {
  if (!(newtons > 0.0))
    throw std::invalid_argument(gripper_->source() + ": opening force: must be > 0 N (got " +
                                std::to_string(newtons) + ")");
  gripper_->set_joint_effort(kLeftFingerJoint, -newtons);
  gripper_->set_joint_effort(kRightFingerJoint, -newtons);
}

void GripperHandle::set_wrist_angles(double roll, double pitch) {
  // Check pitch before moving anything, so that a refused call leaves the wrist as it was.
  const auto [lower, upper] = gripper_->joint_limits(kPitchJoint);
  if (!(pitch >= lower && pitch <= upper))
    gripper_->set_joint_position(kPitchJoint, pitch);  // throws
  gripper_->set_joint_position(kRollJoint, roll);
  gripper_->set_joint_position(kPitchJoint, pitch);
}

void GripperHandle::set_lift(double z) { gripper_->set_joint_position(kLiftJoint, z); }

std::array<double, 2> GripperHandle::wrist_angles() const {
  return {gripper_->joint_position(kRollJoint), gripper_->joint_position(kPitchJoint)};
}

double GripperHandle::lift() const { return gripper_->joint_position(kLiftJoint); }

void GripperHandle::set_finger_coupling(bool coupled) {
  if (gripper_->has_mimic(kRightFingerJoint))
    gripper_->set_mimic_enabled(kRightFingerJoint, coupled);
}

double GripperHandle::finger_position(FingerSide side) const {
  return gripper_->joint_position(finger_joint(side));
}

const LoadedFingertip& GripperHandle::fingertip(FingerSide side) const {
  return gripper_->fingertip(side == FingerSide::left ? kLeftFingertip : kRightFingertip);
}

}  // namespace softfinger::sim
