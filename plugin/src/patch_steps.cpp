#include "patch_steps.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "softfinger/models/line_contact.hpp"

namespace softfinger::plugin::detail {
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
static_assert(int(ObjectSurfaceReading::flat) == int(SurfaceReading::flat) &&
              int(ObjectSurfaceReading::curved) == int(SurfaceReading::curved) &&
              int(ObjectSurfaceReading::edge) == int(SurfaceReading::edge) &&
              int(ObjectSurfaceReading::unread) == int(SurfaceReading::unread));

// The broadphase's id of a body in the world (-1 without a proxy). With Bullet's default
// btDbvtBroadphase ids are never reused, so a body deleted and another built at the same address
// and added has a different id.
int proxy_id(const btCollisionObject& body) {
  const btBroadphaseProxy* proxy = body.getBroadphaseHandle();
  return proxy == nullptr ? -1 : proxy->m_uniqueId;
}

// Index of body in the world's object array (hint: where it was last), -1 if not there.
int world_index(const btCollisionWorld& world, const btCollisionObject* body, int hint) {
  const btCollisionObjectArray& objects = world.getCollisionObjectArray();
  if (hint >= 0 && hint < objects.size() && objects[hint] == body) return hint;
  const int found = objects.findLinearSearch(const_cast<btCollisionObject*>(body));
  return found < objects.size() ? found : -1;
}

Eigen::Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
btVector3 to_bullet(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

}  // namespace

Fingertip::Fingertip(const FingertipDescription& d) : description(d), law(d) {
  cylinder = law.rectangular();
  const auto axis = unit_axis(d);
  axis_local = btVector3(btScalar(axis[0]), btScalar(axis[1]), btScalar(axis[2]));
}

const WarmStart* WarmStarts::previous(const btCollisionObject* fingertip, const btCollisionObject* object,
                                      const btVector3& at) const {
  const WarmStart* nearest = nullptr;
  btScalar best = 0;
  bool local_known = false;
  btVector3 local(0, 0, 0);
  for (const WarmStart& w : previous_) {
    if (w.fingertip != fingertip || w.object != object) continue;
    if (!local_known) local = object->getWorldTransform().invXform(at), local_known = true;
    const btScalar d = (w.centre_local - local).length2();
    if (nearest == nullptr || d < best) nearest = &w, best = d;
  }
  return nearest;
}

void WarmStarts::forget(const btCollisionObject* fingertip) {
  std::erase_if(previous_, [&](const WarmStart& w) { return w.fingertip == fingertip; });
  std::erase_if(next_, [&](const WarmStart& w) { return w.fingertip == fingertip; });
}

int FingertipRegistry::add(btCollisionObject& body, const FingertipDescription& description,
                           const btCollisionWorld* world) {
  Fingertip tip(description);  // validates: throws naming the fingertip and the field
  const std::string name = description.name.empty() ? std::string("fingertip") : "fingertip " + description.name;
  if (world == nullptr)
    throw std::logic_error(name + ": attach the solver to its world (solver.attach(world)) before registering");
  const int in_world = world_index(*world, &body, body.getWorldArrayIndex());
  if (in_world < 0) throw std::invalid_argument(name + ": the body is not in the solver's world (add it first)");
  tip.body = &body;
  tip.world_index = in_world;
  tip.proxy_id = proxy_id(body);
  const auto found = index_of_.find(&body);
  if (found != index_of_.end()) {  // replace the description, keep the registration
    fingertips_[std::size_t(found->second)] = tip;
    // What was carried over for this fingertip was computed with its old description.
    warm_starts_.forget(&body);
    return found->second;
  }
  fingertips_.push_back(tip);
  index_of_[&body] = size() - 1;
  return size() - 1;
}

bool FingertipRegistry::remove(const btCollisionObject& body) {
  const auto found = index_of_.find(&body);
  if (found == index_of_.end()) return false;
  forget(found->second);
  return true;
}

void FingertipRegistry::forget(int index) {
  warm_starts_.forget(fingertips_[std::size_t(index)].body);
  fingertips_.erase(fingertips_.begin() + index);
  index_of_.clear();
  for (int i = 0; i < size(); ++i) index_of_[fingertips_[std::size_t(i)].body] = i;
}

// Nothing here reads a body that is not in the world's object array (it may have been deleted):
// the array is searched for the pointer first, and only a body found there is asked for its
// broadphase id.
void FingertipRegistry::drop_not_in(const btCollisionWorld& world) {
  for (int i = size() - 1; i >= 0; --i) {
    Fingertip& tip = fingertips_[std::size_t(i)];
    tip.world_index = world_index(world, tip.body, tip.world_index);
    if (tip.world_index < 0 || proxy_id(*tip.body) != tip.proxy_id) forget(i);
  }
}

const FingertipDescription* FingertipRegistry::description(const btCollisionObject& body) const {
  const int found = index(&body);
  return found < 0 ? nullptr : &fingertips_[std::size_t(found)].description;
}

int FingertipRegistry::index(const btCollisionObject* body) const {
  if (index_of_.empty()) return -1;
  const auto found = index_of_.find(body);
  return found == index_of_.end() ? -1 : found->second;
}

// Frame: mean normal, t1 along the cylinder axis (or Bullet's plane space), centre in the
// middle of the points' extent along t1 and t2. Bullet's manifold points are the corners of
// the contact region, not a sample of it: three points of a line contact (two at one end)
// have their centroid a third of the way along, their extent's middle is the line's middle.
// Only points in contact shape the patch: Bullet keeps points that are still a fraction of a
// millimetre apart (within the breaking threshold), which belong to the fingertip's surface
// next to the contact, not to it. In contact: within 1 % of R of the deepest point.
PatchFrameReading read_patch_frame(const PatchState& patch, const Fingertip& tip, PatchGeometry geometry,
                                   bool take_face_normal) {
  PatchFrameReading out;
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
  // where the caller can turn its rows to it. Closer than 1 mrad the two are the same contact (to
  // 5e-7 in the cosine) and Bullet's rows are left alone.
  out.surface = geometry == PatchGeometry::from_contact
                    ? read_object_surface(*patch.object, patch.object_child, centroid, n)
                    : ObjectSurfaceAt{};
  // A region cut out of a concave shape is flat, with its face's normal from the triangles that
  // cover it: its points lie at the sides of triangles (where the region ends), which the mesh
  // reading alone leaves unread, and Bullet's normal there is the fingertip's rounded end's.
  if (patch.region_normal.length2() > btScalar(0) &&
      (out.surface.reading == SurfaceReading::flat || out.surface.reading == SurfaceReading::unread)) {
    out.surface.reading = SurfaceReading::flat;
    out.surface.normal = patch.region_normal;
  }
  const ObjectSurfaceAt& surface = out.surface;
  const double normal_cos = surface.normal.length2() > btScalar(0) ? double(surface.normal.dot(n)) : -1.0;
  if (surface.reading == SurfaceReading::curved && normal_cos > kSurfaceNormalCos) {
    n = surface.normal;
  } else if (surface.reading == SurfaceReading::flat && take_face_normal && normal_cos > kBoxFaceNormalCos &&
             normal_cos < kSameNormalCos) {
    n = surface.normal;
    out.turned_to_face = true;
  }
  btVector3 t1, t2;
  if (tip.cylinder) {
    const btVector3 axis = tip.body->getWorldTransform().getBasis() * tip.axis_local;
    t1 = axis - n * axis.dot(n);
    out.have_axis = t1.length2() > btScalar(1e-8);
    if (out.have_axis) t1.normalize();
  }
  if (!out.have_axis) btPlaneSpace1(n, t1, t2);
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
  out.centre = centroid + t1 * btScalar(0.5 * (lo1 + hi1)) + t2 * btScalar(0.5 * (lo2 + hi2));
  out.normal = n;
  out.t1 = t1;
  out.t2 = t2;
  out.lo1 = lo1;
  out.hi1 = hi1;
  out.in_contact = in_contact;
  out.centroid = centroid;
  return out;
}

namespace {

// The previous step's size law of the same pair, if it was computed for the same contact
// (same_contact) within 1 % of load (the law itself holds at any load; only a hemicylinder's
// switch between ellipse and line contact moves with it): sizing a patch costs about 3000
// instructions even from the tables (8000 solving Hertz's equation), comparing 500, and a held
// object's contact does not move.
bool reuse_patch_size(PatchState& patch, const models::RelativeCurvatures& curvatures, double load,
                      const WarmStart* w) {
  if (w == nullptr || !(w->size_load > 0.0)) return false;
  if (!same_contact(w->size_curvatures, curvatures) || !(std::abs(load / w->size_load - 1.0) <= 0.01)) return false;
  patch.size = w->size;
  patch.size_curvatures = w->size_curvatures;
  patch.size_load = w->size_load;
  return true;
}

}  // namespace

// The object's surface under the patch and, from it, the patch's shape and size law
// (docs/model.md section 8): the fingertip's own on a flat face, else the Hertz contact of both
// curvatures. The Hertz shape does not depend on N but for a hemicylinder's switch between an
// ellipse and a line contact; it is read at the normal impulse the rows were warm started with
// (1 N without one), and its size law a = c N^gamma holds for any N of the step.
void prepare_patch_size(PatchState& patch, const ObjectSurfaceAt& surface, const btVector3& t1, const btVector3& t2,
                        double load, const WarmStart* previous) {
  patch.object_surface = static_cast<ObjectSurfaceReading>(surface.reading);
  patch.size = patch.law->flat_patch();
  patch.size_load = 0.0;
  patch.major_axis = btVector3(0, 0, 0);
  patch.surface = patch.law->integrated_surface();
  if (surface.reading != SurfaceReading::curved) return;
  models::ObjectSurface object;
  object.radii = surface.radii;
  // alpha, from the fingertip's reference direction t1 (a hemicylinder's axis) to the object's.
  if (surface.axis.length2() > btScalar(0))
    object.crossing_angle = std::atan2(double(surface.axis.dot(t2)), double(surface.axis.dot(t1)));
  try {
    const models::RelativeCurvatures curvatures =
        models::relative_curvatures(models::hertz_geometry(patch.law->fingertip(), object));
    if (!reuse_patch_size(patch, curvatures, load, previous)) {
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

// SoftFingerSolver merges into one region only children whose spans touch (docs/model.md section 8,
// "Several regions"), so the union of theirs is the region's.
LineSpan span_over_region(const PatchState& patch, const Fingertip& tip, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal) {
  LineSpan out{0.0, 0.0};
  if (patch.child_count <= 1) {
    out = line_over_object(*patch.object, patch.object_child, centre, direction, half_length, normal);
  } else {
    bool any = false;
    for (int c = 0; c < patch.child_count; ++c) {
      const LineSpan span = line_over_object(*patch.object, patch.children[c], centre, direction, half_length, normal);
      if (!(span.to > span.from)) continue;
      out = any ? LineSpan{std::min(out.from, span.from), std::max(out.to, span.to)} : span;
      any = true;
    }
  }
  // A concave shape's region (the solver's split at gaps), from the fingertip's origin along the axis.
  if (patch.region_from < patch.region_to) {
    const double at = double((centre - tip.body->getWorldTransform().getOrigin()).dot(direction));
    out.from = std::max(out.from, patch.region_from - at);
    out.to = std::min(out.to, patch.region_to - at);
  }
  return out;
}

// R' across a line contact (docs/model.md section 8): the fingertip's R in series with the
// object's normal curvature across the fingertip's axis (along t2), by Euler's theorem from the
// object's principal radii (a flat face: R itself).
double line_radius(double radius, const ObjectSurfaceAt& surface, const btVector3& t2) {
  if (surface.reading != SurfaceReading::curved) return radius;
  const double c = surface.axis.length2() > btScalar(0) ? double(surface.axis.dot(t2)) : 1.0;
  const double curvature = c * c / surface.radii.along + (1.0 - c * c) / surface.radii.across;
  return 1.0 / (1.0 / radius + curvature);
}

// The part of a hemicylinder's length in contact and the patch on it (docs/model.md section 6,
// "Tilted hemicylinders", and section 8, "Edges"). Along the cylinder's lowest line, at axial s
// from the body's origin (the cylinder is centred on it), the indentation rises as
// -s (axis . n): the tilt is read from the fingertip's pose, not from Bullet's points (a
// capsule reports one point, a btCylinderShape a rim point). That line's foot on the face lies at
// s cos(tilt) - R sin(tilt) along t1. The span over the object (an edge clips it) and the load
// give the part in contact (models::tilted_line_contact), continuously in the tilt; the patch
// is that part's projection on the face, a carrying the load over it.
LinePatch line_patch(const PatchState& patch, const Fingertip& tip, const ObjectSurfaceAt& surface,
                     const btVector3& centre, const btVector3& t1, const btVector3& t2, double load) {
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
  const LineSpan over = span_over_region(patch, tip, middle, t1, 0.5 * L * cos_tilt, n);
  double from = over.from / cos_tilt, to = over.to / cos_tilt;  // axial
  LinePatch out;
  out.cut_by_edge = to - from < L * (1.0 - 1e-6);
  if (to - from < 1e-3 * L) {  // off the face: keep a sliver at the middle of what is left
    const double mid = 0.5 * (from + to);
    from = mid - 0.5e-3 * L, to = mid + 0.5e-3 * L;
  }
  const models::LineContactLaw law{patch.size.log_c, patch.size.gamma, L, line_radius(R, surface, t2)};
  models::LineIndentation part{from, to, 0.0, 0.5 * (from + to), false};
  if (load > 0.0 && std::isfinite(load)) part = models::tilted_line_contact(law, load, slope, from, to);
  out.indentation = part.deepest;
  out.centre = 0.5 * (part.from + part.to) * cos_tilt + shift;
  out.half_length = 0.5 * part.length() * cos_tilt;
  out.log_c = models::log_c_over(law, part.length());
  return out;
}

btVector3 place_patch(PatchState& patch, const Fingertip& tip, const PatchFrameReading& reading, double previous_load) {
  patch.cut_by_edge = false;
  patch.indentation = 0.0;
  patch.half_length = 0.0;
  btVector3 centre = reading.centre;
  if (!tip.cylinder || patch.size.shape != models::PatchShape::rectangle) return centre;
  if (reading.have_axis) {  // docs/model.md section 6, "Tilted hemicylinders"
    const btVector3& origin = tip.body->getWorldTransform().getOrigin();
    const LinePatch line = line_patch(patch, tip, reading.surface, centre, reading.t1, reading.t2, previous_load);
    centre += reading.t1 * btScalar(line.centre - double((centre - origin).dot(reading.t1))) +
              reading.t2 * (origin - centre).dot(reading.t2);
    patch.half_length = line.half_length;
    patch.indentation = line.indentation;
    patch.cut_by_edge = line.cut_by_edge;
    patch.size.log_c = line.log_c;
  } else {  // standing on its end (axis along the normal): the points' extent is what there is
    patch.half_length = std::min(0.5 * (reading.hi1 - reading.lo1), 0.5 * tip.description.length);
  }
  return centre;
}

Eigen::Matrix3d to_eigen_matrix(const btMatrix3x3& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = double(m[r][c]);
  return out;
}

// The impulse-to-velocity map Bullet applies: inverse mass times linear factor; angular factor
// on both sides of the world inverse inertia.
BodyAtPatch body_at_patch(const btSolverBody& body, const Eigen::Vector3d& centre) {
  BodyAtPatch out;
  if (body.m_originalBody == nullptr) return out;  // static: shares Bullet's fixed body
  out.inverse_mass = to_eigen(body.m_invMass).cwiseProduct(to_eigen(body.m_linearFactor));
  const Eigen::Vector3d af = to_eigen(body.m_angularFactor);
  out.inverse_inertia =
      af.asDiagonal() * to_eigen_matrix(body.m_originalBody->getInvInertiaTensorWorld()) * af.asDiagonal();
  out.arm = centre - to_eigen(body.m_originalBody->getCenterOfMassPosition());
  return out;
}

void add_patch_point(PatchState& patch, const btManifoldPoint& point, bool tip_is_body0) {
  patch.points[patch.row_count] = (point.getPositionWorldOnA() + point.getPositionWorldOnB()) * btScalar(0.5);
  patch.distances[patch.row_count] = double(point.getDistance());
  patch.normal_sum += (tip_is_body0 ? btScalar(1) : btScalar(-1)) * point.m_normalWorldOnB;
  ++patch.row_count;
}

void set_patch_frame(PatchState& patch, const btVector3& centre, const btVector3& n, const btVector3& t1,
                     const btVector3& t2) {
  patch.frame.centre = to_eigen(centre);
  patch.frame.normal = to_eigen(n);
  patch.frame.tangent1 = to_eigen(t1);
  patch.frame.tangent2 = to_eigen(t2);
  assert(std::abs(patch.frame.tangent1.cross(patch.frame.tangent2).dot(patch.frame.normal) - 1.0) < 1e-4);
  // ln(l); a single point (l = 0) is the strip limit of the table (ln(beta) -> -inf, clamped).
  patch.log_half_length = patch.half_length > 0.0 ? std::log(patch.half_length) : -1e300;
}

// m_z,max / (N dt) = lambda a mu for the iterations. The exact value (limits()) costs a log, an
// exp and a table lookup; within a step the normal impulse moves by tiny amounts between
// iterations, so the value is kept with its local exponent e = d ln(lambda a) / d ln N
// (gamma (1 - d ln lambda / d ln beta), at most 1/2) and extrapolated to first order while
// |dN / N| <= 1e-3: relative error <= (e dN/N)^2 / 2 <= 1.3e-7, far below float Bullet.
double torsion_per_impulse(PatchState& patch, double impulse, double dt) {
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

PatchBlock::Limit limit_at(PatchState& patch, double impulse, double dt) {
  const double moment = torsion_per_impulse(patch, impulse, dt) * impulse;
  return PatchBlock::Limit{patch.mu * impulse, moment, patch.surface, patch.cached_log_beta};
}

// The law's limits at the patch's normal impulse, in impulses (force x dt: docs/model.md section 6).
PatchImpulseLimits limits(const PatchState& patch, double impulse, double dt) {
  PatchImpulseLimits l{};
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

PatchReport patch_report(const PatchState& patch, const Fingertip& tip, double normal_impulse,
                         const Eigen::Vector3d& p, const Eigen::Vector3d& w, bool on_bound, double dt) {
  const PatchImpulseLimits l = limits(patch, normal_impulse, dt);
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
  const double radius = tip.description.radius;
  double deepest = 0.0;
  for (int i = 0; i < patch.row_count; ++i) deepest = std::min(deepest, patch.distances[i]);
  // An ellipse's extent against R is its minor semi-axis: across the fingertip's curvature
  // (its major one runs along the weaker relative curvature, a hemicylinder's axis).
  const double width = patch.size.shape == models::PatchShape::ellipse ? l.semi_minor : l.half_width;
  r.indentation = patch.indentation;
  r.outside_model = width > radius / 3.0 || std::max(-deepest, patch.indentation) > radius / 5.0 ||
                    patch.object_surface == ObjectSurfaceReading::edge ||
                    patch.object_surface == ObjectSurfaceReading::unread;
  return r;
}

WarmStart warm_start_of(const PatchState& patch, const Eigen::Vector3d& p) {
  const PatchFrame& f = patch.frame;
  models::PatchSize full = patch.size;  // the law before a line's scaling, for reuse_patch_size
  full.log_c = patch.line_log_c;
  return {patch.fingertip_object, patch.object, to_bullet(p.x() * f.tangent1 + p.y() * f.tangent2),
          to_bullet(p.z() * f.normal), patch.cached_impulse, patch.cached_torsion, patch.cached_exponent,
          patch.cached_log_beta, patch.log_half_length, patch.size.log_c, full, patch.size_curvatures,
          patch.size_load, patch.object->getWorldTransform().invXform(patch.anchor)};
}

Eigen::Vector3d take_warm_start(PatchState& patch, const WarmStart& w) {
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
  return {linear.dot(patch.frame.tangent1), linear.dot(patch.frame.tangent2), angular.dot(patch.frame.normal)};
}

}  // namespace softfinger::plugin::detail
