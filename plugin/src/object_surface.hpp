#pragma once
// What the object's surface is where a fingertip touches it, read from its Bullet collision
// shape (internal to the plugin; docs/model.md section 8, "In the solver").
//
//   sphere                       curved: R, R
//   capsule                      its side: a cylinder of R (axis the capsule's); its caps: R, R
//   cylinder                     its side: R across, straight along the axis; its caps: flat;
//                                its rim: an edge (read as flat)
// Which part of a cylinder or a cone is touched is decided by the contact point (the nearer of
// side and cap; within 5 % of the radius of both: the rim), not by Bullet's normal, which can be
// tilted by degrees there.
//   cone                         its side: straight along the generator, r / cos(phi) across
//                                (r the section's radius there, phi the half-angle); its base:
//                                flat; its rim and its apex: an edge (read as flat)
//   box                          flat: the face nearest the point, with its own normal
//   convex hull, triangle mesh,  flat (their faces are; an edge or a corner of a polyhedron is
//   plane                        read as the face Bullet's normal gives)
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
  // The surface's own outward unit normal at the point (world): a curved surface's, or a box
  // face's (the face nearest the point); zero for other shapes. Bullet's normal on a
  // btCylinderShape's side comes out of GJK tilted by up to 3 degrees, and against a tilted
  // capsule by its tilt; the shape's geometry gives it exactly.
  btVector3 normal{0, 0, 0};
};

// `child` is the compound child index Bullet gave the contact point on the object's side (-1 if
// none); `point` the contact point (world).
ObjectSurfaceAt read_object_surface(const btCollisionObject& object, int child, const btVector3& point);

// The part of a line on the object's face that lies over the face: the line through `centre`
// (world) along the unit `direction`, from -half_length to +half_length, clipped to a box's
// extent across the face's normal `normal` (the box's two axes in the face; a compound's child at
// `child`). {from, to} along the line from `centre`; the whole line for any other shape (whose
// extent is not read), empty (from >= to) if the line misses the face.
struct LineSpan {
  double from, to;
};
LineSpan line_over_object(const btCollisionObject& object, int child, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal);

}  // namespace softfinger::plugin::detail
