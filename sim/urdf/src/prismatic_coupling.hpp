#pragma once
// URDF <mimic> between two prismatic joints that share a kinematic parent link, as one Bullet
// constraint row: q_follower = multiplier * q_leader + offset. The gripper's fingers use it the
// way a real parallel gripper uses its rack and pinion: both fingers keep the same opening, so a
// grasp cannot drift sideways between two force-controlled fingers (with force control alone the
// object and both fingers are free to translate together along the grip axis).
//
// Joint position of a prismatic joint (frames as in its btGeneric6DofSpring2, x = the axis):
//   q = (p_C - p_P) . a,   p_P = joint frame origin on the parent, a its x axis (world),
//                          p_C = the matching point on the child.
//   q' = a . (v_C + w_C x r_C) - a . (v_P + w_P x (p_P - x_P)) + (p_C - p_P) . (w_P x a)
// with r_C = p_C - x_C (x = centre of mass). The row g = q_f - m q_l - offset has the Jacobian
//   leader (body A):   linear -m a_l,  angular -m (r_l x a_l)
//   follower (body B): linear  a_f,    angular  r_f x a_f
// and target J v = -erp fps g - (parent terms of g'), the parent being kinematic (its velocity
// is prescribed, so it is not a body of the row). At a symmetric grasp the row carries no force,
// so each finger's contact force stays its own motor's setpoint.
#include <btBulletDynamicsCommon.h>

namespace softfinger::sim::detail {

class PrismaticCoupling final : public btTypedConstraint {
 public:
  // One prismatic joint: its child body and the 6-dof constraint frames (x = joint axis) in the
  // parent's and the child's body frames.
  struct Slide {
    btRigidBody* child;
    btTransform frame_in_parent;
    btTransform frame_in_child;
  };

  PrismaticCoupling(const btRigidBody& parent, const Slide& leader, const Slide& follower,
                    double multiplier, double offset);

  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  // No tunable ERP/CFM of its own: the world's defaults apply.
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

  // q_follower - multiplier * q_leader - offset (m), from the bodies' current poses.
  btScalar error() const;

 private:
  struct SlideState {
    btVector3 axis;        // a, world
    btVector3 on_parent;   // p_P
    btVector3 on_child;    // p_C
    btScalar position;     // q
    btScalar parent_rate;  // the parent's share of q'
  };
  SlideState state(const Slide& slide) const;

  const btRigidBody* parent_;
  Slide leader_;
  Slide follower_;
  btScalar multiplier_;
  btScalar offset_;
};

}  // namespace softfinger::sim::detail
