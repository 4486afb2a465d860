#include "object_surface.hpp"

#include <BulletCollision/CollisionShapes/btConvexPointCloudShape.h>
#include <BulletCollision/CollisionShapes/btConvexTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btScaledBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace softfinger::plugin::detail {
namespace {

// A point within this fraction of the radius of a cylinder's or a cone's rim is at the rim.
constexpr double kRimFraction = 0.05;

// A polyhedron's face: the vertices within this fraction of the polyhedron's diagonal of the
// supporting plane (70 um on a 40 mm cube: a face tilted 1 mrad from Bullet's normal is still read
// as that face, faces 5 degrees apart are not merged unless they are narrower than about 0.8 mm).
constexpr double kFaceTolerance = 1e-3;
// A contact point within the margin and this fraction of the diagonal of an edge or a vertex of
// a polyhedron is at it (a triangle's: of its longest side).
constexpr double kEdgeTolerance = 1e-3;
// cos(45 deg): a line whose face normal is closer than this to a cylinder's or a cone's axis lies
// on its cap or base.
constexpr double kCapCos = 0.70710678118654752;

ObjectSurfaceAt flat() { return {}; }

ObjectSurfaceAt flat(const btVector3& normal) {
  ObjectSurfaceAt s;
  s.normal = normal;
  return s;
}

ObjectSurfaceAt unread() { return {SurfaceReading::unread, {}, {0, 0, 0}, {0, 0, 0}}; }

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
  if (from_cap < from_side) return flat(frame.getBasis().getColumn(up) * (local[up] < 0 ? btScalar(-1) : btScalar(1)));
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
  if (at_base && radial_part.distance < r - tolerance) return flat(-frame.getBasis().getColumn(up));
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

// ---- Polyhedra: convex hulls, point clouds, convex meshes, triangles (docs/model.md section 8,
// "In the solver"). Bullet keeps their vertices only (a btConvexHullShape builds faces only on
// request, which would change the user's shape), so a face is found from the vertices each time:
// O(vertices) a pass, a handful of passes, nothing allocated.

// A polyhedron's vertices in its local frame, scaled as Bullet collides them, read in place: a
// point array or a striding mesh's vertex buffers. Its surface is their hull grown by `margin`.
struct Vertices {
  const btVector3* points = nullptr;
  int count = 0;
  const btStridingMeshInterface* mesh = nullptr;
  btVector3 scaling{1, 1, 1};
  double margin = 0.0;

  template <class Visit>
  void each(Visit&& visit) const {
    if (mesh == nullptr) {
      for (int i = 0; i < count; ++i) visit(points[i] * scaling);
      return;
    }
    for (int part = 0; part < mesh->getNumSubParts(); ++part) {
      const unsigned char* base = nullptr;
      const unsigned char* indices = nullptr;
      int vertex_count = 0, stride = 0, index_stride = 0, faces = 0;
      PHY_ScalarType type = PHY_FLOAT, index_type = PHY_INTEGER;
      mesh->getLockedReadOnlyVertexIndexBase(&base, vertex_count, type, stride, &indices, index_stride, faces,
                                              index_type, part);
      if (type == PHY_FLOAT || type == PHY_DOUBLE)
        for (int i = 0; i < vertex_count; ++i) visit(mesh_vertex(base + std::ptrdiff_t(i) * stride, type) * scaling);
      mesh->unLockReadOnlyVertexBase(part);
    }
  }

  static btVector3 mesh_vertex(const unsigned char* at, PHY_ScalarType type) {
    if (type == PHY_DOUBLE) {
      double v[3];
      std::memcpy(v, at, sizeof v);
      return {btScalar(v[0]), btScalar(v[1]), btScalar(v[2])};
    }
    float v[3];
    std::memcpy(v, at, sizeof v);
    return {btScalar(v[0]), btScalar(v[1]), btScalar(v[2])};
  }
};

// The polyhedron's diagonal (of its vertices' bounding box), the scale of its tolerances.
double diagonal(const Vertices& vertices) {
  btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi = -lo;
  bool any = false;
  vertices.each([&](const btVector3& v) {
    lo.setMin(v);
    hi.setMax(v);
    any = true;
  });
  return any ? double((hi - lo).length()) : 0.0;
}

// The feature supporting the polyhedron along the unit direction n: its vertices within
// `tolerance` of the supporting plane. e0 is one of them, e1 the one farthest from e0 and e2 the
// one farthest from the line e0 e1: a vertex if e1 is within the tolerance of e0, an edge if e2
// is of the line, else a face.
struct Support {
  enum class Kind { none, vertex, edge, face } kind = Kind::none;
  double top = 0.0;  // n . v on the plane
  btVector3 e0{0, 0, 0}, e1{0, 0, 0}, e2{0, 0, 0};
};

Support support(const Vertices& vertices, const btVector3& n, double tolerance) {
  Support s;
  double top = -std::numeric_limits<double>::infinity();
  vertices.each([&](const btVector3& v) { top = std::max(top, double(n.dot(v))); });
  if (!std::isfinite(top)) return s;
  s.top = top;
  bool first = true;
  double farthest = -1.0;
  vertices.each([&](const btVector3& v) {
    if (double(n.dot(v)) < top - tolerance) return;
    if (first) {
      s.e0 = s.e1 = v;
      first = false;
      farthest = 0.0;
    } else if (const double d = double((v - s.e0).length2()); d > farthest) {
      s.e1 = v, farthest = d;
    }
  });
  if (first) return s;
  s.kind = Support::Kind::vertex;
  if (!(std::sqrt(farthest) > tolerance)) return s;
  const btVector3 u = (s.e1 - s.e0).normalized();
  double widest = -1.0;
  vertices.each([&](const btVector3& v) {
    if (double(n.dot(v)) < top - tolerance) return;
    if (const double w = double(u.cross(v - s.e0).length()); w > widest) s.e2 = v, widest = w;
  });
  s.kind = widest > tolerance ? Support::Kind::face : Support::Kind::edge;
  return s;
}

// The face of the polyhedron under the contact point p (local), from the contact's normal n
// (local, unit, outward). Where the vertices supporting it along n span a face, that face. Bullet's
// normal can be off the face by degrees, though (GJK's between a face and a tilted capsule is
// perpendicular to the capsule's axis), and then it supports only an edge or a vertex of the
// face; if p lies at that edge or vertex (within the margin and kEdgeTolerance), the contact is
// there, else the supporting plane is turned about the edge or vertex towards p until it meets
// another vertex (a step of gift wrapping), at most twice: vertex, edge, face.
struct Face {
  enum class Kind { none, edge, face } kind = Kind::none;
  btVector3 normal{0, 0, 0};  // outward, unit (a face)
  double top = 0.0;           // normal . v of its vertices
  double tolerance = 0.0;     // of its vertices' distance from that plane
};

Face face_under(const Vertices& vertices, const btVector3& p, const btVector3& n) {
  Face out;
  const double size = diagonal(vertices);
  if (!(size > 0.0)) return out;
  const double tolerance = kFaceTolerance * size;
  const double at_feature = vertices.margin + kEdgeTolerance * size;
  btVector3 direction = n;
  for (int turn = 0; turn < 3; ++turn) {
    const Support s = support(vertices, direction, tolerance);
    if (s.kind == Support::Kind::none) return out;
    if (s.kind == Support::Kind::face) {
      btVector3 normal = (s.e1 - s.e0).cross(s.e2 - s.e0).normalized();
      if (normal.dot(direction) < btScalar(0)) normal = -normal;
      out.kind = Face::Kind::face;
      out.normal = normal;
      out.tolerance = tolerance;
      // The plane of all its vertices along its own normal (e0, e1, e2 lie within the tolerance).
      out.top = -std::numeric_limits<double>::infinity();
      vertices.each([&](const btVector3& v) { out.top = std::max(out.top, double(normal.dot(v))); });
      return out;
    }
    out.kind = Face::Kind::edge;
    // The plane's normal across the feature and the direction w in it from the feature towards p.
    const btVector3 r = p - s.e0;
    btVector3 across = direction, w;
    if (s.kind == Support::Kind::vertex) {
      w = r - direction * direction.dot(r);
    } else {
      const btVector3 u = (s.e1 - s.e0).normalized();
      across = direction - u * u.dot(direction);
      if (!(across.length2() > btScalar(0))) return out;
      across.normalize();
      w = u.cross(across);
      if (w.dot(r) < btScalar(0)) w = -w;
      w *= w.dot(r);
    }
    if (!(double(w.length()) > at_feature)) return out;  // the contact is at the edge or the vertex
    w.normalize();
    // Turned by phi towards w the plane's normal is across cos(phi) + w sin(phi), a vertex at
    // (a, b) along (w, across) from e0 reaches it at tan(phi) = -b / a: the least of those.
    double best = std::numeric_limits<double>::infinity(), best_a = 0.0, best_b = 0.0;
    vertices.each([&](const btVector3& v) {
      const btVector3 d = v - s.e0;
      const double a = double(d.dot(w));
      if (!(a > tolerance)) return;
      const double b = double(d.dot(across));
      if (const double slope = -b / a; slope < best) best = slope, best_a = a, best_b = b;
    });
    if (!std::isfinite(best)) return out;
    direction = (across * btScalar(best_a) - w * btScalar(best_b)).normalized();
  }
  return out;
}

// The polyhedron's reading at the local point: its face's (flat, with the face's normal), or an
// edge.
ObjectSurfaceAt polyhedron(const Vertices& vertices, const btTransform& frame, const btVector3& local,
                           const btVector3& local_normal) {
  const Face face = face_under(vertices, local, local_normal);
  switch (face.kind) {
    case Face::Kind::face: return flat(frame.getBasis() * face.normal);
    case Face::Kind::edge: return edge();
    case Face::Kind::none: break;
  }
  return unread();
}

// The vertices of a convex polyhedral shape (count 0: not one).
Vertices polyhedron_vertices(const btCollisionShape& shape) {
  Vertices v;
  switch (shape.getShapeType()) {
    case CONVEX_HULL_SHAPE_PROXYTYPE: {
      const auto& hull = static_cast<const btConvexHullShape&>(shape);
      v.points = hull.getUnscaledPoints();
      v.count = hull.getNumPoints();
      v.scaling = hull.getLocalScaling();
      break;
    }
    case CONVEX_POINT_CLOUD_SHAPE_PROXYTYPE: {
      const auto& cloud = static_cast<const btConvexPointCloudShape&>(shape);
      v.points = cloud.getUnscaledPoints();
      v.count = cloud.getNumPoints();
      v.scaling = cloud.getLocalScaling();
      break;
    }
    case CONVEX_TRIANGLEMESH_SHAPE_PROXYTYPE: {
      const auto& mesh = static_cast<const btConvexTriangleMeshShape&>(shape);
      v.mesh = mesh.getMeshInterface();
      v.scaling = mesh.getMeshInterface()->getScaling();
      v.count = v.mesh != nullptr ? 1 : 0;
      break;
    }
    case TRIANGLE_SHAPE_PROXYTYPE: {
      const auto& triangle = static_cast<const btTriangleShape&>(shape);
      v.points = triangle.m_vertices1;
      v.count = 3;
      break;
    }
    default: return v;
  }
  v.margin = double(static_cast<const btConvexShape&>(shape).getMargin());
  return v;
}

// One triangle of a concave mesh (index `triangle` of its only part), at the local point p:
// inside it (farther than kEdgeTolerance of its longest side from its sides), flat with its
// normal (on the side of Bullet's, a mesh's triangles being two-sided); at a side or a corner,
// or where the triangle is not known (a mesh of several parts: Bullet's contact does not say
// which part the solver's index belongs to), not read. The neighbour across a side is not known
// (Bullet's meshes keep no adjacency), so a seam of a flat face and a real edge of the mesh look
// the same: both are flagged, not guessed.
ObjectSurfaceAt mesh_triangle(const btStridingMeshInterface* mesh, const btVector3& scaling, int triangle,
                              const btTransform& frame, const btVector3& local, const btVector3& local_normal) {
  if (mesh == nullptr || triangle < 0 || mesh->getNumSubParts() != 1) return unread();
  const unsigned char* base = nullptr;
  const unsigned char* indices = nullptr;
  int vertex_count = 0, stride = 0, index_stride = 0, faces = 0;
  PHY_ScalarType type = PHY_FLOAT, index_type = PHY_INTEGER;
  mesh->getLockedReadOnlyVertexIndexBase(&base, vertex_count, type, stride, &indices, index_stride, faces, index_type, 0);
  btVector3 corner[3];
  bool known = triangle < faces && (type == PHY_FLOAT || type == PHY_DOUBLE);
  for (int k = 0; k < 3 && known; ++k) {
    const unsigned char* at = indices + std::ptrdiff_t(triangle) * index_stride;
    long index = -1;
    if (index_type == PHY_INTEGER) {
      int i[3];
      std::memcpy(i, at, sizeof i);
      index = i[k];
    } else if (index_type == PHY_SHORT) {
      unsigned short i[3];
      std::memcpy(i, at, sizeof i);
      index = i[k];
    } else if (index_type == PHY_UCHAR) {
      index = at[k];
    }
    known = index >= 0 && index < vertex_count;
    if (known) corner[k] = Vertices::mesh_vertex(base + std::ptrdiff_t(index) * stride, type) * scaling;
  }
  mesh->unLockReadOnlyVertexBase(0);
  if (!known) return unread();
  const btVector3 area = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
  if (!(area.length2() > btScalar(0))) return unread();
  btVector3 normal = area.normalized();
  if (normal.dot(local_normal) < btScalar(0)) normal = -normal;
  double longest = 0.0, nearest = std::numeric_limits<double>::infinity();
  const double winding = area.dot(normal) > btScalar(0) ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const btVector3 side = corner[(k + 1) % 3] - corner[k];
    longest = std::max(longest, double(side.length()));
    // Signed distance from the side's line in the plane, positive inside.
    nearest = std::min(nearest, winding * double(side.cross(local - corner[k]).dot(normal)) / double(side.length()));
  }
  if (!(nearest > kEdgeTolerance * longest)) return unread();
  return flat(frame.getBasis() * normal);
}

// `triangle`: the index of the mesh triangle Bullet gave the contact (-1 if none).
ObjectSurfaceAt read_shape(const btCollisionShape& shape, const btTransform& frame, const btVector3& point,
                           const btVector3& normal, int triangle) {
  const btVector3 local = frame.invXform(point);
  const btVector3 local_normal = frame.getBasis().transpose() * normal;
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
      return polyhedron(polyhedron_vertices(shape), frame, local, local_normal);
    case TRIANGLE_MESH_SHAPE_PROXYTYPE: {
      const btStridingMeshInterface* mesh = static_cast<const btTriangleMeshShape&>(shape).getMeshInterface();
      return mesh_triangle(mesh, mesh != nullptr ? mesh->getScaling() : btVector3(1, 1, 1), triangle, frame, local,
                           local_normal);
    }
    case SCALED_TRIANGLE_MESH_SHAPE_PROXYTYPE: {
      const auto& scaled = static_cast<const btScaledBvhTriangleMeshShape&>(shape);
      const btStridingMeshInterface* mesh = scaled.getChildShape()->getMeshInterface();
      return mesh_triangle(mesh, mesh != nullptr ? mesh->getScaling() * scaled.getLocalScaling() : btVector3(1, 1, 1),
                           triangle, frame, local, local_normal);
    }
    case GIMPACT_SHAPE_PROXYTYPE:
    case STATIC_PLANE_PROXYTYPE:
      return flat();
    default:  // a compound without a child index among them
      return unread();
  }
}

// The part of the line at + t along (local, unit along) over a disc of radius r about the local
// axis `up` (a cylinder's cap, a cone's base): the chord, clipped to span; empty if it misses.
LineSpan chord(LineSpan span, btVector3 at, btVector3 along, int up, double radius) {
  at[up] = 0;
  along[up] = 0;
  const double a = double(along.length2()), b = double(at.dot(along)), c = double(at.length2()) - radius * radius;
  if (!(a > 1e-12)) return c > 0.0 ? LineSpan{0.0, 0.0} : span;  // across the disc: a point of it or not
  const double discriminant = b * b - a * c;
  if (!(discriminant > 0.0)) return {0.0, 0.0};
  const double root = std::sqrt(discriminant);
  span.from = std::max(span.from, (-b - root) / a);
  span.to = std::min(span.to, (-b + root) / a);
  return span;
}

// The part of the line over a polyhedron's face: the face under `at` along `across` (local; as
// face_under reads it), its polygon (the vertices on its plane, walked round by gift wrapping,
// O(face vertices) a side) grown by the margin with sharp corners (as a box's face is clipped to
// its extent with its margin), and the line, projected on the face's plane, clipped to each side
// in turn. The whole line where no face is found (an edge: the reading flags it).
LineSpan over_face(LineSpan span, const Vertices& vertices, const btVector3& at, const btVector3& along,
                   const btVector3& across) {
  const Face face = face_under(vertices, at, across);
  if (face.kind != Face::Kind::face) return span;
  btVector3 eu, ev;
  btPlaneSpace1(face.normal, eu, ev);
  struct Point {
    double u, v;
  };
  const auto on_plane = [&](const btVector3& x) { return Point{double(x.dot(eu)), double(x.dot(ev))}; };
  const auto on_face = [&](const btVector3& x) { return double(face.normal.dot(x)) >= face.top - face.tolerance; };
  const Point c = on_plane(at), d = on_plane(along);
  // The first corner: the least u (then v) of the face's vertices.
  Point start{std::numeric_limits<double>::infinity(), 0.0};
  int corners = 0;
  vertices.each([&](const btVector3& x) {
    if (!on_face(x)) return;
    ++corners;
    const Point q = on_plane(x);
    if (q.u < start.u || (q.u == start.u && q.v < start.v)) start = q;
  });
  const double tolerance = face.tolerance, margin = vertices.margin;
  Point current = start;
  for (int side = 0; side <= corners; ++side) {
    // The next corner counter-clockwise: every other vertex of the face to the left of the side
    // (of collinear ones, the farthest).
    bool found = false;
    Point next{0.0, 0.0};
    double next_length = 0.0;
    vertices.each([&](const btVector3& x) {
      if (!on_face(x)) return;
      const Point q = on_plane(x);
      const double du = q.u - current.u, dv = q.v - current.v, length = std::hypot(du, dv);
      if (!(length > tolerance)) return;  // the current corner itself
      if (!found) {
        next = q, next_length = length, found = true;
        return;
      }
      const double turn = (next.u - current.u) * dv - (next.v - current.v) * du;  // > 0: q left of the side
      if (turn < -tolerance * next_length || (turn <= tolerance * next_length && length > next_length))
        next = q, next_length = length;
    });
    if (!found) return span;
    // The side's outward normal (right of current -> next), and the line's part inside it.
    const double nu = (next.v - current.v) / next_length, nv = -(next.u - current.u) / next_length;
    const double room = margin - (nu * (c.u - current.u) + nv * (c.v - current.v)), rate = nu * d.u + nv * d.v;
    if (std::abs(rate) < 1e-12) {
      if (room < 0.0) return {0.0, 0.0};
    } else if (rate > 0.0) {
      span.to = std::min(span.to, room / rate);
    } else {
      span.from = std::max(span.from, room / rate);
    }
    current = next;
    if (std::hypot(current.u - start.u, current.v - start.v) <= tolerance) return span;  // round
  }
  return span;
}

}  // namespace

ShapeAt shape_at(const btCollisionObject& object, int child) {
  const btCollisionShape* shape = object.getCollisionShape();
  btTransform frame = object.getWorldTransform();
  if (shape->getShapeType() != COMPOUND_SHAPE_PROXYTYPE) return {shape, frame, child};
  const auto* compound = static_cast<const btCompoundShape*>(shape);
  if (child >= 0 && child < compound->getNumChildShapes()) {
    frame = frame * compound->getChildTransform(child);
    shape = compound->getChildShape(child);
  }
  return {shape, frame, -1};
}

ObjectSurfaceAt read_object_surface(const btCollisionObject& object, int child, const btVector3& point,
                                    const btVector3& normal) {
  const ShapeAt at = shape_at(object, child);
  return read_shape(*at.shape, at.frame, point, normal, at.triangle);
}

LineSpan line_over_object(const btCollisionObject& object, int child, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal) {
  LineSpan span{-half_length, half_length};
  const ShapeAt on = shape_at(object, child);
  const btCollisionShape* shape = on.shape;
  const btVector3 at = on.frame.invXform(centre);
  const btVector3 along = on.frame.getBasis().transpose() * direction;
  const btVector3 across = on.frame.getBasis().transpose() * normal;
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE: break;
    case CYLINDER_SHAPE_PROXYTYPE: {  // its caps; its side is not clipped
      const auto* c = static_cast<const btCylinderShape*>(shape);
      const int up = c->getUpAxis();
      if (std::abs(double(across[up])) < kCapCos) return span;
      return chord(span, at, along, up, double(c->getRadius()));
    }
    case CONE_SHAPE_PROXYTYPE: {  // its base (its radius grown by the margin, as Bullet collides it)
      const auto* c = static_cast<const btConeShape*>(shape);
      const int up = c->getConeUpIndex();
      if (double(across[up]) > -kCapCos) return span;
      return chord(span, at, along, up, double(c->getRadius()) + double(c->getMargin()));
    }
    case CONVEX_HULL_SHAPE_PROXYTYPE:
    case CONVEX_POINT_CLOUD_SHAPE_PROXYTYPE:
    case CONVEX_TRIANGLEMESH_SHAPE_PROXYTYPE:
    case TRIANGLE_SHAPE_PROXYTYPE:
      return over_face(span, polyhedron_vertices(*shape), at, along, across);
    default: return span;
  }
  const btVector3 extent = static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin();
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
