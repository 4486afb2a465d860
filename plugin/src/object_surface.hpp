#pragma once
// What the object's surface is where a fingertip touches it, read from its Bullet collision
// shape (internal to the plugin; docs/model.md section 8, "In the solver").
//
//   sphere                       curved: R, R
//   capsule                      its side: a cylinder of R (axis the capsule's); its caps: R, R
//   cylinder                     its side: R across, straight along the axis; its caps: flat,
//                                with the cap's normal; its rim: an edge (read as flat)
// Which part of a cylinder or a cone is touched is decided by the contact point (the nearer of
// side and cap; within 5 % of the radius of both: the rim), not by Bullet's normal, which can be
// tilted by degrees there.
//   cone                         its side: straight along the generator, r / cos(phi) across
//                                (r the section's radius there, phi the half-angle); its base:
//                                flat, with the base's normal; its rim and its apex: an edge
//                                (read as flat)
//   box                          flat: the face nearest the point, with its own normal
//   convex hull, point cloud,    a face: flat, with the face's own normal (the face under the
//   convex triangle mesh,        point, found from the vertices: those on the plane supporting
//   triangle                     the shape along Bullet's normal, turned about an edge or a
//                                vertex towards the point when Bullet's normal is off the face);
//                                an edge or a vertex of the polyhedron: an edge (read as flat)
//   triangle mesh (one part)     inside a triangle: flat, with the triangle's normal; at a
//                                triangle's side or corner, or on a mesh of several parts: not
//                                read (the neighbour across a side is not known)
//   plane, GImpact mesh          flat (Bullet's normal)
//   anything else                not read: flat, and the report says so
//
// A compound shape is read at the child the contact point belongs to.
#include <btBulletDynamicsCommon.h>

#include "softfinger/models/hertz_contact.hpp"

namespace softfinger::plugin::detail {

enum class SurfaceReading { flat, curved, edge, unread };

struct ObjectSurfaceAt {
  SurfaceReading reading = SurfaceReading::flat;
  models::PrincipalRadii radii;   // the object's (flat: straight both ways)
  btVector3 axis{0, 0, 0};        // world direction of radii.along (zero where it does not matter)
  // The surface's own outward unit normal at the point (world): a curved surface's, a box
  // face's (the face nearest the point), a polyhedron's face's, a mesh triangle's, a cylinder's
  // cap's or a cone's base's; zero for other shapes. Bullet's normal on a
  // btCylinderShape's side comes out of GJK tilted by up to 3 degrees, and against a tilted
  // capsule by its tilt; the shape's geometry gives it exactly.
  btVector3 normal{0, 0, 0};
};

// The shape at a contact and its world frame: a compound's child at `child`. `triangle` is
// `child` for a shape that is not a compound (a mesh's triangle index), else -1: Bullet's index
// then names the child, and a mesh child's triangle is not known.
struct ShapeAt {
  const btCollisionShape* shape;
  btTransform frame;
  int triangle;
};
ShapeAt shape_at(const btCollisionObject& object, int child);

// `child` is the index Bullet gave the contact point on the object's side (a compound's child, a
// triangle mesh's triangle; -1 if none); `point` the contact point and `normal` Bullet's contact
// normal, out of the object (world, unit): a polyhedron's face is found from them.
ObjectSurfaceAt read_object_surface(const btCollisionObject& object, int child, const btVector3& point,
                                    const btVector3& normal);

// The part of a line on the object's face that lies over the face: the line through `centre`
// (world) along the unit `direction`, from -half_length to +half_length, clipped, on the face
// whose normal is about `normal` (a compound's child at `child`), to a box's extent along the
// face's two axes, a polyhedron's face's polygon (grown by the collision margin), or a cylinder's
// cap's or a cone's base's disc (the chord). {from, to} along the line from `centre`; the whole
// line for any other shape or part (whose extent is not read: a curved side, a polyhedron's edge,
// a mesh), empty (from >= to) if the line misses the face.
struct LineSpan {
  double from, to;
};
LineSpan line_over_object(const btCollisionObject& object, int child, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal);

}  // namespace softfinger::plugin::detail
