#include "object_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace softfinger::plugin::detail {
namespace {

// A point within this fraction of the radius of a cylinder's or a cone's rim is at the rim.
constexpr double kRimFraction = 0.05;

ObjectSurfaceAt flat() { return {}; }

ObjectSurfaceAt edge() {
  ObjectSurfaceAt s;
  s.reading = SurfaceReading::edge;
  return s;
}

ObjectSurfaceAt curved(const models::PrincipalRadii& radii, const btVector3& axis, const btVector3& normal) {
  ObjectSurfaceAt s;
  s.reading = SurfaceReading::curved;
  s.radii = radii;
  s.axis = axis;
  s.normal = normal;
  return s;
}

// The local point's offset from the axis `up` (its radial part), and its length.
struct Radial {
  btVector3 offset;
  double distance;
};
Radial radial(const btVector3& local, int up) {
  btVector3 offset = local;
  offset[up] = 0;
  return {offset, double(offset.length())};
}

// A sphere of radius R about the local point `centre`.
ObjectSurfaceAt sphere(double radius, const btTransform& frame, const btVector3& local, const btVector3& centre) {
  const btVector3 out = local - centre;
  if (out.length2() <= btScalar(0)) return edge();
  return curved(models::sphere_surface(radius), btVector3(0, 0, 0), frame.getBasis() * out.normalized());
}

// A cylinder of radius R and half-height h about the local axis `up`: the side or a cap, whichever
// the point is nearer (Bullet's points on a btCylinderShape lie up to 1.5 mm inside its side at
// these sizes), and the rim where it is near both.
ObjectSurfaceAt cylinder(double radius, double half_height, int up, const btTransform& frame, const btVector3& local) {
  const Radial r = radial(local, up);
  const double tolerance = kRimFraction * radius;
  const double from_side = std::abs(r.distance - radius), from_cap = std::abs(std::abs(double(local[up])) - half_height);
  if (from_side < tolerance && from_cap < tolerance) return edge();
  if (from_cap < from_side) return flat();
  if (!(r.distance > 0.0)) return edge();
  return curved(models::cylinder_surface(radius), frame.getBasis().getColumn(up),
                frame.getBasis() * (r.offset / btScalar(r.distance)));
}

// Bullet's btConeShape: base radius r at -H/2 along the local axis `up`, apex at +H/2.
ObjectSurfaceAt cone(const btConeShape& shape, const btTransform& frame, const btVector3& local) {
  const int up = shape.getConeUpIndex();
  const double r = double(shape.getRadius()), H = double(shape.getHeight());
  const double height = double(local[up]);
  const double tolerance = kRimFraction * r;
  const Radial radial_part = radial(local, up);
  const double section_radius = r * (0.5 * H - height) / H;
  const bool at_base = height < -0.5 * H + tolerance;
  if (at_base && radial_part.distance < r - tolerance) return flat();
  // The rim, or the apex (no curvature that Hertz can take).
  if (at_base || !(section_radius > tolerance) || !(radial_part.distance > 0.0)) return edge();
  const double half_angle = std::atan2(r, H);
  const btVector3 axis = frame.getBasis().getColumn(up);
  const btVector3 outward = frame.getBasis() * (radial_part.offset / btScalar(radial_part.distance));
  // On the side the outward normal leans towards the apex by the half-angle.
  const btVector3 normal = outward * btScalar(std::cos(half_angle)) + axis * btScalar(std::sin(half_angle));
  const btVector3 generator = (axis - normal * normal.dot(axis)).normalized();
  return curved(models::cone_surface(section_radius, half_angle), generator, normal);
}

// A box's face nearest the point, flat, with that face's outward normal: Bullet's normal between
// a box and a tilted capsule comes out of GJK perpendicular to the capsule's axis (measured:
// 2 degrees off the face for a 2 degree tilt), which would hide the tilt from the patch.
ObjectSurfaceAt box_face(const btBoxShape& box, const btTransform& frame, const btVector3& local) {
  const btVector3 extent = box.getHalfExtentsWithMargin();
  int nearest = 0;
  double gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double from_face = std::abs(double(extent[i]) - std::abs(double(local[i])));
    if (from_face < gap) gap = from_face, nearest = i;
  }
  btVector3 outward(0, 0, 0);
  outward[nearest] = local[nearest] < 0 ? btScalar(-1) : btScalar(1);
  ObjectSurfaceAt s = flat();
  s.normal = frame.getBasis() * outward;
  return s;
}

ObjectSurfaceAt read_shape(const btCollisionShape& shape, const btTransform& frame, const btVector3& point) {
  const btVector3 local = frame.invXform(point);
  switch (shape.getShapeType()) {
    case SPHERE_SHAPE_PROXYTYPE:
      return sphere(double(static_cast<const btSphereShape&>(shape).getRadius()), frame, local, btVector3(0, 0, 0));
    case CAPSULE_SHAPE_PROXYTYPE: {
      const auto& capsule = static_cast<const btCapsuleShape&>(shape);
      const int up = capsule.getUpAxis();
      const double radius = double(capsule.getRadius()), half_height = double(capsule.getHalfHeight());
      const double along = double(local[up]);
      if (std::abs(along) <= half_height) {
        const Radial r = radial(local, up);
        if (!(r.distance > 0.0)) return edge();
        return curved(models::cylinder_surface(radius), frame.getBasis().getColumn(up),
                      frame.getBasis() * (r.offset / btScalar(r.distance)));
      }
      btVector3 cap_centre(0, 0, 0);
      cap_centre[up] = btScalar(along > 0.0 ? half_height : -half_height);
      return sphere(radius, frame, local, cap_centre);
    }
    case CYLINDER_SHAPE_PROXYTYPE: {
      const auto& c = static_cast<const btCylinderShape&>(shape);
      const int up = c.getUpAxis();
      return cylinder(double(c.getRadius()), double(c.getHalfExtentsWithMargin()[up]), up, frame, local);
    }
    case CONE_SHAPE_PROXYTYPE:
      return cone(static_cast<const btConeShape&>(shape), frame, local);
    case BOX_SHAPE_PROXYTYPE:
      return box_face(static_cast<const btBoxShape&>(shape), frame, local);
    case CONVEX_HULL_SHAPE_PROXYTYPE:
    case CONVEX_POINT_CLOUD_SHAPE_PROXYTYPE:
    case CONVEX_TRIANGLEMESH_SHAPE_PROXYTYPE:
    case TRIANGLE_SHAPE_PROXYTYPE:
    case TRIANGLE_MESH_SHAPE_PROXYTYPE:
    case SCALED_TRIANGLE_MESH_SHAPE_PROXYTYPE:
    case GIMPACT_SHAPE_PROXYTYPE:
    case STATIC_PLANE_PROXYTYPE:
      return flat();
    default:  // a compound without a child index among them
      return {SurfaceReading::unread, {}, {0, 0, 0}, {0, 0, 0}};
  }
}

// The shape at the contact and its world frame: a compound's child at `child`.
std::pair<const btCollisionShape*, btTransform> shape_at(const btCollisionObject& object, int child) {
  const btCollisionShape* shape = object.getCollisionShape();
  btTransform frame = object.getWorldTransform();
  if (shape->getShapeType() == COMPOUND_SHAPE_PROXYTYPE) {
    const auto* compound = static_cast<const btCompoundShape*>(shape);
    if (child >= 0 && child < compound->getNumChildShapes()) {
      frame = frame * compound->getChildTransform(child);
      shape = compound->getChildShape(child);
    }
  }
  return {shape, frame};
}

}  // namespace

ObjectSurfaceAt read_object_surface(const btCollisionObject& object, int child, const btVector3& point) {
  const auto [shape, frame] = shape_at(object, child);
  return read_shape(*shape, frame, point);
}

LineSpan line_over_object(const btCollisionObject& object, int child, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal) {
  LineSpan span{-half_length, half_length};
  const auto [shape, frame] = shape_at(object, child);
  if (shape->getShapeType() != BOX_SHAPE_PROXYTYPE) return span;
  const btVector3 extent = static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin();
  const btVector3 at = frame.invXform(centre);
  const btVector3 along = frame.getBasis().transpose() * direction;
  const btVector3 across = frame.getBasis().transpose() * normal;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(double(across[i])) >= 0.5) continue;  // the face's own axis: the line lies on the face
    const double h = double(extent[i]), p = double(at[i]), d = double(along[i]);
    if (std::abs(d) < 1e-9) {  // along the face's edges: over it or not
      if (std::abs(p) > h) return {0.0, 0.0};
      continue;
    }
    const double a = (-h - p) / d, b = (h - p) / d;
    span.from = std::max(span.from, std::min(a, b));
    span.to = std::min(span.to, std::max(a, b));
  }
  return span;
}

}  // namespace softfinger::plugin::detail
