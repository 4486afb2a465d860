#pragma once
// A URDF effort drive: a joint motor whose force (prismatic, N) or torque (revolute, N m) is a
// setpoint, bounded in speed by <limit velocity>. One Bullet constraint between the joint's parent
// and child, with up to two rows along the joint's own coordinate q:
//
//   effort row   impulse bounds lo = hi = effort * dt. Bullet clamps every row's accumulated
//                impulse to its bounds, so this row applies exactly effort * dt at the first
//                sweep, whatever the iteration count, the time step or warm starting. (A velocity
//                motor bounded by the effort reaches its bound only by accumulation, about
//                m_eff * v_target per sweep: at 10 sweeps and 4 ms steps the grasp scenarios'
//                fingers pressed too lightly, and hold read 32 % above its predicted utilisation.)
//   speed row    one-sided, target q' = sign(effort) * <limit velocity>, impulse between
//                -2 |effort| * dt and 0 on the effort's side, so that the motor's net force stays
//                within +-|effort| (it brakes with at most its effort). It is included only at the
//                first step after the drive is switched on or reversed, and while the joint moves
//                at half its speed limit or more at the start of a step. A joint held by a contact
//                (a finger pressing on an object) moves far more slowly, and a speed row present
//                there would brake the effort row's impulse at the first sweep and give it back
//                only by accumulation: the shortfall that the effort row exists to remove.
//
// Joint coordinate (frames as in the joint's btGeneric6DofSpring2, x = the axis, a in world):
//   prismatic   q = (p_C - p_P) . a; its rate is J v with
//               parent: linear -a, angular -((p_C - x_P) x a);  child: linear a, angular
//               (p_C - x_C) x a   (p_P, p_C the frame origins on parent and child, x the centres
//               of mass): a force along a acting at p_C on the child and its reaction on the
//               parent along the same line, so the drive exerts no net moment.
//   revolute    q' = a . (w_C - w_P); parent angular -a, child angular a.
#include <btBulletDynamicsCommon.h>

namespace softfinger::sim::detail {

class EffortDrive final : public btTypedConstraint {
 public:
  // frame_in_parent / frame_in_child: the joint's constraint frames in the bodies' frames.
  EffortDrive(btRigidBody& parent, btRigidBody& child, const btTransform& frame_in_parent,
              const btTransform& frame_in_child, bool prismatic, double velocity_limit);

  // N or N m; 0 switches the drive off (no rows).
  void set_effort(double effort);
  double effort() const { return double(effort_); }

  // q' (m/s or rad/s) from the bodies' current velocities.
  btScalar joint_rate() const;

  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  // No tunable ERP/CFM: neither row corrects a position error.
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

 private:
  struct Jacobian {
    btVector3 parent_linear, parent_angular, child_linear, child_angular;
  };
  Jacobian jacobian() const;

  btTransform frame_in_parent_;
  btTransform frame_in_child_;
  bool prismatic_;
  btScalar velocity_limit_;
  btScalar effort_ = 0;
  bool switched_on_ = false;  // set_effort turned the drive on or reversed it since the last step
  bool speed_row_ = false;    // decided in getInfo1, for the getInfo2 that follows
};

}  // namespace softfinger::sim::detail
