#include "softfinger/plugin/soft_finger_solver.hpp"

#include "object_surface.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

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
namespace {

// cos(10 deg): how far Bullet's normal may be from the object's own (a curved surface's, a box
// face's) for the latter to be the patch's (further, the contact is not where the shape's
// geometry says, and Bullet's is kept).
constexpr double kSurfaceNormalCos = 0.98480775301220806;
// cos(45 deg): a box face's normal replaces Bullet's up to this far off: GJK's normal against a
// capsule tilted by up to 20 degrees is perpendicular to the capsule's axis (beyond, its rounded
// end touches and the normal is the face's again).
constexpr double kBoxFaceNormalCos = 0.70710678118654752;
// cos(1 mrad): closer than this Bullet's normal and the surface's are the same contact.
constexpr double kSameNormalCos = 0.99999950000004167;
// A fingertip on a jointed finger with joint coupling (a gripper's) keeps the level-line rule of
// before the tilt was read (docs/model.md section 6, "Tilted hemicylinders"): its line is the
// whole length while the axis is within 1 degree of the face. In its grasps the normal rows act
// at the patch centre, so nothing but the patches' friction holds the object's rocking about t2,
// and Bullet leaves a bar rocked by 0.7 to 0.9 degrees at 10 iterations, 1/240 s and random row
// order (measured): read as a tilt, it would shorten the line by a solver artefact.
constexpr double kCoupledLevelTilt = 1.0 * 3.14159265358979323846 / 180.0;

// Two readings of a curved contact whose relative curvatures A, B and curvature across the
// fingertip's axis (A sin^2 phi + B cos^2 phi, phi the major axis's angle) agree to this
// fraction give patches whose a and b agree to 2 kSameCurvature (5e-7): a^3 goes as q / A with
// |d ln q / d ln(B/A)| <= 1/2, b / a moves by at most 2/3 of ln(B/A)'s change
// (hertz_shape_table.hpp), a line contact's half-width as the curvature across to the -1/2.
// About two float roundings, finer than the geometry Bullet reports; a held object's contact
// reads the same each step and is sized once.
constexpr double kSameCurvature = 2.5e-7;
// The same for the major axis's direction (rad): float's resolution of a direction.
constexpr double kSameAxis = 2.5e-7;

bool same_curvature(double a, double b) { return std::abs(a - b) <= kSameCurvature * std::max(a, b); }

double curvature_across(const models::RelativeCurvatures& c) {
  const double s = std::sin(c.major_axis_angle), co = std::cos(c.major_axis_angle);
  return c.A * s * s + c.B * co * co;
}

// Whether the contact of these curvatures has the patch of those within the tolerances above.
bool same_contact(const models::RelativeCurvatures& a, const models::RelativeCurvatures& b) {
  if (!same_curvature(a.A, b.A) || !same_curvature(a.B, b.B)) return false;
  double turn = std::abs(a.major_axis_angle - b.major_axis_angle);  // both in [0, pi)
  turn = std::min(turn, std::numbers::pi - turn);
  return turn <= kSameAxis && same_curvature(curvature_across(a), curvature_across(b));
}

// The report's reading is the internal one (object_surface.hpp), value for value.
static_assert(int(ObjectSurfaceReading::flat) == int(detail::SurfaceReading::flat) &&
              int(ObjectSurfaceReading::curved) == int(detail::SurfaceReading::curved) &&
              int(ObjectSurfaceReading::edge) == int(detail::SurfaceReading::edge) &&
              int(ObjectSurfaceReading::unread) == int(detail::SurfaceReading::unread));

// The broadphase's id of a body in the world (-1 without a proxy). With Bullet's default
// btDbvtBroadphase ids are never reused, so a body deleted and another built at the same address
// and added has a different id.
int proxy_id(const btCollisionObject& body) {
  const btBroadphaseProxy* proxy = body.getBroadphaseHandle();
  return proxy == nullptr ? -1 : proxy->m_uniqueId;
}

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
Eigen::Matrix3d to_eigen(const btMatrix3x3& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = double(m[r][c]);
  return out;
}

// The body as the block sees it: the impulse-to-velocity map Bullet applies (inverse mass times
// linear factor; angular factor on both sides of the world inverse inertia), arm to the centre.
BodyAtPatch body_at_patch(const btSolverBody& body, const Eigen::Vector3d& centre) {
  BodyAtPatch out;
  if (body.m_originalBody == nullptr) return out;  // static: shares Bullet's fixed body
  out.inverse_mass = to_eigen(body.m_invMass).cwiseProduct(to_eigen(body.m_linearFactor));
  const Eigen::Vector3d af = to_eigen(body.m_angularFactor);
  out.inverse_inertia =
      af.asDiagonal() * to_eigen(body.m_originalBody->getInvInertiaTensorWorld()) * af.asDiagonal();
  out.arm = centre - to_eigen(body.m_originalBody->getCenterOfMassPosition());
  return out;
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

// R' across a line contact (docs/model.md section 8): the fingertip's R in series with the
// object's normal curvature across the fingertip's axis (along t2), by Euler's theorem from the
// object's principal radii (a flat face: R itself).
double line_radius(double radius, const detail::ObjectSurfaceAt& surface, const btVector3& t2) {
  if (surface.reading != detail::SurfaceReading::curved) return radius;
  const double c = surface.axis.length2() > btScalar(0) ? double(surface.axis.dot(t2)) : 1.0;
  const double curvature = c * c / surface.radii.along + (1.0 - c * c) / surface.radii.across;
  return 1.0 / (1.0 / radius + curvature);
}

}  // namespace

SoftFingerSolver::SoftFingerSolver() = default;
SoftFingerSolver::~SoftFingerSolver() = default;

void SoftFingerSolver::attach(btDiscreteDynamicsWorld& world) {
  if (world_ != nullptr && world_ != &world)
    throw std::logic_error("SoftFingerSolver::attach: already attached to another world");
  world_ = &world;
  world.setConstraintSolver(this);
}

int SoftFingerSolver::world_index(const btCollisionObject* body, int hint) const {
  const btCollisionObjectArray& objects = world_->getCollisionObjectArray();
  if (hint >= 0 && hint < objects.size() && objects[hint] == body) return hint;
  const int found = objects.findLinearSearch(const_cast<btCollisionObject*>(body));
  return found < objects.size() ? found : -1;
}

int SoftFingerSolver::register_fingertip(btRigidBody& body, const FingertipDescription& description) {
  Fingertip tip(description);  // validates: throws naming the fingertip and the field
  const std::string name = description.name.empty() ? std::string("fingertip") : "fingertip " + description.name;
  if (world_ == nullptr)
    throw std::logic_error(name + ": attach the solver to its world (solver.attach(world)) before registering");
  const int in_world = world_index(&body, body.getWorldArrayIndex());
  if (in_world < 0)
    throw std::invalid_argument(name + ": the body is not in the solver's world (add it first)");
  tip.body = &body;
  tip.world_index = in_world;
  tip.proxy_id = proxy_id(body);
  tip.cylinder = tip.law.rectangular();
  const auto axis = unit_axis(description);
  tip.axis_local = btVector3(btScalar(axis[0]), btScalar(axis[1]), btScalar(axis[2]));

  const auto found = index_of_.find(&body);
  if (found != index_of_.end()) {  // replace the description, keep the registration
    fingertips_[found->second] = tip;
    // What was carried over for this fingertip was computed with its old description.
    std::erase_if(warm_previous_, [&](const WarmStart& w) { return w.fingertip == &body; });
    std::erase_if(warm_next_, [&](const WarmStart& w) { return w.fingertip == &body; });
    return found->second;
  }
  fingertips_.push_back(tip);
  index_of_[&body] = fingertip_count() - 1;
  return fingertip_count() - 1;
}

bool SoftFingerSolver::unregister_fingertip(const btCollisionObject& body) {
  const auto found = index_of_.find(&body);
  if (found == index_of_.end()) return false;
  forget_fingertip(found->second);
  return true;
}

void SoftFingerSolver::forget_fingertip(int index) {
  const btCollisionObject* body = fingertips_[index].body;
  std::erase_if(warm_previous_, [&](const WarmStart& w) { return w.fingertip == body; });
  std::erase_if(warm_next_, [&](const WarmStart& w) { return w.fingertip == body; });
  fingertips_.erase(fingertips_.begin() + index);
  index_of_.clear();
  for (int i = 0; i < fingertip_count(); ++i) index_of_[fingertips_[i].body] = i;
}

// A registration lasts while its body is in the world. Nothing here reads a body that is not in
// the world's object array (it may have been deleted): the array is searched for the pointer
// first, and only a body found there is asked for its broadphase id.
void SoftFingerSolver::drop_fingertips_not_in_world() {
  for (int i = fingertip_count() - 1; i >= 0; --i) {
    Fingertip& tip = fingertips_[i];
    tip.world_index = world_index(tip.body, tip.world_index);
    if (tip.world_index < 0 || proxy_id(*tip.body) != tip.proxy_id) forget_fingertip(i);
  }
}

const FingertipDescription* SoftFingerSolver::fingertip_description(const btCollisionObject& body) const {
  const int index = fingertip_index(&body);
  return index < 0 ? nullptr : &fingertips_[index].description;
}

int SoftFingerSolver::fingertip_index(const btCollisionObject* body) const {
  if (index_of_.empty()) return -1;
  const auto found = index_of_.find(body);
  return found == index_of_.end() ? -1 : found->second;
}

void SoftFingerSolver::prepareSolve(int numBodies, int numManifolds) {
  // Called, yet the attached world uses another solver: the caller is another world.
  if (world_ != nullptr && world_->getConstraintSolver() != this) refuse_foreign_world();
  btSequentialImpulseConstraintSolver::prepareSolve(numBodies, numManifolds);
  if (world_ != nullptr) drop_fingertips_not_in_world();
  reports_.clear();
  warm_previous_.swap(warm_next_);
  warm_next_.clear();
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
  const Fingertip& f = fingertips_[fingertip];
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
  const Fingertip& tip = fingertips_[patch.fingertip];
  // Frame: mean normal, t1 along the cylinder axis (or Bullet's plane space), centre in the
  // middle of the points' extent along t1 and t2. Bullet's manifold points are the corners of
  // the contact region, not a sample of it: three points of a line contact (two at one end)
  // have their centroid a third of the way along, their extent's middle is the line's middle.
  // Only points in contact shape the patch: Bullet keeps points that are still a fraction of a
  // millimetre apart (within the breaking threshold), which belong to the fingertip's surface
  // next to the contact, not to it. In contact: within 1 % of R of the deepest point.
  double deepest = patch.distances[0];
  for (int i = 1; i < patch.row_count; ++i) deepest = std::min(deepest, patch.distances[i]);
  const double in_contact = deepest + 0.01 * tip.description.radius;
  btVector3 centroid(0, 0, 0);
  int touching = 0;
  for (int i = 0; i < patch.row_count; ++i)
    if (patch.distances[i] <= in_contact) centroid += patch.points[i], ++touching;
  centroid /= btScalar(touching);
  btVector3 n = patch.normal_sum;
  if (n.length2() < btScalar(1e-12)) n = btVector3(0, 0, 1);  // opposite normals cancelled
  n.normalize();
  // The object's surface there. A curved one's own normal, where Bullet's is within 10 degrees of
  // it, is the patch's (Bullet's GJK tilts it by degrees on a cylinder's side). So is a flat
  // face's (a box's, a polyhedron's, a mesh triangle's, a cap's: object_surface.hpp) where
  // Bullet's is more than 1 mrad and less than 45 degrees off it (GJK's normal
  // between a box and a tilted capsule is perpendicular to the capsule's axis, off by the tilt),
  // and Bullet's normal rows are turned to it: left along GJK's, the pair's normal forces would
  // push the object along the face. Closer than 1 mrad the two are the same contact (to 5e-7 in the cosine) and Bullet's
  // rows are left alone; so are they on a jointed finger with joint coupling (below).
  const bool coupled_finger = joint_coupling_ && tip.body->getNumConstraintRefs() > 0;
  const detail::ObjectSurfaceAt surface = geometry_ == PatchGeometry::from_contact
                                              ? detail::read_object_surface(*patch.object, patch.object_child, centroid, n)
                                              : detail::ObjectSurfaceAt{};
  const double normal_cos = surface.normal.length2() > btScalar(0) ? double(surface.normal.dot(n)) : -1.0;
  if (surface.reading == detail::SurfaceReading::curved && normal_cos > kSurfaceNormalCos) {
    n = surface.normal;
  } else if (surface.reading == detail::SurfaceReading::flat && !coupled_finger && normal_cos > kBoxFaceNormalCos &&
             normal_cos < kSameNormalCos) {
    n = surface.normal;
    for (int i = 0; i < patch.row_count; ++i) turn_contact_row(m_tmpSolverContactConstraintPool[patch.rows[i]], n);
  }
  btVector3 t1, t2;
  bool have_axis = false;
  if (tip.cylinder) {
    const btVector3 axis = tip.body->getWorldTransform().getBasis() * tip.axis_local;
    t1 = axis - n * axis.dot(n);
    have_axis = t1.length2() > btScalar(1e-8);
    if (have_axis) t1.normalize();
  }
  if (!have_axis) btPlaneSpace1(n, t1, t2);
  t2 = n.cross(t1);
  double lo1 = 0.0, hi1 = 0.0, lo2 = 0.0, hi2 = 0.0;
  for (int i = 0; i < patch.row_count; ++i) {
    if (patch.distances[i] > in_contact) continue;
    const btVector3 d = patch.points[i] - centroid;
    lo1 = std::min(lo1, double(d.dot(t1)));
    hi1 = std::max(hi1, double(d.dot(t1)));
    lo2 = std::min(lo2, double(d.dot(t2)));
    hi2 = std::max(hi2, double(d.dot(t2)));
  }
  btVector3 centre = centroid + t1 * btScalar(0.5 * (lo1 + hi1)) + t2 * btScalar(0.5 * (lo2 + hi2));
  prepare_patch_size(patch, surface, t1, t2, info.m_timeStep);
  patch.line_log_c = patch.size.log_c;
  // A hemicylinder on a face or along a cylinder touches along a line (docs/model.md section 6,
  // "Tilted hemicylinders"); crossing a curved object, it touches at the crossing (an ellipse or
  // a disc, no l).
  patch.cut_by_edge = false;
  patch.indentation = 0.0;
  patch.half_length = 0.0;
  const bool line_contact = patch.size.shape == models::PatchShape::rectangle && tip.cylinder && have_axis;
  const btVector3& origin = tip.body->getWorldTransform().getOrigin();
  if (line_contact && !coupled_finger) {
    const LinePatch line = line_patch(patch, surface, centre, t1, t2, info.m_timeStep);
    centre += t1 * btScalar(line.centre - double((centre - origin).dot(t1))) + t2 * (origin - centre).dot(t2);
    patch.half_length = line.half_length;
    patch.indentation = line.indentation;
    patch.cut_by_edge = line.cut_by_edge;
    patch.size.log_c = line.log_c;
  } else if (line_contact && std::abs(double((tip.body->getWorldTransform().getBasis() * tip.axis_local).dot(n))) <=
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
    patch.indentation = a * a / (2.0 * line_radius(tip.description.radius, surface, t2));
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
  } else if (line_contact) {
    // Tilted on a jointed finger with joint coupling: the points' extent along the axis.
    patch.half_length = std::min(0.5 * (hi1 - lo1), 0.5 * tip.description.length);
  } else if (tip.cylinder && patch.size.shape == models::PatchShape::rectangle) {
    // Standing on its end (axis along the normal): the points' extent is what there is.
    patch.half_length = std::min(0.5 * (hi1 - lo1), 0.5 * tip.description.length);
  }
  patch.frame.centre = to_eigen(centre);
  patch.frame.normal = to_eigen(n);
  patch.frame.tangent1 = to_eigen(t1);
  patch.frame.tangent2 = to_eigen(t2);
  assert(std::abs(patch.frame.tangent1.cross(patch.frame.tangent2).dot(patch.frame.normal) - 1.0) < 1e-4);

  // ln(l); a single point (l = 0) is the strip limit of the table (ln(beta) -> -inf, clamped).
  patch.log_half_length = patch.half_length > 0.0 ? std::log(patch.half_length) : -1e300;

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
  for (const WarmStart& w : warm_previous_) {
    if (w.fingertip != patch.fingertip_object || w.object != patch.object) continue;
    // The torsion limit's linearisation stays valid across steps for the same l while N moves
    // by less than 1e-3 (the rule in torsion_per_impulse).
    models::PatchSize full = patch.size;
    full.log_c = patch.line_log_c;
    // l and a line's scaling to it move with the fingertip's tilt, by float rounding when it lies
    // level: within 1e-9 of ln l and ln c the linearisation is the same to far below the table's
    // 1e-6.
    if (std::abs(w.log_half_length - patch.log_half_length) <= 1e-9 && std::abs(w.log_c - patch.size.log_c) <= 1e-9 &&
        w.size == full) {
      patch.cached_impulse = w.cached_impulse;
      patch.cached_torsion = w.cached_torsion;
      patch.cached_exponent = w.cached_exponent;
      patch.cached_log_beta = w.cached_log_beta;
    }
    const Eigen::Vector3d linear = to_eigen(w.linear), angular = to_eigen(w.angular);
    const Eigen::Vector3d previous(linear.dot(patch.frame.tangent1), linear.dot(patch.frame.tangent2),
                                   angular.dot(patch.frame.normal));
    const double impulse = normal_impulse(patch);
    if (impulse > 0.0) {
      const Eigen::Vector3d start = patch.block.warm_start(previous, limit_at(patch, impulse, info.m_timeStep));
      apply(patch, start);
      // The joints take the warm start over at once (they have none of their own), in one carry
      // for the patches that share the chain (carry_warm_starts).
      if (patch.support.chain().count > 0)
        add_transpose_product(patch.support.coupling, start.data(), warm_start_load(patch.support.chain()));
    }
    break;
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

// The previous step's size law of the same pair, if it was computed for the same contact
// (same_contact) within 1 % of load (the law itself holds at any load; only a hemicylinder's
// switch between ellipse and line contact moves with it): sizing a patch costs about 3000
// instructions even from the tables (8000 solving Hertz's equation), comparing 500, and a held
// object's contact does not move.
bool SoftFingerSolver::reuse_patch_size(Patch& patch, const models::RelativeCurvatures& curvatures, double load) const {
  for (const WarmStart& w : warm_previous_) {
    if (w.fingertip != patch.fingertip_object || w.object != patch.object || !(w.size_load > 0.0)) continue;
    if (!same_contact(w.size_curvatures, curvatures) || !(std::abs(load / w.size_load - 1.0) <= 0.01)) return false;
    patch.size = w.size;
    patch.size_curvatures = w.size_curvatures;
    patch.size_load = w.size_load;
    return true;
  }
  return false;
}

// The object's surface under the patch and, from it, the patch's shape and size law
// (docs/model.md section 8): the fingertip's own on a flat face, else the Hertz contact of both
// curvatures. The Hertz shape does not depend on N but for a hemicylinder's switch between an
// ellipse and a line contact; it is read at the normal impulse the rows were warm started with
// (1 N without one), and its size law a = c N^gamma holds for any N of the step.
void SoftFingerSolver::prepare_patch_size(Patch& patch, const detail::ObjectSurfaceAt& surface, const btVector3& t1,
                                          const btVector3& t2, double dt) {
  patch.object_surface = static_cast<ObjectSurfaceReading>(surface.reading);
  patch.size = patch.law->flat_patch();
  patch.size_load = 0.0;
  patch.major_axis = btVector3(0, 0, 0);
  patch.surface = patch.law->integrated_surface();
  if (surface.reading != detail::SurfaceReading::curved) return;
  models::ObjectSurface object;
  object.radii = surface.radii;
  // alpha, from the fingertip's reference direction t1 (a hemicylinder's axis) to the object's.
  if (surface.axis.length2() > btScalar(0))
    object.crossing_angle = std::atan2(double(surface.axis.dot(t2)), double(surface.axis.dot(t1)));
  const double impulse = normal_impulse(patch);
  const double load = impulse > 0.0 ? impulse / dt : 1.0;
  try {
    const models::RelativeCurvatures curvatures =
        models::relative_curvatures(models::hertz_geometry(patch.law->fingertip(), object));
    if (!reuse_patch_size(patch, curvatures, load)) {
      patch.size = patch.law->patch_on(object, load);
      patch.size_curvatures = curvatures;
      patch.size_load = load;
    }
  } catch (const std::invalid_argument&) {  // a radius Bullet gave that Hertz cannot take
    patch.object_surface = ObjectSurfaceReading::unread;
    patch.size = patch.law->flat_patch();
    patch.size_load = 0.0;
    return;
  }
  if (patch.size.shape == models::PatchShape::ellipse) {
    const double angle = patch.size.major_axis_angle;
    patch.major_axis = t1 * btScalar(std::cos(angle)) + t2 * btScalar(std::sin(angle));
  }
  // The integrated surfaces are the rectangle's and the disc's; an ellipse, or a hemicylinder's
  // disc, is held by the ellipse of Eq. 19.
  if (patch.size.shape != patch.law->flat_patch().shape) patch.surface = nullptr;
}

// The part of a hemicylinder's length in contact and the patch on it (docs/model.md section 6,
// "Tilted hemicylinders", and section 8, "Edges"). Along the cylinder's lowest line, at axial s
// from the body's origin (the cylinder is centred on it), the indentation rises as
// -s (axis . n): the tilt is read from the fingertip's pose, not from Bullet's points (a
// capsule reports one point, a btCylinderShape a rim point). That line's foot on the face lies at
// s cos(tilt) - R sin(tilt) along t1. The span over the object (an edge clips it) and the load
// give the part in contact (models::tilted_line_contact), continuously in the tilt; the patch
// is that part's projection on the face, a carrying the load over it.
SoftFingerSolver::LinePatch SoftFingerSolver::line_patch(const Patch& patch, const detail::ObjectSurfaceAt& surface,
                                                         const btVector3& centre, const btVector3& t1,
                                                         const btVector3& t2, double dt) const {
  const Fingertip& tip = fingertips_[patch.fingertip];
  const double R = tip.description.radius, L = tip.description.length;
  const btTransform& pose = tip.body->getWorldTransform();
  const btVector3 axis = pose.getBasis() * tip.axis_local;
  const btVector3 n = t1.cross(t2);
  const double slope = std::clamp(-double(axis.dot(n)), -0.9999, 0.9999);  // d delta / ds
  const double cos_tilt = std::sqrt(1.0 - slope * slope);
  const double shift = -R * slope;  // the lowest line's foot from the axis's, along t1
  const double origin_along = double((pose.getOrigin() - centre).dot(t1));
  // Foot of s = 0 on the face, and the line's place across it (t2) the axis's too: Bullet's one
  // point of a capsule on a hull without margin lies up to 0.5 mm beside the line (measured).
  const btVector3 middle =
      centre + t1 * btScalar(origin_along + shift) + t2 * (pose.getOrigin() - centre).dot(t2);
  const detail::LineSpan over = detail::line_over_object(*patch.object, patch.object_child, middle, t1,
                                                         0.5 * L * cos_tilt, n);
  double from = over.from / cos_tilt, to = over.to / cos_tilt;  // axial
  LinePatch out;
  out.cut_by_edge = to - from < L * (1.0 - 1e-6);
  if (to - from < 1e-3 * L) {  // off the face: keep a sliver at the middle of what is left
    const double mid = 0.5 * (from + to);
    from = mid - 0.5e-3 * L, to = mid + 0.5e-3 * L;
  }
  const models::LineContactLaw law{patch.size.log_c, patch.size.gamma, L, line_radius(R, surface, t2)};
  const double load = previous_normal_force(patch, dt);
  models::LineIndentation part{from, to, 0.0, 0.5 * (from + to), false};
  if (load > 0.0 && std::isfinite(load)) part = models::tilted_line_contact(law, load, slope, from, to);
  out.indentation = part.deepest;
  out.centre = 0.5 * (part.from + part.to) * cos_tilt + shift;
  out.half_length = 0.5 * part.length() * cos_tilt;
  out.log_c = models::log_c_over(law, part.length());
  return out;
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

// m_z,max / (N dt) = lambda a mu for the iterations. The exact value (limits()) costs a log, an
// exp and a table lookup; within a step the normal impulse moves by tiny amounts between
// iterations, so the value is kept with its local exponent e = d ln(lambda a) / d ln N
// (gamma (1 - d ln lambda / d ln beta), at most 1/2) and extrapolated to first order while
// |dN / N| <= 1e-3: relative error <= (e dN/N)^2 / 2 <= 1.3e-7, far below float Bullet.
double SoftFingerSolver::torsion_per_impulse(Patch& patch, double impulse, double dt) {
  if (patch.cached_impulse > 0.0) {
    const double change = impulse / patch.cached_impulse - 1.0;
    if (std::abs(change) <= 1e-3) return patch.cached_torsion * (1.0 + patch.cached_exponent * change);
  }
  // ln(beta) is kept with it: within |dN / N| <= 1e-3 it moves by at most gamma 1e-3, and the
  // integrated surface's shape by far less than its table's error.
  const double log_pitch_a = patch.law->log_pitch_times_half_width(
      std::log(impulse / dt), patch.log_half_length, patch.size, &patch.cached_exponent, &patch.cached_log_beta);
  patch.cached_impulse = impulse;
  patch.cached_torsion = std::exp(log_pitch_a) * patch.mu;
  return patch.cached_torsion;
}

PatchBlock::Limit SoftFingerSolver::limit_at(Patch& patch, double impulse, double dt) {
  const double moment = torsion_per_impulse(patch, impulse, dt) * impulse;
  return PatchBlock::Limit{patch.mu * impulse, moment, patch.surface, patch.cached_log_beta};
}

// The law's limits at the patch's normal impulse, in impulses (force x dt: docs/model.md section 6).
SoftFingerSolver::Limits SoftFingerSolver::limits(const Patch& patch, double dt) const {
  Limits l{};
  const double impulse = normal_impulse(patch);
  l.normal_impulse = impulse > 0.0 ? impulse : 0.0;
  const models::PatchLimits p = patch.law->patch(l.normal_impulse / dt, patch.half_length, patch.size);
  l.half_width = p.half_width;
  l.semi_minor = p.semi_minor;
  l.beta = p.beta;
  l.log_beta = p.log_beta;
  l.pitch = p.pitch;
  l.force_limit = p.force_limit() * dt;
  l.moment_limit = p.moment_limit() * dt;
  return l;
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
    const Limits l = limits(patch, dt);
    bool on_bound = patch.block.clamped;
    const Eigen::Vector3d p = native ? native_friction_impulse(patch, info, on_bound) : patch.block.impulse;
    const Eigen::Vector3d w = twist(patch);
    const PatchFrame& f = patch.frame;
    PatchReport r;
    r.fingertip = patch.fingertip_object;
    r.object = patch.object;
    r.fingertip_index = patch.fingertip;
    r.point_count = patch.row_count;
    r.centre = to_bullet(f.centre);
    r.normal = to_bullet(f.normal);
    r.tangent1 = to_bullet(f.tangent1);
    r.normal_force = l.normal_impulse / dt;
    r.half_width = l.half_width;
    const bool rectangle = patch.size.shape == models::PatchShape::rectangle;
    r.half_length = rectangle ? patch.half_length : 0.0;
    r.beta = l.beta;
    r.pitch = l.pitch;
    r.shape = patch.size.shape;
    r.semi_minor = l.semi_minor;
    r.major_axis = patch.major_axis;
    r.object_surface = patch.object_surface;
    r.cut_by_edge = patch.cut_by_edge;
    r.force_limit = l.force_limit / dt;
    r.moment_limit = l.moment_limit / dt;
    r.friction_force = to_bullet((p.x() * f.tangent1 + p.y() * f.tangent2) / dt);
    r.friction_moment = p.z() / dt;
    if (l.force_limit > 0.0 && l.moment_limit > 0.0)
      r.utilisation = PatchBlock::Limit{l.force_limit, l.moment_limit, patch.surface, l.log_beta}.level(p);
    r.slip_velocity = to_bullet(w.x() * f.tangent1 + w.y() * f.tangent2);
    r.slip_spin = w.z();
    const double sliding = std::hypot(w.x(), w.y()) + l.half_width * std::abs(w.z());
    r.regime = on_bound || sliding > kStickSpeed ? PatchRegime::slip : PatchRegime::stick;
    const double radius = fingertips_[patch.fingertip].description.radius;
    double deepest = 0.0;
    for (int i = 0; i < patch.row_count; ++i) deepest = std::min(deepest, patch.distances[i]);
    // An ellipse's extent against R is its minor semi-axis: across the fingertip's curvature
    // (its major one runs along the weaker relative curvature, a hemicylinder's axis).
    const double width = patch.size.shape == models::PatchShape::ellipse ? l.semi_minor : l.half_width;
    r.indentation = patch.indentation;
    r.outside_model = width > radius / 3.0 || std::max(-deepest, patch.indentation) > radius / 5.0 ||
                      patch.object_surface == ObjectSurfaceReading::edge ||
                      patch.object_surface == ObjectSurfaceReading::unread;
    reports_.push_back(r);
    if (native) continue;
    models::PatchSize full = patch.size;  // the law before a line's scaling, for reuse_patch_size
    full.log_c = patch.line_log_c;
    warm_next_.push_back({patch.fingertip_object, patch.object,
                          to_bullet(p.x() * f.tangent1 + p.y() * f.tangent2), to_bullet(p.z() * f.normal),
                          patch.cached_impulse, patch.cached_torsion, patch.cached_exponent, patch.cached_log_beta,
                          patch.log_half_length, patch.size.log_c, full, patch.size_curvatures, patch.size_load});
  }
  patches_.clear();
  grasps_.clear();
  taken_chains_.clear();
  return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

}  // namespace softfinger::plugin
