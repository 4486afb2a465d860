#include "prismatic_coupling.hpp"

namespace softfinger::sim::detail {

// GEAR_CONSTRAINT_TYPE: Bullet's own coupling of two joints (angular); the type only matters to
// Bullet's serializer, which this constraint does not support.
PrismaticCoupling::PrismaticCoupling(const btRigidBody& parent, const Slide& leader,
                                     const Slide& follower, double multiplier, double offset)
    : btTypedConstraint(GEAR_CONSTRAINT_TYPE, *leader.child, *follower.child),
      parent_(&parent),
      leader_(leader),
      follower_(follower),
      multiplier_(btScalar(multiplier)),
      offset_(btScalar(offset)) {}

PrismaticCoupling::SlideState PrismaticCoupling::state(const Slide& slide) const {
  const btTransform& parent = parent_->getCenterOfMassTransform();
  const btTransform frame = parent * slide.frame_in_parent;
  SlideState s;
  s.axis = frame.getBasis().getColumn(0);
  s.on_parent = frame.getOrigin();
  s.on_child = slide.child->getCenterOfMassTransform() * slide.frame_in_child.getOrigin();
  s.position = (s.on_child - s.on_parent).dot(s.axis);
  const btVector3& v = parent_->getLinearVelocity();
  const btVector3& w = parent_->getAngularVelocity();
  s.parent_rate = -s.axis.dot(v + w.cross(s.on_parent - parent.getOrigin())) +
                  (s.on_child - s.on_parent).dot(w.cross(s.axis));
  return s;
}

btScalar PrismaticCoupling::error() const {
  return state(follower_).position - multiplier_ * state(leader_).position - offset_;
}

void PrismaticCoupling::getInfo1(btConstraintInfo1* info) {
  info->m_numConstraintRows = 1;
  info->nub = 1;
}

void PrismaticCoupling::getInfo2(btConstraintInfo2* info) {
  const SlideState l = state(leader_);
  const SlideState f = state(follower_);
  const btVector3 r_l = l.on_child - leader_.child->getCenterOfMassPosition();
  const btVector3 r_f = f.on_child - follower_.child->getCenterOfMassPosition();
  const btVector3 j1_linear = -multiplier_ * l.axis;
  const btVector3 j1_angular = -multiplier_ * r_l.cross(l.axis);
  const btVector3 j2_linear = f.axis;
  const btVector3 j2_angular = r_f.cross(f.axis);
  for (int i = 0; i < 3; ++i) {
    info->m_J1linearAxis[i] = j1_linear[i];
    info->m_J1angularAxis[i] = j1_angular[i];
    info->m_J2linearAxis[i] = j2_linear[i];
    info->m_J2angularAxis[i] = j2_angular[i];
  }
  const btScalar g = f.position - multiplier_ * l.position - offset_;
  const btScalar parent_rate = f.parent_rate - multiplier_ * l.parent_rate;
  info->m_constraintError[0] = -info->erp * info->fps * g - parent_rate;
  // Bounds stay at +-infinity (set by the solver on entry): the coupling is rigid.
}

}  // namespace softfinger::sim::detail
