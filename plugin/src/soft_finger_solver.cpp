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
#include <utility>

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

// The patch of a staged row's region, with room for the row (a region of more than
// kMaxPatchPoints points continues in a second patch).
SoftFingerSolver::Patch& SoftFingerSolver::patch_for(const StagedRow& row, int region) {
  for (Patch& p : patches_)
    if (p.fingertip_object == row.tip && p.object == row.object && p.region == region && p.row_count < kMaxPatchPoints)
      return p;
  Patch& p = patches_.emplace_back();
  const detail::Fingertip& f = fingertips_[row.fingertip];
  p.fingertip = row.fingertip;
  p.fingertip_object = row.tip;
  p.object = row.object;
  p.region = region;
  p.child_count = 0;
  p.region_from = std::numeric_limits<double>::infinity();
  p.region_to = -std::numeric_limits<double>::infinity();
  p.region_normal = btVector3(0, 0, 0);
  p.solver_body_fingertip = row.solver_body_tip;
  p.solver_body_object = row.solver_body_object;
  p.mu = f.description.mu;
  p.law = &f.law;
  p.surface = f.law.integrated_surface();
  return p;
}

namespace {
const btManifoldPoint& point_of(const btSolverConstraint& row) {
  return *static_cast<const btManifoldPoint*>(row.m_originalContactPoint);
}
}  // namespace

// Whether two units' footprints touch (docs/model.md section 8, "Several regions"): a
// hemicylinder's along its axis (each the part of the line over its child's face, or its points'
// extent), within 1 % of R; a hemisphere's as discs of the pair's flat-face a (reach) about each
// point in contact.
bool SoftFingerSolver::footprints_touch(const RegionUnit& a, const RegionUnit& b, const StagedRow& pair,
                                        double reach) const {
  const detail::Fingertip& tip = fingertips_[pair.fingertip];
  const double tolerance = 0.01 * tip.description.radius;
  if (tip.cylinder) return std::max(a.from, b.from) - std::min(a.to, b.to) <= tolerance;
  const double touch = 2.0 * reach + tolerance;
  const btAlignedObjectArray<btSolverConstraint>& pool = m_tmpSolverContactConstraintPool;
  for (int i = a.first_row; i < int(staged_.size()); ++i) {
    if (staged_[i].unit != int(&a - units_.data())) continue;
    const btManifoldPoint& p = point_of(pool[staged_[i].row]);
    for (int j = b.first_row; j < int(staged_.size()); ++j) {
      if (staged_[j].unit != int(&b - units_.data())) continue;
      const btManifoldPoint& q = point_of(pool[staged_[j].row]);
      if (double((p.getPositionWorldOnA() - q.getPositionWorldOnA()).length()) <= touch) return true;
    }
  }
  return false;
}

namespace {

// Where a concave shape's triangles lie under a line (split_at_gaps): the line L(s) = origin +
// direction s, pressed along the unit `normal` (object -> fingertip), all in the shape's frame.
// A triangle covers the s where the line, taken along the normal onto the triangle's plane, falls
// inside it and lies within `depth` of it, if its own normal is within 45 degrees of the line's
// (a face the line can lie on, not a side wall). The covered parts are kept as disjoint sorted
// intervals, joined where they touch within `join` (neighbouring triangles of one face); past
// kMaxCover intervals the two nearest are joined (which can only fill a gap).
class LineCover : public btTriangleCallback {
 public:
  static constexpr int kMaxCover = 16;
  struct Interval {
    double from, to;
    double best;        // the longest single triangle's part of it
    btVector3 normal;   // that triangle's normal, turned to the line's side (shape frame)
  };
  LineCover(const btVector3& origin, const btVector3& direction, const btVector3& normal, double s_lo, double s_hi,
            double depth, double join)
      : origin_(origin), direction_(direction), normal_(normal), lo_(s_lo), hi_(s_hi), depth_(depth), join_(join) {}

  void processTriangle(btVector3* v, int, int) override {
    btVector3 m = (v[1] - v[0]).cross(v[2] - v[0]);
    if (!(m.length2() > btScalar(0))) return;
    m.normalize();
    const double facing = double(m.dot(normal_));
    if (std::abs(facing) < 0.70710678118654752) return;
    if (facing < 0.0) m = -m;
    // h(s): the line's height above the plane along the normal; X(s) = L(s) - h(s) n on it.
    const double h0 = double((origin_ - v[0]).dot(m)) / std::abs(facing), h1 = double(direction_.dot(m)) / std::abs(facing);
    double from = lo_, to = hi_;
    const auto keep = [&](double c0, double c1) {  // where c0 + c1 s >= 0
      if (std::abs(c1) < 1e-300) {
        if (c0 < 0.0) from = 1.0, to = 0.0;
        return;
      }
      const double root = -c0 / c1;
      if (c1 > 0.0) from = std::max(from, root); else to = std::min(to, root);
    };
    keep(depth_ - h0, -h1);  // h <= depth
    keep(depth_ + h0, h1);   // h >= -depth
    const btVector3 x0 = origin_ - normal_ * btScalar(h0), x1 = direction_ - normal_ * btScalar(h1);
    for (int e = 0; e < 3 && from < to; ++e) {
      const btVector3& a = v[e];
      const btVector3 edge = v[(e + 1) % 3] - a;
      const double side = double(edge.cross(v[(e + 2) % 3] - a).dot(m)) > 0.0 ? 1.0 : -1.0;
      keep(side * double(edge.cross(x0 - a).dot(m)), side * double(edge.cross(x1).dot(m)));
    }
    if (from < to) add(from, to, m);
  }
  int count() const { return count_; }
  const Interval& operator[](int i) const { return cover_[i]; }

 private:
  void add(double from, double to, const btVector3& normal) {
    Interval in{from, to, to - from, normal};
    int i = 0;
    while (i < count_ && cover_[i].to < in.from - join_) ++i;
    int j = i;  // cover_[i, j) overlap or touch it
    while (j < count_ && cover_[j].from <= in.to + join_) {
      in.from = std::min(in.from, cover_[j].from), in.to = std::max(in.to, cover_[j].to);
      if (cover_[j].best > in.best) in.best = cover_[j].best, in.normal = cover_[j].normal;
      ++j;
    }
    if (j == i && count_ == kMaxCover) {  // full: join the two nearest first
      int nearest = 0;
      for (int k = 1; k + 1 < count_; ++k)
        if (cover_[k + 1].from - cover_[k].to < cover_[nearest + 1].from - cover_[nearest].to) nearest = k;
      cover_[nearest].to = cover_[nearest + 1].to;
      for (int k = nearest + 1; k + 1 < count_; ++k) cover_[k] = cover_[k + 1];
      --count_;
      add(from, to, normal);
      return;
    }
    const int removed = j - i;
    if (removed == 0) {
      for (int k = count_; k > i; --k) cover_[k] = cover_[k - 1];
      ++count_;
    } else {
      for (int k = j; k < count_; ++k) cover_[k - removed + 1] = cover_[k];
      count_ -= removed - 1;
    }
    cover_[i] = in;
  }
  btVector3 origin_, direction_, normal_;
  double lo_, hi_, depth_, join_;
  Interval cover_[kMaxCover + 1];
  int count_ = 0;
};

}  // namespace

// A concave shape (a triangle mesh, btBvhTriangleMeshShape or GImpact) reports all its points
// under a fingertip in one manifold, whichever part of it they lie on (docs/model.md section 8,
// "Several regions"). Along a hemicylinder's line, the parts of the line that lie over the
// shape's faces (LineCover: within 2 % of R beyond the shape's margin of the line through its
// points in contact) are its regions: points in different parts are different regions, each
// with its part as its extent (to which its line is clipped) and the face's normal there.
void SoftFingerSolver::split_at_gaps(int u) {
  const StagedRow& head = staged_[units_[u].first_row];
  const detail::Fingertip& tip = fingertips_[head.fingertip];
  const detail::ShapeAt child_shape = detail::shape_at(*head.object, units_[u].child);
  const btCollisionShape* shape = child_shape.shape;
  const btTransform& frame = child_shape.frame;
  if (!tip.cylinder || !shape->isConcave()) return;
  const btAlignedObjectArray<btSolverConstraint>& pool = m_tmpSolverContactConstraintPool;
  // The unit's points in contact (as prepare_patch: within 1 % of R of its deepest), by their
  // coordinate along the axis from the fingertip's origin.
  int rows[kMaxPatchPoints];
  double along[kMaxPatchPoints];
  btVector3 at[kMaxPatchPoints];
  int n = 0;
  double deepest = std::numeric_limits<double>::infinity();
  btVector3 normal(0, 0, 0);
  for (int i = units_[u].first_row; i < int(staged_.size()); ++i) {
    if (staged_[i].unit != u) continue;
    const btManifoldPoint& p = point_of(pool[staged_[i].row]);
    deepest = std::min(deepest, double(p.getDistance()));
    normal += p.m_normalWorldOnB * (staged_[i].tip_is_body0 ? btScalar(1) : btScalar(-1));
  }
  if (!(normal.length2() > btScalar(1e-12))) return;
  normal.normalize();
  const btTransform& pose = tip.body->getWorldTransform();
  const btVector3 axis = pose.getBasis() * tip.axis_local;
  btVector3 t1 = axis - normal * axis.dot(normal);
  if (t1.length2() < btScalar(1e-8)) return;
  t1.normalize();
  const double R = tip.description.radius, L = tip.description.length;
  for (int i = units_[u].first_row; i < int(staged_.size()) && n < kMaxPatchPoints; ++i) {
    if (staged_[i].unit != u) continue;
    const btManifoldPoint& p = point_of(pool[staged_[i].row]);
    if (double(p.getDistance()) > deepest + 0.01 * R) continue;
    const btVector3 q = (p.getPositionWorldOnA() + p.getPositionWorldOnB()) * btScalar(0.5);
    const double s = double((q - pose.getOrigin()).dot(t1));
    int k = n++;
    for (; k > 0 && along[k - 1] > s; --k) rows[k] = rows[k - 1], along[k] = along[k - 1], at[k] = at[k - 1];
    rows[k] = i, along[k] = s, at[k] = q;
  }
  if (n < 2 || !(along[n - 1] - along[0] > 0.01 * R)) return;
  // The line through the first and the last point (level or tilted), in the shape's frame, over
  // the fingertip's length.
  const btVector3 direction = (at[n - 1] - at[0]) / btScalar(along[n - 1] - along[0]);
  const btVector3 origin = at[0] - direction * btScalar(along[0]);
  const double depth = 0.02 * R + double(shape->getMargin());
  const double s_lo = std::min(-0.5 * L, along[0]), s_hi = std::max(0.5 * L, along[n - 1]);
  const btMatrix3x3 to_local = frame.getBasis().transpose();
  LineCover cover(frame.invXform(origin), to_local * direction, to_local * normal, s_lo, s_hi, depth, 0.01 * R);
  const btVector3 a = frame.invXform(origin + direction * btScalar(s_lo));
  const btVector3 b = frame.invXform(origin + direction * btScalar(s_hi));
  const btVector3 pad(btScalar(2.0 * depth), btScalar(2.0 * depth), btScalar(2.0 * depth));
  btVector3 box_lo = a, box_hi = a;
  box_lo.setMin(b), box_hi.setMax(b);
  static_cast<const btConcaveShape*>(shape)->processAllTriangles(&cover, box_lo - pad, box_hi + pad);
  // Which covered part each point lies in (the nearest, for a point just beyond one).
  int part[kMaxPatchPoints];
  for (int k = 0; k < n; ++k) {
    part[k] = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int c = 0; c < cover.count(); ++c) {
      const double off = std::max({cover[c].from - along[k], along[k] - cover[c].to, 0.0});
      if (off < best) best = off, part[k] = c;
    }
    if (part[k] < 0) return;  // nothing read under the line: one region, as the points say
  }
  if (part[0] == part[n - 1]) return;  // one part (the points are in order along it)
  const btMatrix3x3& to_world = frame.getBasis();
  for (int k = 0; k < n;) {
    int last = k;
    while (last + 1 < n && part[last + 1] == part[k]) ++last;
    int target = u;
    if (k > 0) {
      int first_row = rows[k];
      for (int j = k; j <= last; ++j) first_row = std::min(first_row, rows[j]);
      target = int(units_.size());
      units_.push_back({first_row, units_[u].child, target, false, 0.0, 0.0, btVector3(0, 0, 0), false,
                        btVector3(0, 0, 0)});
    }
    const LineCover::Interval& in = cover[part[k]];
    RegionUnit& region = units_[target];
    region.from = in.from, region.to = in.to, region.bounded = true;
    // A mesh has no face normal of its own to read (object_surface.hpp), and Bullet's at a
    // region's outer end is the fingertip's rounded end's, which a region cut out of a line no
    // longer cancels with the other end's: the face's own is the region's.
    region.face_normal = to_world * in.normal;
    for (int j = k; j <= last; ++j) staged_[rows[j]].unit = target;
    k = last + 1;
  }
  // Rows not in contact stay with the unit's first region (the unit itself).
}

// The staged rows of one solveGroup call, split into regions (docs/model.md section
// 8, "Several regions"): a unit is the points of one fingertip on one compound child (or on the
// whole of an object that is not a compound); the units of a pair whose footprints touch are one
// region, and a unit with no point in contact joins the pair's first region. Each row's `unit`
// region is then its region's first unit.
void SoftFingerSolver::split_regions(double dt) {
  units_.clear();
  const int first = 0, end = int(staged_.size());
  for (int i = first; i < end; ++i) {
    StagedRow& r = staged_[i];
    r.unit = -1;
    r.region = -1;
    for (int u = 0; u < int(units_.size()); ++u) {
      const StagedRow& head = staged_[units_[u].first_row];
      if (head.tip == r.tip && head.object == r.object && units_[u].child == r.child) r.unit = u;
    }
    if (r.unit < 0) {
      r.unit = int(units_.size());
      units_.push_back({i, r.child, r.unit, false, 0.0, 0.0, btVector3(0, 0, 0), false, btVector3(0, 0, 0)});
    }
  }
  // A concave shape's points (one manifold for all its triangles) split where the line does not
  // touch it between them.
  for (int u = 0, count = int(units_.size()); u < count; ++u) split_at_gaps(u);
  // One unit per pair (every object that is not a compound, a compound touched on one child):
  // nothing to split.
  bool several = false;
  for (int u = 1; u < int(units_.size()) && !several; ++u)
    for (int v = 0; v < u && !several; ++v)
      several = staged_[units_[u].first_row].tip == staged_[units_[v].first_row].tip &&
                staged_[units_[u].first_row].object == staged_[units_[v].first_row].object;
  if (!several) {  // each unit holds its pair's deepest point
    for (RegionUnit& unit : units_) unit.touching = true;
    for (StagedRow& r : staged_) r.region = r.unit;
    return;
  }

  const btAlignedObjectArray<btSolverConstraint>& pool = m_tmpSolverContactConstraintPool;
  const auto same_pair = [&](const RegionUnit& a, const RegionUnit& b) {
    return staged_[a.first_row].tip == staged_[b.first_row].tip && staged_[a.first_row].object == staged_[b.first_row].object;
  };
  for (RegionUnit& unit : units_) {
    const StagedRow& head = staged_[unit.first_row];
    const detail::Fingertip& tip = fingertips_[head.fingertip];
    // In contact: within 1 % of R of the pair's deepest point, as prepare_patch shapes a patch.
    double deepest = std::numeric_limits<double>::infinity();
    for (int i = first; i < end; ++i)
      if (staged_[i].tip == head.tip && staged_[i].object == head.object)
        deepest = std::min(deepest, double(point_of(pool[staged_[i].row]).getDistance()));
    const double in_contact = deepest + 0.01 * tip.description.radius;
    btVector3 normal(0, 0, 0);
    const btManifoldPoint* lowest = nullptr;
    for (int i = unit.first_row; i < end; ++i) {
      if (&units_[staged_[i].unit] != &unit) continue;
      const btManifoldPoint& p = point_of(pool[staged_[i].row]);
      normal += p.m_normalWorldOnB * (staged_[i].tip_is_body0 ? btScalar(1) : btScalar(-1));
      if (double(p.getDistance()) <= in_contact) {
        unit.touching = true;
        if (lowest == nullptr || p.getDistance() < lowest->getDistance()) lowest = &p;
      }
    }
    unit.normal = normal.length2() > btScalar(1e-12) ? normal.normalized() : btVector3(0, 0, 1);
    if (!tip.cylinder || lowest == nullptr || unit.bounded) continue;
    // Along the fingertip's axis, from its origin: the line over the child's face, or, where the
    // line does not lie over a face whose extent is read, the points' own extent.
    const btTransform& pose = tip.body->getWorldTransform();
    const btVector3 axis = pose.getBasis() * tip.axis_local;
    btVector3 t1 = axis - unit.normal * axis.dot(unit.normal);
    if (t1.length2() < btScalar(1e-8)) {  // standing on its end: one footprint for all
      unit.from = -std::numeric_limits<double>::infinity(), unit.to = std::numeric_limits<double>::infinity();
      continue;
    }
    t1.normalize();
    const btVector3 at = (lowest->getPositionWorldOnA() + lowest->getPositionWorldOnB()) * btScalar(0.5);
    const btVector3 middle = at + t1 * (pose.getOrigin() - at).dot(t1);
    const detail::LineSpan span =
        detail::line_over_object(*head.object, unit.child, middle, t1, 0.5 * tip.description.length, unit.normal);
    if (span.to > span.from) {
      unit.from = span.from, unit.to = span.to;
      continue;
    }
    unit.from = std::numeric_limits<double>::infinity(), unit.to = -unit.from;
    for (int i = unit.first_row; i < end; ++i) {
      if (&units_[staged_[i].unit] != &unit) continue;
      const btManifoldPoint& p = point_of(pool[staged_[i].row]);
      if (double(p.getDistance()) > in_contact) continue;
      const double s = double(((p.getPositionWorldOnA() + p.getPositionWorldOnB()) * btScalar(0.5) - pose.getOrigin()).dot(t1));
      unit.from = std::min(unit.from, s), unit.to = std::max(unit.to, s);
    }
  }
  const auto root = [&](int u) {
    while (units_[u].region != u) u = units_[u].region;
    return u;
  };
  for (int u = 0; u < int(units_.size()); ++u) {
    if (!units_[u].touching) continue;
    const StagedRow& head = staged_[units_[u].first_row];
    const detail::Fingertip& tip = fingertips_[head.fingertip];
    double reach = 0.0;  // a hemisphere's flat-face a at the pair's load of the previous step
    if (!tip.cylinder) {
      double impulse = 0.0;
      for (int i = first; i < end; ++i)
        if (staged_[i].tip == head.tip && staged_[i].object == head.object)
          impulse += double(point_of(pool[staged_[i].row]).m_appliedImpulse);
      const double load = impulse / dt;
      const models::PatchSize& flat = tip.law.flat_patch();
      if (load > 0.0 && std::isfinite(load)) reach = std::exp(flat.log_c + flat.gamma * std::log(load));
    }
    for (int v = 0; v < u; ++v)
      if (units_[v].touching && same_pair(units_[u], units_[v]) && root(v) != root(u) &&
          footprints_touch(units_[v], units_[u], head, reach))
        units_[root(u)].region = root(v);
  }
  // A unit with no point in contact is not a region: its rows join the pair's first region (the
  // pair's deepest point is in contact, so there is one).
  for (int u = 0; u < int(units_.size()); ++u) {
    if (units_[u].touching) continue;
    for (int v = 0; v < int(units_.size()); ++v)
      if (units_[v].touching && same_pair(units_[u], units_[v])) {
        units_[u].region = root(v);
        break;
      }
  }
  for (int i = first; i < end; ++i) staged_[i].region = root(staged_[i].unit);
}

void SoftFingerSolver::convertContacts(btPersistentManifold** manifolds, int numManifolds,
                                       const btContactSolverInfo& info) {
  patches_.clear();
  staged_.clear();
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
    const int first_row = m_tmpSolverContactConstraintPool.size();
    // Normal rows (and friction rows bounded by 0), but with native friction Bullet's own rows.
    detail::convert_without_point_friction(*manifold, friction_ == ContactFriction::native,
                                           [&] { convertContact(manifold, info); });
    const int end_row = m_tmpSolverContactConstraintPool.size();
    if (end_row == first_row) continue;  // no point within the processing threshold, or static pair

    const btSolverConstraint& first = m_tmpSolverContactConstraintPool[first_row];
    const int sb_tip = tip_is_body0 ? first.m_solverBodyIdA : first.m_solverBodyIdB;
    const int sb_object = tip_is_body0 ? first.m_solverBodyIdB : first.m_solverBodyIdA;
    const btCollisionObject* tip = tip_is_body0 ? body0 : body1;
    const btCollisionObject* object = tip_is_body0 ? body1 : body0;
    const bool compound = object->getCollisionShape()->isCompound();
    for (int row = first_row; row < end_row; ++row) {
      const btManifoldPoint& cp = point_of(m_tmpSolverContactConstraintPool[row]);
      const int child = compound ? (tip_is_body0 ? cp.m_index1 : cp.m_index0) : -1;
      staged_.push_back({tip_is_body0 ? tip0 : tip1, tip, object, sb_tip, sb_object, row, child, tip_is_body0, -1, -1});
    }
  }
  // The pair's points, split into regions: one patch each (docs/model.md section 8, "Several regions").
  split_regions(info.m_timeStep);
  for (const StagedRow& staged : staged_) {
    Patch& patch = patch_for(staged, staged.region);
    const btManifoldPoint& cp = point_of(m_tmpSolverContactConstraintPool[staged.row]);
    const bool tip_is_body0 = staged.tip_is_body0;
    if (patch.row_count == 0) patch.object_child = tip_is_body0 ? cp.m_index1 : cp.m_index0;
    // The children whose faces the region's line may lie over (span_over_region): those with a
    // point in contact; the surface is read on the first of them.
    const RegionUnit& unit = units_[staged.unit];
    if (unit.touching && unit.bounded && patch.region_normal.length2() == btScalar(0))
      patch.region_normal = unit.face_normal;
    if (unit.touching) {
      patch.region_from = std::min(patch.region_from, unit.bounded ? unit.from : -std::numeric_limits<double>::infinity());
      patch.region_to = std::max(patch.region_to, unit.bounded ? unit.to : std::numeric_limits<double>::infinity());
    }
    if (staged.child >= 0 && unit.touching) {
      if (patch.child_count == 0) patch.object_child = tip_is_body0 ? cp.m_index1 : cp.m_index0;
      bool listed = false;
      for (int c = 0; c < patch.child_count; ++c) listed = listed || patch.children[c] == staged.child;
      if (!listed) patch.children[patch.child_count++] = staged.child;
    }
    patch.rows[patch.row_count] = staged.row;
    detail::add_patch_point(patch, cp, tip_is_body0);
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
    // Regions of one fingertip on the object (docs/model.md section 8, "Several regions"): where
    // the even share fails, that of their common slip is tried (solve_grasp).
    grasp.regions = false;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < i; ++j)
        grasp.regions = grasp.regions ||
                        patches_[grasp.patches[i]].solver_body_fingertip == patches_[grasp.patches[j]].solver_body_fingertip;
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
  GraspBlock::Vector next = grasp.block.stick(impulses, twists);
  PatchBlock::Limit limits[kMaxGraspPatches];
  int checked = 0;  // the patches whose limits are known, all inside the even share's up to here
  for (; checked < k; ++checked) {
    Patch& p = patches_[grasp.patches[checked]];
    const double impulse = normal_impulse(p);
    if (!(impulse > 0.0)) return false;
    limits[checked] = limit_at(p, impulse, dt);
    if (!limits[checked].inside(next.segment<3>(3 * checked))) break;
  }
  if (checked < k) {
    if (!grasp.regions) return false;
    for (int i = checked + 1; i < k; ++i) {
      Patch& p = patches_[grasp.patches[i]];
      const double impulse = normal_impulse(p);
      if (!(impulse > 0.0)) return false;
      limits[i] = limit_at(p, impulse, dt);
    }
    const auto inside = [&](const GraspBlock::Vector& share) {
      for (int i = 0; i < k; ++i)
        if (!limits[i].inside(share.segment<3>(3 * i))) return false;
      return true;
    };
    // Regions of one fingertip (docs/model.md section 8, "Several regions"). The even share would
    // load each region's spin, but the free direction of such a grasp is mostly the couple of
    // the regions' tangential forces across the fingertip's axis. The stick solution that holds
    // as long as any does is the one proportional to the wrenches the regions give when they
    // slip together: on the ellipse p_i = D_i^2 xi_i / |D_i xi_i|, D_i = diag(F, F, M) and xi_i
    // the region's rows of the common twist. That is the share with weights D_i^2 / c_i,
    // c_i = |D_i xi_i|: c_i = 1 first (exact for regions alike), then c_i times the level each
    // region reached (its |D_i xi_i| for the twist that share implies), twice, at this
    // iteration's limits. Only near the limit: below it the even share holds.
    double c[kMaxGraspPatches];
    for (int i = 0; i < k; ++i) c[i] = 1.0;
    for (int round = 0;; ++round) {
      GraspBlock::Vector scale(3 * k);
      for (int i = 0; i < k; ++i) {
        const double f = limits[i].force, m = limits[i].moment;
        scale.segment<3>(3 * i) << f * f / c[i], f * f / c[i], m * m / c[i];
      }
      grasp.reshared.prepare(grasp.block.effective_mass, scale);
      next = grasp.reshared.stick(impulses, twists);
      if (inside(next)) break;
      if (round == 2) return false;
      for (int i = 0; i < k; ++i) c[i] *= std::max(limits[i].level(next.segment<3>(3 * i)), 1e-6);
    }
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
  patch.anchor = reading.centroid;
  // The previous step's patch of this region: the pair's nearest one.
  const detail::WarmStart* previous = warm_starts_.previous(patch.fingertip_object, patch.object, reading.centroid);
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
                             previous);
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
    const detail::LineSpan span = detail::span_over_region(patch, tip, centre, t1, 0.5 * tip.description.length, n);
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

  // Warm start from the same region's impulse of the previous step, in the new frame.
  patch.block.impulse.setZero();
  if (!(info.m_solverMode & SOLVER_USE_WARMSTARTING)) return;
  if (previous != nullptr) {
    const Eigen::Vector3d last = detail::take_warm_start(patch, *previous);
    const double impulse = normal_impulse(patch);
    if (impulse > 0.0) {
      const Eigen::Vector3d start = patch.block.warm_start(last, limit_at(patch, impulse, info.m_timeStep));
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

// How many separate regions the patch's pair has this step (a region of more than
// kMaxPatchPoints points is two patches, counted once).
int SoftFingerSolver::region_count(const Patch& patch) const {
  int regions = 0;
  for (int i = 0; i < int(patches_.size()); ++i) {
    const Patch& other = patches_[i];
    if (other.fingertip_object != patch.fingertip_object || other.object != patch.object) continue;
    bool first_of_region = true;
    for (int j = 0; j < i && first_of_region; ++j)
      first_of_region = !(patches_[j].fingertip_object == other.fingertip_object && patches_[j].object == other.object &&
                          patches_[j].region == other.region);
    if (first_of_region) ++regions;
  }
  return regions;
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
    reports_.back().regions = region_count(patch);
    if (!native) warm_starts_.record(detail::warm_start_of(patch, p));
  }
  patches_.clear();
  grasps_.clear();
  taken_chains_.clear();
  return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

}  // namespace softfinger::plugin
