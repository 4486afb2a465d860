#pragma once
// Bullet's Featherstone solver (btMultiBodyConstraintSolver) with soft-finger friction on the
// contacts of fingertips that are multibody links (docs/model.md section 6; docs/bullet.md
// "Multibody worlds").
//
// Use (an existing btMultiBodyDynamicsWorld `world`, a link collider `tip` of a multibody in it):
//
//   softfinger::plugin::MultiBodySoftFingerSolver solver;   // outlives the world's use of it
//   solver.attach(world);                                   // world.setMultiBodyConstraintSolver(&solver)
//   solver.register_fingertip(tip, softfinger::plugin::FingertipDescription{});
//   world.stepSimulation(dt, 0, dt);
//   for (const auto& patch : solver.patch_reports()) { ... }  // as SoftFingerSolver's
//
// The patch is SoftFingerSolver's: the same geometry, law and block (fingertip_patch.hpp; one
// implementation), and the same PatchReport. What differs is how its three rows (two tangential
// forces and the spin moment at the patch centre) reach the bodies: on a multibody side through
// the link's Jacobian in the multibody's generalised velocities (btMultiBody::
// fillConstraintJacobianMultiDof) and its response to a unit impulse
// (calcAccelerationDeltasMultiDof), so that the patch's effective mass is the articulated one
// J M^-1 J^T of both sides; on a rigid-body side (an object that is a btRigidBody) through its
// solver body, as in SoftFingerSolver. The joints are exact in reduced coordinates, so nothing
// like SoftFingerSolver's joint coupling is needed. Contacts between other bodies keep Bullet's
// own friction.
//
// Objects may be rigid bodies or multibody links (another multibody's, or the same one's). The
// fingertip's own contact rows are Bullet's (its normal rows); their friction, rolling and
// spinning coefficients are set to zero for the conversion only, so the patch holds all of the
// contact's friction.
//
// Bullet's settings this solver reads: SOLVER_USE_WARMSTARTING warm-starts the patches from the
// same pair's friction of the previous step (clamped into the limits at that step's normal
// force); the multibody normal rows are warm-started by Bullet only with
// SOLVER_USE_ARTICULATED_WARMSTARTING. Split impulse does not apply to multibody rows.
//
// Misuse is refused: attach() takes only a btMultiBodyDynamicsWorld (SoftFingerSolver::attach
// refuses one), a step by a world the solver is not attached to throws std::logic_error, and so
// does patch_reports() once the world steps with another solver.
#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#if defined(SOFTFINGER_DOUBLE) != defined(BT_USE_DOUBLE_PRECISION)
#error "softfinger::plugin and this translation unit disagree on BT_USE_DOUBLE_PRECISION"
#endif

#include <vector>

#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/fingertip_patch.hpp"

namespace softfinger::plugin {

class MultiBodySoftFingerSolver : public btMultiBodyConstraintSolver {
 public:
  MultiBodySoftFingerSolver();
  ~MultiBodySoftFingerSolver() override;
  MultiBodySoftFingerSolver(const MultiBodySoftFingerSolver&) = delete;
  MultiBodySoftFingerSolver& operator=(const MultiBodySoftFingerSolver&) = delete;

  // Makes this the world's multibody constraint solver (setMultiBodyConstraintSolver: the one
  // its islands are solved by) and the world whose links can be registered. Throws
  // std::logic_error if already attached to another world.
  void attach(btMultiBodyDynamicsWorld& world);
  btMultiBodyDynamicsWorld* world() const { return world_; }

  // Makes the link a fingertip (validates the description; throws std::invalid_argument naming
  // the field, or if the link's collider is not in the attached world; std::logic_error if the
  // solver is not attached). Registering it again replaces its description. Returns its index.
  int register_fingertip(btMultiBodyLinkCollider& link, const FingertipDescription& fingertip);
  // Returns false if the body was not registered. The body is not read (it may be deleted).
  bool unregister_fingertip(const btCollisionObject& body);
  const FingertipDescription* fingertip_description(const btCollisionObject& body) const;
  int fingertip_count() const { return fingertips_.size(); }

  // from_contact by default (PatchGeometry in fingertip_patch.hpp).
  void set_patch_geometry(PatchGeometry geometry) { geometry_ = geometry; }
  PatchGeometry patch_geometry() const { return geometry_; }

  // One report per fingertip patch solved in the last step. Throws std::logic_error if the
  // attached world's multibody solver is no longer this one (its fingertips are not solved).
  const std::vector<PatchReport>& patch_reports() const;

  void prepareSolve(int numBodies, int numManifolds) override;
  btScalar solveGroup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                      int numManifolds, btTypedConstraint** constraints, int numConstraints,
                      const btContactSolverInfo& info, btIDebugDraw* debugDrawer,
                      btDispatcher* dispatcher) override;
  void solveMultiBodyGroup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                           int numManifolds, btTypedConstraint** constraints, int numConstraints,
                           btMultiBodyConstraint** multiBodyConstraints, int numMultiBodyConstraints,
                           const btContactSolverInfo& info, btIDebugDraw* debugDrawer,
                           btDispatcher* dispatcher) override;

 protected:
  void convertContacts(btPersistentManifold** manifolds, int numManifolds,
                       const btContactSolverInfo& info) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                btPersistentManifold** manifolds, int numManifolds,
                                btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                         const btContactSolverInfo& info) override;

 private:
  // One body's side of a patch's three rows (t1, t2: force at the centre; n: moment).
  struct Side {
    btMultiBody* multibody = nullptr;  // a link's multibody; null for a rigid body or a static one
    int link = -1;                     // -1: the base
    int dofs = 0;                      // 6 + the multibody's degrees of freedom
    int velocity = -1;                 // its companion offset in m_data.m_deltaVelocities
    int jacobian = -1;                 // offset of its 3 rows in jacobians_ and responses_
    int solver_body = -1;              // a rigid body's, in m_tmpSolverBodyPool
    BodyAtPatch body;                  // a rigid body's inverse mass and inertia, arm to the centre
  };
  struct Patch : detail::PatchState {
    int rows[kMaxPatchPoints];  // the points' normal rows in m_multiBodyNormalContactConstraints
    Side object_side, fingertip_side;
  };

  void refuse_if_not_the_worlds_solver() const;
  Patch& patch_for(int fingertip, const btCollisionObject* tip, const btCollisionObject* object);
  void prepare_patch(Patch& patch, const btContactSolverInfo& info);
  // The side A or B of a fingertip contact's normal row.
  Side side_of(const btMultiBodySolverConstraint& row, bool side_a) const;
  // Adds the side's part of the patch's effective mass (J M^-1 J^T) to K, filling its Jacobian.
  void prepare_side(Side& side, const detail::PatchState& patch, Eigen::Matrix3d& K);
  Eigen::Vector3d side_velocity(const Side& side, const detail::PatchState& patch) const;
  void apply_to_side(const Side& side, const detail::PatchState& patch, const Eigen::Vector3d& impulse);
  Eigen::Vector3d twist(const Patch& patch) const;
  void apply(const Patch& patch, const Eigen::Vector3d& impulse);  // on the object, -impulse on the fingertip
  double normal_impulse(const Patch& patch) const;
  double previous_normal_impulse(const Patch& patch) const;

  btMultiBodyDynamicsWorld* world_ = nullptr;
  PatchGeometry geometry_ = PatchGeometry::from_contact;
  detail::WarmStarts warm_starts_;
  detail::FingertipRegistry fingertips_{warm_starts_};
  std::vector<Patch> patches_;           // this island; capacity kept across steps
  std::vector<PatchReport> reports_;     // this step
  std::vector<btPersistentManifold*> other_manifolds_;  // the island's without a fingertip, capacity kept
  std::vector<btScalar> jacobians_;      // the patches' multibody rows, 3 per side, capacity kept
  std::vector<btScalar> responses_;      // their generalised velocity change per unit impulse
};

}  // namespace softfinger::plugin
