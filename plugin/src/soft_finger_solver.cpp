#include "softfinger/plugin/soft_finger_solver.hpp"

#include "object_surface.hpp"
#include "patch_steps.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/line_contact.hpp"
#include "softfinger/plugin/ellipsoid_projection.hpp"

namespace softfinger::plugin {

using detail::body_at_patch;
using detail::limit_at;
using detail::torsion_per_impulse;

namespace {

// A fingertip on a jointed finger with joint coupling (a gripper's) keeps the level-line rule of
// before the tilt was read (docs/model.md section 6, "Tilted hemicylinders"): its line is the
// whole length while the axis is within 1 degree of the face. In its grasps the normal rows act
// at the patch centre, so nothing but the patches' friction holds the object's rocking about t2,
// and Bullet leaves a bar rocked by 0.7 to 0.9 degrees at 10 iterations, 1/240 s and random row
// order (measured): read as a tilt, it would shorten the line by a solver artefact.
constexpr double kCoupledLevelTilt = 1.0 * 3.14159265358979323846 / 180.0;

// Sharing a solver between worlds would mix their warm starts and reports, and the other world's
// fingertips would not be its fingertips: refused on the step.
[[noreturn]] void refuse_foreign_world() {
  throw std::logic_error(
      "SoftFingerSolver: stepped by a world it is not attached to; use solver.attach(world) for "
      "the world that steps it (one solver per world)");
}

Eigen::Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
btVector3 to_bullet(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

// A contact row's normal velocity at the step's start (the bodies' velocities and this step's
// external impulses) and its inverse effective mass, as btSequentialImpulseConstraintSolver sets
// them up; a and b are its solver bodies (the fixed body has no original body).
btScalar row_normal_velocity(const btSolverConstraint& row, const btSolverBody& a, const btSolverBody& b) {
  btScalar v = 0;
  if (const btRigidBody* rb = a.m_originalBody)
    v += row.m_contactNormal1.dot(rb->getLinearVelocity() + a.m_externalForceImpulse) +
         row.m_relpos1CrossNormal.dot(rb->getAngularVelocity() + a.m_externalTorqueImpulse);
  if (const btRigidBody* rb = b.m_originalBody)
    v += row.m_contactNormal2.dot(rb->getLinearVelocity() + b.m_externalForceImpulse) +
         row.m_relpos2CrossNormal.dot(rb->getAngularVelocity() + b.m_externalTorqueImpulse);
  return v;
}
btScalar row_inverse_mass(const btSolverConstraint& row, const btSolverBody& a, const btSolverBody& b) {
  btScalar w = 0;
  if (const btRigidBody* rb = a.m_originalBody) w += rb->getInvMass() + row.m_angularComponentA.dot(row.m_relpos1CrossNormal);
  if (const btRigidBody* rb = b.m_originalBody) w += rb->getInvMass() + row.m_angularComponentB.dot(row.m_relpos2CrossNormal);
  return w;
}

}  // namespace

SoftFingerSolver::SoftFingerSolver() = default;
SoftFingerSolver::~SoftFingerSolver() = default;

void SoftFingerSolver::attach(btDiscreteDynamicsWorld& world) {
  // A multibody world solves its islands with its multibody solver, whatever setConstraintSolver
  // was given: this solver's fingertips would never be solved.
  if (dynamic_cast<btMultiBodyDynamicsWorld*>(&world) != nullptr)
    throw std::logic_error(
        "SoftFingerSolver::attach: the world is a btMultiBodyDynamicsWorld; use MultiBodySoftFingerSolver "
        "(multibody_soft_finger_solver.hpp) there");
  if (world_ != nullptr && world_ != &world)
    throw std::logic_error("SoftFingerSolver::attach: already attached to another world");
  world_ = &world;
  world.setConstraintSolver(this);
}

int SoftFingerSolver::register_fingertip(btRigidBody& body, const FingertipDescription& description) {
  return fingertips_.add(body, description, world_);
}

bool SoftFingerSolver::unregister_fingertip(const btCollisionObject& body) { return fingertips_.remove(body); }

const FingertipDescription* SoftFingerSolver::fingertip_description(const btCollisionObject& body) const {
  return fingertips_.description(body);
}

void SoftFingerSolver::prepareSolve(int numBodies, int numManifolds) {
  // Called, yet the attached world uses another solver: the caller is another world.
  if (world_ != nullptr && world_->getConstraintSolver() != this) refuse_foreign_world();
  btSequentialImpulseConstraintSolver::prepareSolve(numBodies, numManifolds);
  if (world_ != nullptr) fingertips_.drop_not_in(*world_);
  reports_.clear();
  warm_starts_.next_step();
}

btScalar SoftFingerSolver::solveGroup(btCollisionObject** bodies, int numBodies,
                                      btPersistentManifold** manifolds, int numManifolds,
                                      btTypedConstraint** constraints, int numConstraints,
                                      const btContactSolverInfo& info, btIDebugDraw* debugDrawer,
                                      btDispatcher* dispatcher) {
  if (world_ != nullptr && dispatcher != world_->getDispatcher()) refuse_foreign_world();
  return btSequentialImpulseConstraintSolver::solveGroup(bodies, numBodies, manifolds, numManifolds,
                                                         constraints, numConstraints, info, debugDrawer,
                                                         dispatcher);
}

SoftFingerSolver::Patch& SoftFingerSolver::patch_for(int fingertip, const btCollisionObject* tip,
                                                     const btCollisionObject* object,
                                                     int solver_body_tip, int solver_body_object) {
  for (Patch& p : patches_)
    if (p.fingertip_object == tip && p.object == object && p.row_count < kMaxPatchPoints) return p;
  Patch& p = patches_.emplace_back();
  const detail::Fingertip& f = fingertips_[fingertip];
  p.fingertip = fingertip;
  p.fingertip_object = tip;
  p.object = object;
  p.solver_body_fingertip = solver_body_tip;
  p.solver_body_object = solver_body_object;
  p.mu = f.description.mu;
  p.law = &f.law;
  p.surface = f.law.integrated_surface();
  return p;
}

void SoftFingerSolver::convertContacts(btPersistentManifold** manifolds, int numManifolds,
                                       const btContactSolverInfo& info) {
  patches_.clear();
  for (int m = 0; m < numManifolds; ++m) {
    btPersistentManifold* manifold = manifolds[m];
    const btCollisionObject* body0 = manifold->getBody0();
    const btCollisionObject* body1 = manifold->getBody1();
    const int tip0 = fingertip_index(body0);
    const int tip1 = fingertip_index(body1);
    if (tip0 < 0 && tip1 < 0) {
      convertContact(manifold, info);  // Bullet's usual friction
      continue;
    }
    // The patch belongs to the fingertip registered first (tip-on-tip contacts).
    const bool tip_is_body0 = tip0 >= 0 && (tip1 < 0 || tip0 < tip1);
    const bool native = friction_ == ContactFriction::native;
    // Bullet's point friction off for the conversion only: the patch block owns all friction of
    // this contact. The points get their values back at once, so nothing of this outlives the
    // call (the manifold may be solved by another solver next step, or the body unregistered).
    btScalar saved[MANIFOLD_CACHE_SIZE][3];
    const int points = manifold->getNumContacts();
    for (int j = 0; j < points && !native; ++j) {
      btManifoldPoint& cp = manifold->getContactPoint(j);
      saved[j][0] = cp.m_combinedFriction;
      saved[j][1] = cp.m_combinedRollingFriction;
      saved[j][2] = cp.m_combinedSpinningFriction;
      cp.m_combinedFriction = 0;
      cp.m_combinedRollingFriction = 0;
      cp.m_combinedSpinningFriction = 0;
    }
    const int first_row = m_tmpSolverContactConstraintPool.size();
    convertContact(manifold, info);  // normal rows (and friction rows bounded by 0)
    const int end_row = m_tmpSolverContactConstraintPool.size();
    for (int j = 0; j < points && !native; ++j) {
      btManifoldPoint& cp = manifold->getContactPoint(j);
      cp.m_combinedFriction = saved[j][0];
      cp.m_combinedRollingFriction = saved[j][1];
      cp.m_combinedSpinningFriction = saved[j][2];
    }
    if (end_row == first_row) continue;  // no point within the processing threshold, or static pair

    const btSolverConstraint& first = m_tmpSolverContactConstraintPool[first_row];
    const int sb_tip = tip_is_body0 ? first.m_solverBodyIdA : first.m_solverBodyIdB;
    const int sb_object = tip_is_body0 ? first.m_solverBodyIdB : first.m_solverBodyIdA;
    const btCollisionObject* tip = tip_is_body0 ? body0 : body1;
    const btCollisionObject* object = tip_is_body0 ? body1 : body0;
    const btScalar sign = tip_is_body0 ? btScalar(1) : btScalar(-1);  // normal: object -> tip
    for (int row = first_row; row < end_row; ++row) {
      Patch& patch = patch_for(tip_is_body0 ? tip0 : tip1, tip, object, sb_tip, sb_object);
      const auto* cp =
          static_cast<const btManifoldPoint*>(m_tmpSolverContactConstraintPool[row].m_originalContactPoint);
      if (patch.row_count == 0) patch.object_child = tip_is_body0 ? cp->m_index1 : cp->m_index0;
      patch.rows[patch.row_count] = row;
      patch.points[patch.row_count] = (cp->getPositionWorldOnA() + cp->getPositionWorldOnB()) * btScalar(0.5);
      patch.distances[patch.row_count] = double(cp->getDistance());
      patch.normal_sum += sign * cp->m_normalWorldOnB;
      ++patch.row_count;
    }
  }
  drop_patch_friction_rows(info);
  gather_grasps();
  for (Patch& patch : patches_) prepare_patch(patch, info);
  carry_warm_starts();
  prepare_grasps(info);
  take_over_chains();
}

// The support chains' rows are solved exactly by their carries, once an iteration (each block
// that shares a chain adds its load to the pending carry, and an iteration ends with it). From the
// second iteration on, Bullet's own sweep of those rows would only redo, row by row, what the
// last carry left exact, so it skips them: a row is solved in the iterations below its
// m_overrideNumSolverIterations, here 1. The first sweep keeps them because of the rows that push
// on the chain from outside it: a finger's force drive applies its whole setpoint impulse in that
// sweep, and Bullet's chain rows pass it on to the fingertips before the contact rows are solved.
// Skipped there too, the contacts of the first iteration see fingertips that are not pushed yet;
// measured at 10 iterations of 4 ms, the pivot onset then moved from +0.01 % to +0.32 % of the
// prediction (hemisphere), and to +1.3 % with the rows in random order (hemicylinder).
// Rows that two chains share are carried by both, each exactly: a Gauss-Seidel sweep over blocks.
void SoftFingerSolver::take_over_chains() {
  taken_chains_.clear();
  const auto take = [&](const SupportChain& chain) {
    if (chain.count == 0) return;
    taken_chains_.push_back({&chain, -1});
    for (int i = 0; i < chain.count; ++i) {
      btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[chain.rows[i]];
      row.m_overrideNumSolverIterations = std::min(row.m_overrideNumSolverIterations, 1);
    }
  };
  for (const Grasp& grasp : grasps_) take(grasp.chain);
  for (const Patch& patch : patches_)
    if (patch.support.shared == nullptr) take(patch.support.own);
}

// Bullet gives every contact point its friction rows, and a patch's points get them with a zero
// friction coefficient: bounds of zero, so they never apply an impulse, yet each would be solved
// in every iteration (two rows a point). They are taken out of the friction pool. The points'
// m_frictionIndex, which Bullet reads to write the lateral impulses back to the manifold, then
// names the pool's last rows: one of the patches' own zero rows per direction, kept. Not with
// SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS, where Bullet finds a contact's friction
// rows by the contact's position rather than by m_frictionIndex.
void SoftFingerSolver::drop_patch_friction_rows(const btContactSolverInfo& info) {
  if (friction_ == ContactFriction::native || patches_.empty() ||
      (info.m_solverMode & SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS))
    return;
  btAlignedObjectArray<btSolverConstraint>& friction = m_tmpSolverContactFrictionConstraintPool;
  btAlignedObjectArray<btSolverConstraint>& contacts = m_tmpSolverContactConstraintPool;
  const int directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 2 : 1;
  constexpr int kDropped = -1;
  const int old_size = friction.size();
  std::vector<int>& new_index = friction_row_index_;  // of each row in the compacted pool
  new_index.assign(std::size_t(old_size), 0);
  for (const Patch& patch : patches_)
    for (int i = 0; i < patch.row_count; ++i)
      for (int d = 0; d < directions; ++d)
        new_index[std::size_t(contacts[patch.rows[i]].m_frictionIndex + d)] = kDropped;
  // A warm start that Bullet applied on a dropped row (the point's lateral impulse of a step
  // solved with Bullet's friction) is taken back: the row would have been clamped to zero.
  for (int j = 0; j < old_size; ++j)
    if (new_index[std::size_t(j)] == kDropped && friction[j].m_appliedImpulse != 0)
      apply_row_impulse(friction[j], m_tmpSolverBodyPool, -friction[j].m_appliedImpulse);
  btSolverConstraint zero_rows[2];
  const int first_patch_row = contacts[patches_.front().rows[0]].m_frictionIndex;
  for (int d = 0; d < directions; ++d) {
    zero_rows[d] = friction[first_patch_row + d];
    zero_rows[d].m_appliedImpulse = 0;
  }
  int size = 0;
  for (int j = 0; j < old_size; ++j) {
    if (new_index[std::size_t(j)] == kDropped) continue;
    if (size != j) friction[size] = friction[j];
    new_index[std::size_t(j)] = size++;
  }
  const int zero_index = size;
  for (int d = 0; d < directions; ++d) friction[size++] = zero_rows[d];
  friction.resize(size);
  for (int c = 0; c < contacts.size(); ++c) {
    const int old_index = contacts[c].m_frictionIndex;
    contacts[c].m_frictionIndex = new_index[std::size_t(old_index)] == kDropped ? zero_index : new_index[std::size_t(old_index)];
  }
}

// The patches that share a movable object, and the joint rows behind their fingertips.
void SoftFingerSolver::gather_grasps() {
  grasps_.clear();
  for (Patch& patch : patches_) patch.grasp = -1;
  if (!joint_coupling_ || friction_ == ContactFriction::native) return;
  for (int i = 0; i < int(patches_.size()); ++i) {
    const Patch& patch = patches_[i];
    if (m_tmpSolverBodyPool[patch.solver_body_object].m_originalBody == nullptr) continue;
    Grasp* grasp = nullptr;
    for (Grasp& g : grasps_)
      if (g.solver_body_object == patch.solver_body_object) grasp = &g;
    if (grasp == nullptr) {
      grasp = &grasps_.emplace_back();
      grasp->solver_body_object = patch.solver_body_object;
      grasp->patch_count = 0;
    }
    if (grasp->patch_count < kMaxGraspPatches) grasp->patches[grasp->patch_count++] = i;
  }
  // One patch on an object is already solved exactly by its own block.
  std::erase_if(grasps_, [](const Grasp& g) { return g.patch_count < 2; });
  for (int g = 0; g < int(grasps_.size()); ++g) {
    Grasp& grasp = grasps_[g];
    int tips[kMaxGraspPatches] = {};
    for (int i = 0; i < grasp.patch_count; ++i) {
      patches_[grasp.patches[i]].grasp = g;
      tips[i] = patches_[grasp.patches[i]].solver_body_fingertip;
    }
    grasp.chain.gather(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool, tips, grasp.patch_count,
                       grasp.solver_body_object);
  }
}

// The grasps' joint block H and its even-share weights, once their patches are prepared.
void SoftFingerSolver::prepare_grasps(const btContactSolverInfo& info) {
  for (Grasp& grasp : grasps_) {
    const int k = grasp.patch_count;
    // H: each patch's K, the patches' coupling through the object (and through a fingertip they
    // share), less the chain's Schur term G A^-1 G^T.
    GraspBlock::Matrix H = GraspBlock::Matrix::Zero(3 * k, 3 * k);
    GraspBlock::Vector scale(3 * k);
    for (int i = 0; i < k; ++i) {
      const Patch& pi = patches_[grasp.patches[i]];
      for (int j = 0; j < k; ++j) {
        const Patch& pj = patches_[grasp.patches[j]];
        Eigen::Matrix3d block =
            patch_coupling_mass(pi.frame, pi.object_mass.arm, pj.frame, pj.object_mass.arm, pi.object_mass);
        if (pi.solver_body_fingertip == pj.solver_body_fingertip)
          block += patch_coupling_mass(pi.frame, pi.fingertip_mass.arm, pj.frame, pj.fingertip_mass.arm,
                                       pi.fingertip_mass);
        H.block<3, 3>(3 * i, 3 * j) = block;
      }
    }
    // Each patch's G and G A^-1 were formed with the grasp's chain by prepare_patch: the Schur
    // term of the pair (i, j) is (G A^-1)_i G_j^T.
    if (grasp.chain.count > 0)
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
          subtract_outer_product(patches_[grasp.patches[i]].support.response, patches_[grasp.patches[j]].support.coupling,
                                 &H(3 * i, 3 * j), int(H.rows()));
    // The even share is weighted by the limits at the step's start (warm-started normal impulse);
    // without a normal impulse yet, any positive weights do: no patch can stick then.
    for (int i = 0; i < k; ++i) {
      Patch& p = patches_[grasp.patches[i]];
      const double impulse = normal_impulse(p);
      double force = 1.0, moment = 0.3 * fingertips_[p.fingertip].description.radius;
      if (impulse > 0.0) {
        force = p.mu * impulse;
        moment = torsion_per_impulse(p, impulse, info.m_timeStep) * impulse;
      }
      scale.segment<3>(3 * i) << force, force, moment;
    }
    grasp.block.prepare(0.5 * (H + H.transpose()), scale);
  }
}

bool SoftFingerSolver::solve_grasp(Grasp& grasp, double dt) {
  const int k = grasp.patch_count;
  SupportChain::Vector* error = grasp.chain.count > 0 ? &chain_error(grasp.chain) : nullptr;
  GraspBlock::Vector twists(3 * k), impulses(3 * k);
  for (int i = 0; i < k; ++i) {
    const Patch& p = patches_[grasp.patches[i]];
    twists.segment<3>(3 * i) = twist(p);
    impulses.segment<3>(3 * i) = p.block.impulse;
  }
  if (error != nullptr)  // the patches' rows of G A^-1 r_c
    for (int i = 0; i < k; ++i)
      subtract_product(patches_[grasp.patches[i]].support.response, *error, twists.data() + 3 * i);
  const GraspBlock::Vector next = grasp.block.stick(impulses, twists);
  for (int i = 0; i < k; ++i) {
    Patch& p = patches_[grasp.patches[i]];
    const double impulse = normal_impulse(p);
    if (!(impulse > 0.0)) return false;
    if (!limit_at(p, impulse, dt).inside(next.segment<3>(3 * i))) return false;
  }
  const GraspBlock::Vector change = next - impulses;
  for (int i = 0; i < k; ++i) {
    Patch& p = patches_[grasp.patches[i]];
    apply(p, change.segment<3>(3 * i));
    p.block.impulse = next.segment<3>(3 * i);
    p.block.clamped = false;
  }
  if (error != nullptr)
    for (int i = 0; i < k; ++i)
      add_transpose_product(patches_[grasp.patches[i]].support.coupling, change.data() + 3 * i, *error);
  return true;
}

void SoftFingerSolver::prepare_patch(Patch& patch, const btContactSolverInfo& info) {
  const detail::Fingertip& tip = fingertips_[patch.fingertip];
  // A box face's normal, where it is the patch's, turns Bullet's normal rows to it; not on a
  // jointed finger with joint coupling (below).
  const bool coupled_finger = joint_coupling_ && btRigidBody::upcast(tip.body)->getNumConstraintRefs() > 0;
  const detail::PatchFrameReading reading = detail::read_patch_frame(patch, tip, geometry_, !coupled_finger);
  if (reading.turned_to_face)
    for (int i = 0; i < patch.row_count; ++i)
      turn_contact_row(m_tmpSolverContactConstraintPool[patch.rows[i]], reading.normal);
  const detail::ObjectSurfaceAt& surface = reading.surface;
  const btVector3 &n = reading.normal, &t1 = reading.t1, &t2 = reading.t2;
  const bool have_axis = reading.have_axis;
  const double lo1 = reading.lo1, hi1 = reading.hi1, in_contact = reading.in_contact;
  btVector3 centre = reading.centre;
  const double warm_impulse = normal_impulse(patch);
  detail::prepare_patch_size(patch, surface, t1, t2, warm_impulse > 0.0 ? warm_impulse / info.m_timeStep : 1.0,
                             warm_starts_);
  patch.line_log_c = patch.size.log_c;
  // A hemicylinder on a face or along a cylinder touches along a line (docs/model.md section 6,
  // "Tilted hemicylinders"); crossing a curved object, it touches at the crossing (an ellipse or
  // a disc, no l). On a jointed finger with joint coupling, the rule below.
  const bool line_contact = patch.size.shape == models::PatchShape::rectangle && tip.cylinder && have_axis;
  const btVector3& origin = tip.body->getWorldTransform().getOrigin();
  patch.cut_by_edge = false;
  patch.indentation = 0.0;
  patch.half_length = 0.0;
  if (!(line_contact && coupled_finger)) {
    centre = detail::place_patch(patch, tip, reading, previous_normal_force(patch, info.m_timeStep));
  } else if (std::abs(double((tip.body->getWorldTransform().getBasis() * tip.axis_local).dot(n))) <=
             std::sin(kCoupledLevelTilt)) {
    // On a jointed finger with joint coupling a line lying level (within kCoupledLevelTilt)
    // touches along the whole length over the object, centred on the fingertip (section 8,
    // "Edges", for the clipping).
    centre += t1 * (origin - centre).dot(t1);
    const detail::LineSpan span = detail::line_over_object(*patch.object, patch.object_child, centre, t1,
                                                           0.5 * tip.description.length, n);
    double contact_length = tip.description.length;
    if (span.to - span.from < tip.description.length * (1.0 - 1e-6)) {
      contact_length = std::max(span.to - span.from, 1e-3 * tip.description.length);
      centre += t1 * btScalar(0.5 * (span.from + span.to));
      patch.size.log_c =
          models::log_c_over({patch.size.log_c, patch.size.gamma, tip.description.length, tip.description.radius},
                             contact_length);
      patch.cut_by_edge = true;
    }
    patch.half_length = 0.5 * contact_length;
    const double load = previous_normal_force(patch, info.m_timeStep);  // the level line's chord depth, a^2 / (2 R')
    const double a = load > 0.0 ? std::exp(patch.size.log_c + patch.size.gamma * std::log(load)) : 0.0;
    patch.indentation = a * a / (2.0 * detail::line_radius(tip.description.radius, surface, t2));
    // The normal force of a level cylinder acts at the patch centre, as the model's pressure
    // (symmetric along the length) says. Left at Bullet's points along the line, the normal rows
    // and the opposed patches' tangential forces could both hold the object's tilt about t2, a
    // share the rigid model cannot decide: solved row by row it came out at 1.4 and 0.5 N of
    // tangential force for a 1.96 N bar, and the more loaded patch slipped early. With the points
    // at the centre the tilt goes to the tangential forces alone, shared by the object's balance.
    // A lone fingertip keeps the line's resistance to tilt.
    if (patch.grasp >= 0)
      for (int i = 0; i < patch.row_count; ++i)
        if (patch.distances[i] <= in_contact)
          move_contact_row(m_tmpSolverContactConstraintPool[patch.rows[i]], t1 * (centre - patch.points[i]).dot(t1));
  } else {
    // Tilted on a jointed finger with joint coupling: the points' extent along the axis.
    patch.half_length = std::min(0.5 * (hi1 - lo1), 0.5 * tip.description.length);
  }
  detail::set_patch_frame(patch, centre, n, t1, t2);

  const btSolverBody& object = m_tmpSolverBodyPool[patch.solver_body_object];
  const btSolverBody& fingertip = m_tmpSolverBodyPool[patch.solver_body_fingertip];
  patch.object_mass = body_at_patch(object, patch.frame.centre);
  patch.fingertip_mass = body_at_patch(fingertip, patch.frame.centre);
  Eigen::Matrix3d effective_mass = patch_effective_mass(patch.frame, patch.object_mass, patch.fingertip_mass);
  const auto matrix = [](const Eigen::Matrix3d& m) {
    return btMatrix3x3(btScalar(m(0, 0)), btScalar(m(0, 1)), btScalar(m(0, 2)), btScalar(m(1, 0)), btScalar(m(1, 1)),
                       btScalar(m(1, 2)), btScalar(m(2, 0)), btScalar(m(2, 1)), btScalar(m(2, 2)));
  };
  patch.fast = {t1, t2, n,
                to_bullet(patch.object_mass.arm), to_bullet(patch.fingertip_mass.arm),
                to_bullet(patch.object_mass.inverse_mass), to_bullet(patch.fingertip_mass.inverse_mass),
                matrix(patch.object_mass.inverse_inertia), matrix(patch.fingertip_mass.inverse_inertia)};
  // The fingertip as its joints hold it (support_chain.hpp): K' = K - G A^-1 G^T.
  patch.support.own.count = 0;
  patch.support.shared = nullptr;
  if (friction_ == ContactFriction::native) {  // reported only: Bullet's rows do the friction
    patch.block.active = false;
    patch.block.impulse.setZero();
    return;
  }
  if (joint_coupling_)
    effective_mass -= patch.support.prepare(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool,
                                            patch.grasp >= 0 ? &grasps_[patch.grasp].chain : nullptr,
                                            patch.solver_body_fingertip, patch.solver_body_object,
                                            fingertip_jacobian(patch));
  patch.block.prepare(0.5 * (effective_mass + effective_mass.transpose()));
  prepare_chained_normal(patch);

  // Warm start from the same pair's impulse of the previous step, in the new frame.
  patch.block.impulse.setZero();
  if (!(info.m_solverMode & SOLVER_USE_WARMSTARTING)) return;
  if (const detail::WarmStart* w = warm_starts_.previous(patch.fingertip_object, patch.object)) {
    const Eigen::Vector3d previous = detail::take_warm_start(patch, *w);
    const double impulse = normal_impulse(patch);
    if (impulse > 0.0) {
      const Eigen::Vector3d start = patch.block.warm_start(previous, limit_at(patch, impulse, info.m_timeStep));
      apply(patch, start);
      // The joints take the warm start over at once (they have none of their own), in one carry
      // for the patches that share the chain (carry_warm_starts).
      if (patch.support.chain().count > 0)
        add_transpose_product(patch.support.coupling, start.data(), warm_start_load(patch.support.chain()));
    }
  }
}

// The normal force of a patch reaches the fingertip's joints as slowly as its friction does: each
// of Bullet's normal rows is solved with the light fingertip's own mass, so of the push of a
// heavy finger behind it a sweep passes on only a fraction (m_tip / (m_tip + m_finger) for a
// fingertip fixed to its finger). Without warm starting, or with the rows in random order, 10 sweeps then
// leave the patch's normal force short of the grip force. So once per iteration the patch's
// normal rows are also solved as one row (their mean error, an impulse shared evenly) together
// with the joint rows behind the fingertip, by the same Schur complement as the friction block:
//   dN = -(e - w . r_c) / (K - c . w),   w = A^-1 c,
// e the rows' mean velocity error, r_c the joint rows' residual; the joint rows then take
// -A^-1 (r_c + c dN). Every row's impulse stays >= 0; Bullet's own rows share the load out.
void SoftFingerSolver::prepare_chained_normal(Patch& patch) {
  patch.normal_chained = false;
  const SupportChain& chain = patch.support.chain();
  if (!joint_coupling_ || chain.count == 0 || patch.row_count == 0) return;
  const int n = patch.row_count;
  RowSide sides[kMaxPatchPoints][2];
  for (int i = 0; i < n; ++i) row_sides(m_tmpSolverContactConstraintPool[patch.rows[i]], m_tmpSolverBodyPool, sides[i]);
  double mean_mass = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) mean_mass += row_pair_coupling(sides[i], sides[k]);
  mean_mass /= double(n * n);
  patch.normal_coupling = SupportChain::Vector::Zero(chain.count);
  for (int i = 0; i < n; ++i) patch.normal_coupling += chain.coupling_to(sides[i]);
  patch.normal_coupling /= double(n);
  patch.normal_response = chain.solve(patch.normal_coupling);
  const double chained_mass = mean_mass - patch.normal_coupling.dot(patch.normal_response);
  if (!(chained_mass > 1e-9 * mean_mass)) return;
  patch.normal_inverse_mass = 1.0 / chained_mass;
  patch.normal_chained = true;
}

void SoftFingerSolver::solve_chained_normal(Patch& patch) {
  if (!patch.normal_chained) return;
  SupportChain::Vector& residual = chain_error(patch.support.chain());
  const int n = patch.row_count;
  double mean_error = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const btSolverConstraint& row = m_tmpSolverContactConstraintPool[patch.rows[i]];
    mean_error += row_velocity_error(row, m_tmpSolverBodyPool);
    smallest = std::min(smallest, double(row.m_appliedImpulse));
  }
  mean_error /= double(n);
  double change = -(mean_error - patch.normal_response.dot(residual)) * patch.normal_inverse_mass;
  change = std::max(change, -double(n) * smallest);  // no row's impulse below zero
  if (!(std::abs(change) > 0.0)) return;
  for (int i = 0; i < n; ++i)
    apply_row_impulse(m_tmpSolverContactConstraintPool[patch.rows[i]], m_tmpSolverBodyPool, btScalar(change / n));
  residual.noalias() += patch.normal_coupling * change;
}

SupportChain::Vector& SoftFingerSolver::chain_error(const SupportChain& chain) {
  if (pending_.chain != &chain) {
    carry_pending();
    pending_.chain = &chain;
    pending_.error = chain.residual(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool);
    for (TakenChain& taken : taken_chains_)
      if (taken.chain == &chain) taken.carried_in = iteration_;
  }
  return pending_.error;
}

// Nothing between two patches' warm starts reads a velocity, so their joint impulses can wait
// for one carry: -A^-1 (G_1^T p_1 + G_2^T p_2) is the two carries' sum.
SupportChain::Vector& SoftFingerSolver::warm_start_load(const SupportChain& chain) {
  if (warm_pending_.chain != &chain) {
    carry_warm_starts();
    warm_pending_.chain = &chain;
    warm_pending_.error = SupportChain::Vector::Zero(chain.count);
  }
  return warm_pending_.error;
}

void SoftFingerSolver::carry_warm_starts() {
  if (warm_pending_.chain == nullptr) return;
  warm_pending_.chain->carry(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool, warm_pending_.error);
  warm_pending_.chain = nullptr;
}

void SoftFingerSolver::carry_pending() {
  if (pending_.chain == nullptr) return;
  pending_.chain->carry(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool, pending_.error);
  pending_.chain = nullptr;
}

// The patch's Jacobian on the fingertip, with the arm the block applies impulses at.
Eigen::Matrix<double, 3, 6> SoftFingerSolver::fingertip_jacobian(const Patch& patch) {
  return patch_jacobian(patch.frame, to_eigen(patch.fast.arm_fingertip));
}

// Sets a Bullet contact row up again after `change` has given it a new point or normal (its
// torque axes; its normals for a turn), as btSequentialImpulseConstraintSolver
// ::setupContactConstraint would have: its angular components and effective mass there, its
// velocity target for the same distance (rhs / jacDiagABInv = position target - normal velocity),
// and its warm start (already applied to the bodies along the old row) applied along the new one.
template <class Change>
void SoftFingerSolver::reset_contact_row(btSolverConstraint& row, Change change) {
  btSolverBody& a = m_tmpSolverBodyPool[row.m_solverBodyIdA];
  btSolverBody& b = m_tmpSolverBodyPool[row.m_solverBodyIdB];
  const btRigidBody* rb_a = a.m_originalBody;  // null for the fixed body
  const btRigidBody* rb_b = b.m_originalBody;
  const btScalar warm = row.m_appliedImpulse;
  if (warm != 0) apply_row_impulse(row, m_tmpSolverBodyPool, -warm);
  const btScalar old_jac = row.m_jacDiagABInv;
  const btScalar relaxation = old_jac * row_inverse_mass(row, a, b);
  const btScalar old_velocity = row_normal_velocity(row, a, b);
  change(rb_a, rb_b);
  if (rb_a) row.m_angularComponentA = rb_a->getInvInertiaTensorWorld() * row.m_relpos1CrossNormal * rb_a->getAngularFactor();
  if (rb_b) row.m_angularComponentB = rb_b->getInvInertiaTensorWorld() * row.m_relpos2CrossNormal * rb_b->getAngularFactor();
  const btScalar w = row_inverse_mass(row, a, b);
  if (!(w > 0) || !(old_jac > 0)) return;
  const btScalar jac = relaxation / w;
  row.m_rhs = (row.m_rhs / old_jac + old_velocity - row_normal_velocity(row, a, b)) * jac;
  row.m_rhsPenetration = row.m_rhsPenetration / old_jac * jac;
  row.m_cfm = row.m_cfm / old_jac * jac;
  row.m_jacDiagABInv = jac;
  if (warm != 0) apply_row_impulse(row, m_tmpSolverBodyPool, warm);
}

// Moves a Bullet contact row's point by shift (world), as if Bullet had found it there.
void SoftFingerSolver::move_contact_row(btSolverConstraint& row, const btVector3& shift) {
  const btVector3 n = row.m_contactNormal1.length2() > 0 ? row.m_contactNormal1 : -row.m_contactNormal2;
  reset_contact_row(row, [&](const btRigidBody* rb_a, const btRigidBody* rb_b) {
    if (rb_a) row.m_relpos1CrossNormal += shift.cross(n);
    if (rb_b) row.m_relpos2CrossNormal -= shift.cross(n);
  });
}

// Turns a Bullet contact row to the unit normal (either sign; the row keeps its own), at the
// arms Bullet set it up with (its manifold point's positions on each body).
void SoftFingerSolver::turn_contact_row(btSolverConstraint& row, const btVector3& normal) {
  const auto* point = static_cast<const btManifoldPoint*>(row.m_originalContactPoint);
  if (point == nullptr) return;
  const btVector3 old_normal = row.m_contactNormal1.length2() > 0 ? row.m_contactNormal1 : -row.m_contactNormal2;
  const btVector3 n = old_normal.dot(normal) >= 0 ? normal : -normal;
  reset_contact_row(row, [&](const btRigidBody* rb_a, const btRigidBody* rb_b) {
    if (rb_a) {
      row.m_contactNormal1 = n;
      row.m_relpos1CrossNormal = (point->getPositionWorldOnA() - rb_a->getWorldTransform().getOrigin()).cross(n);
    }
    if (rb_b) {
      row.m_contactNormal2 = -n;
      row.m_relpos2CrossNormal = -(point->getPositionWorldOnB() - rb_b->getWorldTransform().getOrigin()).cross(n);
    }
  });
}

// The normal force the patch's points carried at the end of the previous step (their manifold
// impulses over dt): the rows' impulse at the step's start is that scaled by Bullet's
// warm-starting factor (0.85), or 0 without warm starting.
double SoftFingerSolver::previous_normal_force(const Patch& patch, double dt) const {
  double impulse = 0.0;
  for (int i = 0; i < patch.row_count; ++i) {
    const auto* point =
        static_cast<const btManifoldPoint*>(m_tmpSolverContactConstraintPool[patch.rows[i]].m_originalContactPoint);
    if (point != nullptr) impulse += double(point->m_appliedImpulse);
  }
  return impulse / dt;
}

double SoftFingerSolver::normal_impulse(const Patch& patch) const {
  double sum = 0.0;
  for (int i = 0; i < patch.row_count; ++i)
    sum += double(m_tmpSolverContactConstraintPool[patch.rows[i]].m_appliedImpulse);
  return sum;
}

Eigen::Vector3d SoftFingerSolver::twist(const Patch& patch) const {
  const Patch::Fast& f = patch.fast;
  const btSolverBody& o = m_tmpSolverBodyPool[patch.solver_body_object];
  const btSolverBody& t = m_tmpSolverBodyPool[patch.solver_body_fingertip];
  // Velocities as Bullet will write them back (with the step's external force and torque:
  // leaving those out makes loads below the limit creep), zero for the shared static body.
  btVector3 v(0, 0, 0), w(0, 0, 0);
  if (o.m_originalBody) {
    const btVector3 wo = o.m_angularVelocity + o.m_externalTorqueImpulse + o.m_deltaAngularVelocity;
    v += o.m_linearVelocity + o.m_externalForceImpulse + o.m_deltaLinearVelocity + wo.cross(f.arm_object);
    w += wo;
  }
  if (t.m_originalBody) {
    const btVector3 wt = t.m_angularVelocity + t.m_externalTorqueImpulse + t.m_deltaAngularVelocity;
    v -= t.m_linearVelocity + t.m_externalForceImpulse + t.m_deltaLinearVelocity + wt.cross(f.arm_fingertip);
    w -= wt;
  }
  // Object relative to fingertip at the patch centre, in the patch frame.
  return {double(v.dot(f.t1)), double(v.dot(f.t2)), double(w.dot(f.n))};
}

void SoftFingerSolver::apply(const Patch& patch, const Eigen::Vector3d& delta) {
  const Patch::Fast& f = patch.fast;
  const btVector3 force = f.t1 * btScalar(delta.x()) + f.t2 * btScalar(delta.y());  // on the object
  const btVector3 spin = f.n * btScalar(delta.z());
  btSolverBody& o = m_tmpSolverBodyPool[patch.solver_body_object];
  btSolverBody& t = m_tmpSolverBodyPool[patch.solver_body_fingertip];
  if (o.m_originalBody) {  // static bodies stay put
    o.internalGetDeltaLinearVelocity() += f.inv_mass_object * force;
    o.internalGetDeltaAngularVelocity() += f.inv_inertia_object * (f.arm_object.cross(force) + spin);
  }
  if (t.m_originalBody) {
    t.internalGetDeltaLinearVelocity() -= f.inv_mass_fingertip * force;
    t.internalGetDeltaAngularVelocity() -= f.inv_inertia_fingertip * (f.arm_fingertip.cross(force) + spin);
  }
}

btScalar SoftFingerSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                                btPersistentManifold** manifolds, int numManifolds,
                                                btTypedConstraint** constraints, int numConstraints,
                                                const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
  double residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
  iteration_ = iteration;
  for (Patch& patch : patches_) solve_chained_normal(patch);
  for (Patch& patch : patches_) patch.held = false;
  for (Grasp& grasp : grasps_) {
    if (!solve_grasp(grasp, info.m_timeStep)) continue;
    for (int i = 0; i < grasp.patch_count; ++i) patches_[grasp.patches[i]].held = true;
  }
  for (Patch& patch : patches_) {
    if (!patch.block.active || patch.held) continue;
    const double impulse = normal_impulse(patch);
    const PatchBlock::Limit limit = impulse > 0.0 ? limit_at(patch, impulse, info.m_timeStep) : PatchBlock::Limit{};
    const double force_limit = limit.force, moment_limit = limit.moment;
    const SupportChain& chain = patch.support.chain();
    SupportChain::Vector* error = chain.count > 0 ? &chain_error(chain) : nullptr;
    Eigen::Vector3d twist_seen = twist(patch);
    if (error != nullptr) subtract_product(patch.support.response, *error, twist_seen.data());
    const Eigen::Vector3d delta = patch.block.solve(twist_seen, limit);
    // A change below 1e-9 of the limits does nothing a float (or double) body would notice,
    // and applying it would push denormal numbers through Bullet's float arithmetic (slow).
    if (std::abs(delta.x()) + std::abs(delta.y()) <= 1e-9 * force_limit && std::abs(delta.z()) <= 1e-9 * moment_limit)
      continue;
    apply(patch, delta);
    if (error != nullptr) add_transpose_product(patch.support.coupling, delta.data(), *error);
    // Bullet's residual is the squared velocity change a row makes; the block's is |K dp|^2.
    residual = std::max(residual, (patch.block.effective_mass * delta).squaredNorm());
  }
  // Every chain is carried once an iteration, also when no block of it needed its residual.
  for (const TakenChain& taken : taken_chains_)
    if (taken.carried_in != iteration) chain_error(*taken.chain);
  carry_pending();
  return btScalar(residual);
}

Eigen::Vector3d SoftFingerSolver::native_friction_impulse(const Patch& patch, const btContactSolverInfo& info,
                                                          bool& at_bound) const {
  const btVector3 centre = to_bullet(patch.frame.centre);
  btVector3 force(0, 0, 0), moment(0, 0, 0);  // impulses on the object; moment about the centre
  at_bound = false;
  // One row's impulse on the object: the row's Jacobian on the object's side times its impulse.
  // Bullet leaves a static body's side of a row zero; then it is minus the fingertip's side.
  const bool object_moves = m_tmpSolverBodyPool[patch.solver_body_object].m_originalBody != nullptr;
  const int side_body = object_moves ? patch.solver_body_object : patch.solver_body_fingertip;
  const btScalar side_sign = object_moves ? btScalar(1) : btScalar(-1);
  const auto add_row = [&](const btSolverConstraint& row, const btVector3* point) {
    const btScalar impulse = side_sign * row.m_appliedImpulse;
    const bool side_is_a = row.m_solverBodyIdA == side_body;
    const btVector3 linear = (side_is_a ? row.m_contactNormal1 : row.m_contactNormal2) * impulse;
    force += linear;
    if (point != nullptr)  // a friction row: its force acts at the point
      moment += (*point - centre).cross(linear);
    else  // a rolling or spinning row: a pure moment
      moment += (side_is_a ? row.m_relpos1CrossNormal : row.m_relpos2CrossNormal) * impulse;
    if (row.m_upperLimit > 0 && std::abs(row.m_appliedImpulse) >= row.m_upperLimit * btScalar(1 - 1e-5))
      at_bound = true;
  };
  const int directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 2 : 1;
  for (int i = 0; i < patch.row_count; ++i) {
    const btSolverConstraint& contact = m_tmpSolverContactConstraintPool[patch.rows[i]];
    for (int d = 0; d < directions; ++d)
      add_row(m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex + d], &patch.points[i]);
  }
  // Rolling and spinning rows name their contact row by index (m_frictionIndex).
  for (int j = 0; j < m_tmpSolverContactRollingFrictionConstraintPool.size(); ++j) {
    const btSolverConstraint& row = m_tmpSolverContactRollingFrictionConstraintPool[j];
    for (int i = 0; i < patch.row_count; ++i)
      if (row.m_frictionIndex == patch.rows[i]) add_row(row, nullptr);
  }
  const Patch::Fast& f = patch.fast;
  return {double(force.dot(f.t1)), double(force.dot(f.t2)), double(moment.dot(f.n))};
}

btScalar SoftFingerSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                                         const btContactSolverInfo& info) {
  const double dt = info.m_timeStep;
  const bool native = friction_ == ContactFriction::native;
  for (const Patch& patch : patches_) {
    bool on_bound = patch.block.clamped;
    const Eigen::Vector3d p = native ? native_friction_impulse(patch, info, on_bound) : patch.block.impulse;
    reports_.push_back(detail::patch_report(patch, fingertips_[patch.fingertip], normal_impulse(patch), p,
                                            twist(patch), on_bound, dt));
    if (!native) warm_starts_.record(detail::warm_start_of(patch, p));
  }
  patches_.clear();
  grasps_.clear();
  taken_chains_.clear();
  return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

}  // namespace softfinger::plugin
