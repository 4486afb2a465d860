#include "softfinger/plugin/multibody_soft_finger_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "patch_steps.hpp"

namespace softfinger::plugin {
namespace {

[[noreturn]] void refuse_foreign_world() {
  throw std::logic_error(
      "MultiBodySoftFingerSolver: stepped by a world it is not attached to; use solver.attach(world) for "
      "the world that steps it (one solver per world)");
}

Eigen::Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
btVector3 to_bullet(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

double dot(const btScalar* a, const btScalar* b, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += double(a[i]) * double(b[i]);
  return sum;
}

}  // namespace

MultiBodySoftFingerSolver::MultiBodySoftFingerSolver() = default;
MultiBodySoftFingerSolver::~MultiBodySoftFingerSolver() = default;

void MultiBodySoftFingerSolver::attach(btMultiBodyDynamicsWorld& world) {
  if (world_ != nullptr && world_ != &world)
    throw std::logic_error("MultiBodySoftFingerSolver::attach: already attached to another world");
  world_ = &world;
  // setConstraintSolver would not reach the world's island callback: its islands would still be
  // solved by the world's previous multibody solver.
  world.setMultiBodyConstraintSolver(this);
}

int MultiBodySoftFingerSolver::register_fingertip(btMultiBodyLinkCollider& link, const FingertipDescription& description) {
  return fingertips_.add(link, description, world_);
}

bool MultiBodySoftFingerSolver::unregister_fingertip(const btCollisionObject& body) { return fingertips_.remove(body); }

const FingertipDescription* MultiBodySoftFingerSolver::fingertip_description(const btCollisionObject& body) const {
  return fingertips_.description(body);
}

void MultiBodySoftFingerSolver::refuse_if_not_the_worlds_solver() const {
  if (world_ != nullptr && world_->getConstraintSolver() != this)
    throw std::logic_error(
        "MultiBodySoftFingerSolver: the attached world's constraint solver is another one, so its fingertips are "
        "not solved by this one; attach this solver again (solver.attach(world)) or unregister them");
}

const std::vector<PatchReport>& MultiBodySoftFingerSolver::patch_reports() const {
  refuse_if_not_the_worlds_solver();
  return reports_;
}

void MultiBodySoftFingerSolver::prepareSolve(int numBodies, int numManifolds) {
  if (world_ != nullptr && world_->getConstraintSolver() != this) refuse_foreign_world();
  btMultiBodyConstraintSolver::prepareSolve(numBodies, numManifolds);
  if (world_ != nullptr) fingertips_.drop_not_in(*world_);
  reports_.clear();
  warm_starts_.next_step();
}

btScalar MultiBodySoftFingerSolver::solveGroup(btCollisionObject** bodies, int numBodies,
                                               btPersistentManifold** manifolds, int numManifolds,
                                               btTypedConstraint** constraints, int numConstraints,
                                               const btContactSolverInfo& info, btIDebugDraw* debugDrawer,
                                               btDispatcher* dispatcher) {
  if (world_ != nullptr && dispatcher != world_->getDispatcher()) refuse_foreign_world();
  return btMultiBodyConstraintSolver::solveGroup(bodies, numBodies, manifolds, numManifolds, constraints,
                                                 numConstraints, info, debugDrawer, dispatcher);
}

void MultiBodySoftFingerSolver::solveMultiBodyGroup(btCollisionObject** bodies, int numBodies,
                                                    btPersistentManifold** manifolds, int numManifolds,
                                                    btTypedConstraint** constraints, int numConstraints,
                                                    btMultiBodyConstraint** multiBodyConstraints,
                                                    int numMultiBodyConstraints, const btContactSolverInfo& info,
                                                    btIDebugDraw* debugDrawer, btDispatcher* dispatcher) {
  if (world_ != nullptr && dispatcher != world_->getDispatcher()) refuse_foreign_world();
  // Bullet's setConstraintSolver on a multibody world changes the solver that is prepared each
  // step but not the one its islands go to: this one would solve them unprepared.
  if (world_ != nullptr && world_->getConstraintSolver() != this)
    throw std::logic_error(
        "MultiBodySoftFingerSolver: the world's constraint solver was replaced with setConstraintSolver, which "
        "Bullet does not pass on to a multibody world's islands; use setMultiBodyConstraintSolver (or attach)");
  btMultiBodyConstraintSolver::solveMultiBodyGroup(bodies, numBodies, manifolds, numManifolds, constraints,
                                                   numConstraints, multiBodyConstraints, numMultiBodyConstraints,
                                                   info, debugDrawer, dispatcher);
}

MultiBodySoftFingerSolver::Patch& MultiBodySoftFingerSolver::patch_for(int fingertip, const btCollisionObject* tip,
                                                                       const btCollisionObject* object) {
  for (Patch& p : patches_)
    if (p.fingertip_object == tip && p.object == object && p.row_count < kMaxPatchPoints) return p;
  Patch& p = patches_.emplace_back();
  const detail::Fingertip& f = fingertips_[fingertip];
  p.fingertip = fingertip;
  p.fingertip_object = tip;
  p.object = object;
  p.mu = f.description.mu;
  p.law = &f.law;
  p.surface = f.law.integrated_surface();
  return p;
}

// Bullet converts every manifold that touches no fingertip as usual (and the multibody
// constraints); a fingertip's manifold is converted with its points' friction, rolling and
// spinning coefficients at zero for the conversion only, which leaves its normal rows (and
// friction rows bounded by zero), and its points become the patch's.
void MultiBodySoftFingerSolver::convertContacts(btPersistentManifold** manifolds, int numManifolds,
                                                const btContactSolverInfo& info) {
  patches_.clear();
  jacobians_.clear();
  responses_.clear();
  const auto touches_fingertip = [&](const btPersistentManifold* m) {
    return fingertips_.index(m->getBody0()) >= 0 || fingertips_.index(m->getBody1()) >= 0;
  };
  other_manifolds_.clear();
  for (int m = 0; m < numManifolds; ++m)
    if (!touches_fingertip(manifolds[m])) other_manifolds_.push_back(manifolds[m]);
  btMultiBodyConstraintSolver::convertContacts(other_manifolds_.data(), int(other_manifolds_.size()), info);
  for (int m = 0; m < numManifolds; ++m) {
    if (!touches_fingertip(manifolds[m])) continue;
    btPersistentManifold* manifold = manifolds[m];
    const btCollisionObject* body0 = manifold->getBody0();
    const btCollisionObject* body1 = manifold->getBody1();
    const int tip0 = fingertips_.index(body0), tip1 = fingertips_.index(body1);
    const bool tip_is_body0 = tip0 >= 0 && (tip1 < 0 || tip0 < tip1);  // the one registered first
    const int first_row = m_multiBodyNormalContactConstraints.size();
    // A fingertip is a link: always the multibody path.
    detail::convert_without_point_friction(*manifold, false, [&] { convertMultiBodyContact(manifold, info); });
    const int end_row = m_multiBodyNormalContactConstraints.size();
    const btCollisionObject* tip = tip_is_body0 ? body0 : body1;
    const btCollisionObject* object = tip_is_body0 ? body1 : body0;
    for (int row = first_row; row < end_row; ++row) {
      Patch& patch = patch_for(tip_is_body0 ? tip0 : tip1, tip, object);
      const btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[row];
      const auto* cp = static_cast<const btManifoldPoint*>(c.m_originalContactPoint);
      if (patch.row_count == 0) {
        patch.object_child = tip_is_body0 ? cp->m_index1 : cp->m_index0;
        patch.fingertip_side = side_of(c, tip_is_body0);
        patch.object_side = side_of(c, !tip_is_body0);
      }
      patch.rows[patch.row_count] = row;
      detail::add_patch_point(patch, *cp, tip_is_body0);
    }
  }
  for (Patch& patch : patches_) prepare_patch(patch, info);
}

MultiBodySoftFingerSolver::Side MultiBodySoftFingerSolver::side_of(const btMultiBodySolverConstraint& row,
                                                                   bool side_a) const {
  Side side;
  side.multibody = side_a ? row.m_multiBodyA : row.m_multiBodyB;
  if (side.multibody != nullptr) {
    side.link = side_a ? row.m_linkA : row.m_linkB;
    side.dofs = side.multibody->getNumDofs() + 6;
    side.velocity = side_a ? row.m_deltaVelAindex : row.m_deltaVelBindex;
  } else {
    side.solver_body = side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB;
  }
  return side;
}

// The patch's rows on the multibody side: J_r (r = t1, t2: a force at the centre; n: a moment) in
// the multibody's generalised velocities and its response M^-1 J_r^T, from which
// K_ij += J_i . M^-1 J_j^T. On a rigid body, J W J^T as in SoftFingerSolver.
void MultiBodySoftFingerSolver::prepare_side(Side& side, const detail::PatchState& patch, Eigen::Matrix3d& K) {
  const PatchFrame& f = patch.frame;
  if (side.multibody == nullptr) {
    if (side.solver_body < 0) return;
    side.body = detail::body_at_patch(m_tmpSolverBodyPool[side.solver_body], f.centre);
    K += patch_coupling_mass(f, side.body.arm, f, side.body.arm, side.body);
    return;
  }
  const int n = side.dofs;
  side.jacobian = int(jacobians_.size());
  jacobians_.resize(jacobians_.size() + std::size_t(3 * n));
  responses_.resize(responses_.size() + std::size_t(3 * n));
  btScalar* jac = &jacobians_[std::size_t(side.jacobian)];
  btScalar* response = &responses_[std::size_t(side.jacobian)];
  const btVector3 centre = to_bullet(f.centre), zero(0, 0, 0);
  const btVector3 axes[3] = {to_bullet(f.tangent1), to_bullet(f.tangent2), to_bullet(f.normal)};
  for (int r = 0; r < 3; ++r) {
    const btVector3& angular = r == 2 ? axes[2] : zero;
    const btVector3& linear = r == 2 ? zero : axes[r];
    side.multibody->fillConstraintJacobianMultiDof(side.link, centre, angular, linear, jac + r * n, m_data.scratch_r,
                                                   m_data.scratch_v, m_data.scratch_m);
    side.multibody->calcAccelerationDeltasMultiDof(jac + r * n, response + r * n, m_data.scratch_r, m_data.scratch_v);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K(i, j) += dot(jac + i * n, response + j * n, n);
}

// The body's velocity at the patch centre in the patch frame (v.t1, v.t2, omega.n), as the
// iterations have left it: a multibody's generalised velocities with this step's changes so far
// (Bullet keeps those in m_data.m_deltaVelocities while it solves), a rigid body's solver body
// with the step's external force and torque.
Eigen::Vector3d MultiBodySoftFingerSolver::side_velocity(const Side& side, const detail::PatchState& patch) const {
  if (side.multibody != nullptr) {
    const int n = side.dofs;
    const btScalar* qdot = side.multibody->getVelocityVector();
    const btScalar* change = &m_data.m_deltaVelocities[side.velocity];
    const btScalar* jac = &jacobians_[std::size_t(side.jacobian)];
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < n; ++k) v[r] += double(jac[r * n + k]) * (double(qdot[k]) + double(change[k]));
    return v;
  }
  if (side.solver_body < 0) return Eigen::Vector3d::Zero();
  const btSolverBody& b = m_tmpSolverBodyPool[side.solver_body];
  if (b.m_originalBody == nullptr) return Eigen::Vector3d::Zero();
  const btVector3 w = b.m_angularVelocity + b.m_externalTorqueImpulse + b.m_deltaAngularVelocity;
  const btVector3 v = b.m_linearVelocity + b.m_externalForceImpulse + b.m_deltaLinearVelocity + w.cross(to_bullet(side.body.arm));
  const PatchFrame& f = patch.frame;
  return {to_eigen(v).dot(f.tangent1), to_eigen(v).dot(f.tangent2), to_eigen(w).dot(f.normal)};
}

void MultiBodySoftFingerSolver::apply_to_side(const Side& side, const detail::PatchState& patch,
                                              const Eigen::Vector3d& impulse) {
  if (side.multibody != nullptr) {
    const int n = side.dofs;
    btScalar* response = &responses_[std::size_t(side.jacobian)];
    for (int r = 0; r < 3; ++r) {
      if (impulse[r] == 0.0) continue;
      applyDeltaVee(response + r * n, btScalar(impulse[r]), side.velocity, n);
      side.multibody->applyDeltaVeeMultiDof2(response + r * n, btScalar(impulse[r]));
    }
    return;
  }
  if (side.solver_body < 0) return;
  btSolverBody& b = m_tmpSolverBodyPool[side.solver_body];
  if (b.m_originalBody == nullptr) return;
  const PatchFrame& f = patch.frame;
  const Eigen::Vector3d force = impulse.x() * f.tangent1 + impulse.y() * f.tangent2;
  const Eigen::Vector3d moment = side.body.arm.cross(force) + impulse.z() * f.normal;
  b.internalGetDeltaLinearVelocity() += to_bullet(side.body.inverse_mass.cwiseProduct(force));
  b.internalGetDeltaAngularVelocity() += to_bullet(side.body.inverse_inertia * moment);
}

// The object's motion relative to the fingertip at the patch centre.
Eigen::Vector3d MultiBodySoftFingerSolver::twist(const Patch& patch) const {
  return side_velocity(patch.object_side, patch) - side_velocity(patch.fingertip_side, patch);
}

void MultiBodySoftFingerSolver::apply(const Patch& patch, const Eigen::Vector3d& impulse) {
  apply_to_side(patch.object_side, patch, impulse);
  apply_to_side(patch.fingertip_side, patch, -impulse);
}

double MultiBodySoftFingerSolver::normal_impulse(const Patch& patch) const {
  double sum = 0.0;
  for (int i = 0; i < patch.row_count; ++i) sum += double(m_multiBodyNormalContactConstraints[patch.rows[i]].m_appliedImpulse);
  return sum;
}

// What the patch's points carried at the end of the previous step (Bullet writes the rows'
// impulses back to the manifold).
double MultiBodySoftFingerSolver::previous_normal_impulse(const Patch& patch) const {
  double sum = 0.0;
  for (int i = 0; i < patch.row_count; ++i) {
    const auto* point =
        static_cast<const btManifoldPoint*>(m_multiBodyNormalContactConstraints[patch.rows[i]].m_originalContactPoint);
    if (point != nullptr) sum += double(point->m_appliedImpulse);
  }
  return sum;
}

void MultiBodySoftFingerSolver::prepare_patch(Patch& patch, const btContactSolverInfo& info) {
  const double dt = info.m_timeStep;
  const detail::Fingertip& tip = fingertips_[patch.fingertip];
  // Bullet's normal rows stay along its own normal (their Jacobians are the multibody's): a box
  // face's normal is not taken over as SoftFingerSolver does by turning its rows.
  const detail::PatchFrameReading reading = detail::read_patch_frame(patch, tip, geometry_, false);
  patch.anchor = reading.centroid;
  const detail::WarmStart* w = warm_starts_.previous(patch.fingertip_object, patch.object, reading.centroid);
  // The size law's shape is read at the step's normal impulse so far (Bullet's warm start of the
  // rows, with SOLVER_USE_ARTICULATED_WARMSTARTING), else at the previous step's, else at 1 N.
  const double previous_impulse = previous_normal_impulse(patch);
  double impulse = normal_impulse(patch);
  if (!(impulse > 0.0)) impulse = previous_impulse;
  detail::prepare_patch_size(patch, reading.surface, reading.t1, reading.t2, impulse > 0.0 ? impulse / dt : 1.0, w);
  patch.line_log_c = patch.size.log_c;
  const btVector3 centre = detail::place_patch(patch, tip, reading, previous_impulse / dt);
  detail::set_patch_frame(patch, centre, reading.normal, reading.t1, reading.t2);

  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
  prepare_side(patch.object_side, patch, K);
  prepare_side(patch.fingertip_side, patch, K);
  patch.block.prepare(0.5 * (K + K.transpose()));
  patch.block.impulse.setZero();
  if (!(info.m_solverMode & SOLVER_USE_WARMSTARTING)) return;
  if (w == nullptr) return;
  const Eigen::Vector3d last = detail::take_warm_start(patch, *w);
  // Clamped into the limits at this step's normal impulse so far, or where Bullet did not
  // warm-start the normal rows, at the previous step's: the iterations clamp again as N builds.
  if (impulse > 0.0 && patch.block.active) apply(patch, patch.block.warm_start(last, detail::limit_at(patch, impulse, dt)));
}

btScalar MultiBodySoftFingerSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                                         btPersistentManifold** manifolds, int numManifolds,
                                                         btTypedConstraint** constraints, int numConstraints,
                                                         const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
  double residual = btMultiBodyConstraintSolver::solveSingleIteration(
      iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
  for (Patch& patch : patches_) {
    if (!patch.block.active) continue;
    const double impulse = normal_impulse(patch);
    const PatchBlock::Limit limit =
        impulse > 0.0 ? detail::limit_at(patch, impulse, info.m_timeStep) : PatchBlock::Limit{};
    const Eigen::Vector3d delta = patch.block.solve(twist(patch), limit);
    // Below 1e-9 of the limits a change does nothing a body would notice (as SoftFingerSolver).
    if (std::abs(delta.x()) + std::abs(delta.y()) <= 1e-9 * limit.force && std::abs(delta.z()) <= 1e-9 * limit.moment)
      continue;
    apply(patch, delta);
    residual = std::max(residual, (patch.block.effective_mass * delta).squaredNorm());
  }
  return btScalar(residual);
}

btScalar MultiBodySoftFingerSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                                                  const btContactSolverInfo& info) {
  const double dt = info.m_timeStep;
  for (const Patch& patch : patches_) {
    reports_.push_back(detail::patch_report(patch, fingertips_[patch.fingertip], normal_impulse(patch),
                                            patch.block.impulse, twist(patch), patch.block.clamped, dt));
    warm_starts_.record(detail::warm_start_of(patch, patch.block.impulse));
  }
  patches_.clear();
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

}  // namespace softfinger::plugin
