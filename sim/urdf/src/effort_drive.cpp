#include "effort_drive.hpp"

namespace softfinger::sim::detail {

// D6_SPRING_2_CONSTRAINT_TYPE: the drive belongs to a btGeneric6DofSpring2 joint; the type only
// matters to Bullet's serializer, which this constraint does not support.
EffortDrive::EffortDrive(btRigidBody& parent, btRigidBody& child,
                         const btTransform& frame_in_parent, const btTransform& frame_in_child,
                         bool prismatic, double velocity_limit)
    : btTypedConstraint(D6_SPRING_2_CONSTRAINT_TYPE, parent, child),
      frame_in_parent_(frame_in_parent),
      frame_in_child_(frame_in_child),
      prismatic_(prismatic),
      velocity_limit_(btScalar(velocity_limit)) {}

EffortDrive::Jacobian EffortDrive::jacobian() const {
  const btTransform& parent = m_rbA.getCenterOfMassTransform();
  const btVector3 axis = parent.getBasis() * frame_in_parent_.getBasis().getColumn(0);
  if (!prismatic_) return {btVector3(0, 0, 0), -axis, btVector3(0, 0, 0), axis};
  const btVector3 on_child = m_rbB.getCenterOfMassTransform() * frame_in_child_.getOrigin();
  return {-axis, -(on_child - parent.getOrigin()).cross(axis), axis,
          (on_child - m_rbB.getCenterOfMassPosition()).cross(axis)};
}

void EffortDrive::set_effort(double effort) {
  const btScalar next = btScalar(effort);
  if (next != 0 && !(next * effort_ > 0)) switched_on_ = true;  // from off, or reversed
  effort_ = next;
}

btScalar EffortDrive::joint_rate() const {
  const Jacobian j = jacobian();
  return j.parent_linear.dot(m_rbA.getLinearVelocity()) +
         j.parent_angular.dot(m_rbA.getAngularVelocity()) +
         j.child_linear.dot(m_rbB.getLinearVelocity()) +
         j.child_angular.dot(m_rbB.getAngularVelocity());
}

void EffortDrive::getInfo1(btConstraintInfo1* info) {
  speed_row_ = false;
  if (effort_ == 0) {
    info->m_numConstraintRows = 0;
    info->nub = 0;
    return;
  }
  const btScalar rate_along_effort = effort_ > 0 ? joint_rate() : -joint_rate();
  speed_row_ = switched_on_ || rate_along_effort >= btScalar(0.5) * velocity_limit_;
  switched_on_ = false;
  info->m_numConstraintRows = speed_row_ ? 2 : 1;
  info->nub = 0;
}

void EffortDrive::getInfo2(btConstraintInfo2* info) {
  const Jacobian j = jacobian();
  const int rows = speed_row_ ? 2 : 1;
  for (int row = 0; row < rows; ++row) {
    const int s = row * info->rowskip;
    for (int i = 0; i < 3; ++i) {
      info->m_J1linearAxis[s + i] = j.parent_linear[i];
      info->m_J1angularAxis[s + i] = j.parent_angular[i];
      info->m_J2linearAxis[s + i] = j.child_linear[i];
      info->m_J2angularAxis[s + i] = j.child_angular[i];
    }
  }
  const btScalar impulse = effort_ / info->fps;  // signed, N s or N m s
  info->m_constraintError[0] = 0;
  info->m_lowerLimit[0] = impulse;
  info->m_upperLimit[0] = impulse;
  if (!speed_row_) return;
  const int s = info->rowskip;
  info->m_constraintError[s] = effort_ > 0 ? velocity_limit_ : -velocity_limit_;
  info->m_lowerLimit[s] = effort_ > 0 ? -2 * impulse : 0;
  info->m_upperLimit[s] = effort_ > 0 ? 0 : -2 * impulse;
}

}  // namespace softfinger::sim::detail
