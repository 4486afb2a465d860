// What the solver reads of the object's surface under a patch (docs/model.md section 8, "In the
// solver"): a hemispherical fingertip pressed onto static objects of each of Bullet's shapes, at
// places whose surface is known from the scene's own geometry, and the patch's shape that follows.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <BulletCollision/CollisionShapes/btConvexPointCloudShape.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace softfinger::plugin {
namespace {

using models::PatchShape;

constexpr double kTipRadius = 0.01;

struct Expected {
  ObjectSurfaceReading reading;
  PatchShape shape;
  bool outside_model;
};

struct Case {
  const char* name;
  // The static object, and the world point on its surface the fingertip is pressed onto along
  // -normal (unit, outward from the object there).
  std::function<std::unique_ptr<btCollisionShape>()> shape;
  btQuaternion orientation;
  btVector3 point, normal;
  Expected expected;
};

// The fingertip pressed onto the object with 5 N for 100 steps of 1 ms; its last report.
PatchReport pressed_report(const Case& c) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  solver.attach(world);
  world.setGravity(btVector3(0, 0, 0));

  std::unique_ptr<btCollisionShape> object_shape = c.shape();
  btDefaultMotionState object_state(btTransform(c.orientation, btVector3(0, 0, 0)));
  btRigidBody object(btRigidBody::btRigidBodyConstructionInfo(0, &object_state, object_shape.get()));
  world.addRigidBody(&object);

  btSphereShape tip_shape{btScalar(kTipRadius)};
  btVector3 inertia;
  tip_shape.calculateLocalInertia(btScalar(0.05), inertia);
  btDefaultMotionState tip_state(btTransform(btQuaternion::getIdentity(), c.point + c.normal * btScalar(kTipRadius)));
  btRigidBody tip(btRigidBody::btRigidBodyConstructionInfo(btScalar(0.05), &tip_state, &tip_shape, inertia));
  tip.setAngularFactor(btVector3(0, 0, 0));
  tip.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&tip);
  FingertipDescription hemisphere;
  hemisphere.shape = models::FingertipShape::hemisphere;
  solver.register_fingertip(tip, hemisphere);

  PatchReport last;
  for (int i = 0; i < 100; ++i) {
    tip.applyCentralForce(-c.normal * btScalar(5.0));
    world.stepSimulation(btScalar(1e-3), 0, btScalar(1e-3));
    if (!solver.patch_reports().empty()) last = solver.patch_reports().front();
  }
  world.removeRigidBody(&tip);
  world.removeRigidBody(&object);
  return last;
}

const btQuaternion kUpright = btQuaternion::getIdentity();
const btVector3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

std::unique_ptr<btCollisionShape> with_margin(std::unique_ptr<btCollisionShape> shape) {
  shape->setMargin(btScalar(0.0005));
  return shape;
}

// A compound of a box (child 0) and a sphere of 20 mm at x = 0.1 (child 1).
std::unique_ptr<btCollisionShape> box_and_sphere() {
  auto compound = std::make_unique<btCompoundShape>();
  static btBoxShape box(btVector3(0.03, 0.03, 0.03));
  static btSphereShape sphere(0.02);
  box.setMargin(btScalar(0.0005));
  compound->addChildShape(btTransform::getIdentity(), &box);
  compound->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0.1, 0, 0)), &sphere);
  return compound;
}

// A convex hull of the 8 corners of a 60 mm cube (btBoxShape::getVertex), with no margin: the
// same surface as the btBoxShape of those extents.
std::unique_ptr<btCollisionShape> cube_hull() {
  btBoxShape box(btVector3(0.03, 0.03, 0.03));
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < 8; ++i) {
    btVector3 corner;
    box.getVertex(i, corner);
    hull->addPoint(corner, false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(0);
  return hull;
}

// The same cube as the URDF loader builds its hulls: the corners moved in by the margin, which
// Bullet adds back all round (rounding the edges and corners with it).
std::unique_ptr<btCollisionShape> shrunk_cube_hull() {
  constexpr btScalar margin = 0.0005f, h = 0.03f - margin;
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < 8; ++i) hull->addPoint(btVector3(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h), false);
  hull->setMargin(0);
  hull->recalcLocalAabb();
  hull->setMargin(margin);
  return hull;
}

std::unique_ptr<btCollisionShape> cube_point_cloud() {
  static btVector3 corners[8];
  for (int i = 0; i < 8; ++i) corners[i] = btVector3(i & 1 ? 0.03f : -0.03f, i & 2 ? 0.03f : -0.03f, i & 4 ? 0.03f : -0.03f);
  auto cloud = std::make_unique<btConvexPointCloudShape>(corners, 8, btVector3(1, 1, 1));
  cloud->setMargin(0);
  return cloud;
}

// A hexagonal prism along z, circumradius 30 mm, 60 mm long, a corner at +x: its side faces'
// normals at 30 + 60 k degrees from x.
std::unique_ptr<btCollisionShape> hexagonal_prism() {
  auto hull = std::make_unique<btConvexHullShape>();
  for (int k = 0; k < 6; ++k) {
    const double angle = k * std::numbers::pi / 3.0;
    for (const double z : {-0.03, 0.03})
      hull->addPoint(btVector3(btScalar(0.03 * std::cos(angle)), btScalar(0.03 * std::sin(angle)), btScalar(z)), false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(0);
  return hull;
}

// Two triangles making the square |x|, |y| <= 30 mm at z = 0 (seam along x = y), a static mesh.
struct SquareMesh {
  btTriangleMesh mesh;
  SquareMesh() {
    const btVector3 a(-0.03f, -0.03f, 0), b(0.03f, -0.03f, 0), c(0.03f, 0.03f, 0), d(-0.03f, 0.03f, 0);
    mesh.addTriangle(a, b, c);
    mesh.addTriangle(a, c, d);
  }
};
std::unique_ptr<btCollisionShape> square_mesh() {
  static SquareMesh square;
  return std::make_unique<btBvhTriangleMeshShape>(&square.mesh, true);
}

// The 60 mm cube as a btConvexTriangleMeshShape of its 12 triangles (its vertices read from the
// mesh's buffers, each corner 4 to 6 times).
std::unique_ptr<btCollisionShape> cube_triangle_mesh() {
  static btTriangleMesh mesh = [] {
    btTriangleMesh m;
    const auto corner = [](int i) {
      return btVector3(i & 1 ? 0.03f : -0.03f, i & 2 ? 0.03f : -0.03f, i & 4 ? 0.03f : -0.03f);
    };
    // Each face's 4 corners (bit `axis` fixed to `side`), as two triangles.
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        int c[4], n = 0;
        for (int i = 0; i < 8; ++i)
          if (((i >> axis) & 1) == side) c[n++] = i;
        m.addTriangle(corner(c[0]), corner(c[1]), corner(c[3]));
        m.addTriangle(corner(c[0]), corner(c[3]), corner(c[2]));
      }
    return m;
  }();
  auto shape = std::make_unique<btConvexTriangleMeshShape>(&mesh);
  shape->setMargin(0);
  return shape;
}

// The square mesh scaled by 1.5 in x and y (btScaledBvhTriangleMeshShape).
std::unique_ptr<btCollisionShape> scaled_square_mesh() {
  static SquareMesh square;
  static btBvhTriangleMeshShape unscaled(&square.mesh, true);
  return std::make_unique<btScaledBvhTriangleMeshShape>(&unscaled, btVector3(1.5f, 1.5f, 1));
}

class ObjectSurface : public ::testing::TestWithParam<Case> {};

TEST_P(ObjectSurface, IsReadFromTheShapeWhereTheFingertipTouchesIt) {
  const Case& c = GetParam();
  const PatchReport r = pressed_report(c);
  ASSERT_GT(r.normal_force, 1.0) << "no contact";
  EXPECT_EQ(r.object_surface, c.expected.reading);
  EXPECT_EQ(r.shape, c.expected.shape);
  EXPECT_EQ(r.outside_model, c.expected.outside_model);
  // A curved surface's own normal is the patch's (Bullet's may be tilted on a cylinder), and a
  // face's is the patch's or within 1 mrad of it (the solver leaves Bullet's normal then).
  if (c.expected.reading == ObjectSurfaceReading::curved) {
    EXPECT_GT(double(r.normal.dot(c.normal)), 1.0 - 1e-6);
  }
  if (c.expected.reading == ObjectSurfaceReading::flat) {
    EXPECT_GT(double(r.normal.dot(c.normal)), 1.0 - 5e-7);
  }
}

const Expected kCurvedDisc{ObjectSurfaceReading::curved, PatchShape::disc, false};
const Expected kCurvedEllipse{ObjectSurfaceReading::curved, PatchShape::ellipse, false};
const Expected kFlatDisc{ObjectSurfaceReading::flat, PatchShape::disc, false};
const Expected kEdge{ObjectSurfaceReading::edge, PatchShape::disc, true};
const Expected kUnread{ObjectSurfaceReading::unread, PatchShape::disc, true};
const btVector3 kEdgeXZ = btVector3(1, 0, 1).normalized(), kCorner = btVector3(1, 1, 1).normalized();
// Turned 20 degrees about x then 30 about z: a face's normal is not Bullet's frame's axis.
const btQuaternion kTurned = btQuaternion(btVector3(0, 0, 1), btScalar(std::numbers::pi / 6)) *
                             btQuaternion(btVector3(1, 0, 0), btScalar(std::numbers::pi / 9));
const btVector3 kTurnedZ = quatRotate(kTurned, kZ);

INSTANTIATE_TEST_SUITE_P(
    BulletShapes, ObjectSurface,
    ::testing::Values(
        Case{"sphere", [] { return std::make_unique<btSphereShape>(0.02); }, kUpright, {0.02, 0, 0}, kX, kCurvedDisc},
        Case{"box_face", [] { return with_margin(std::make_unique<btBoxShape>(btVector3(0.03, 0.03, 0.03))); },
             kUpright, {0, 0, 0.03}, kZ, kFlatDisc},
        // Capsule along z (up axis 2): its side a cylinder, its cap a sphere.
        Case{"capsule_side", [] { return std::make_unique<btCapsuleShapeZ>(0.02, 0.06); }, kUpright, {0.02, 0, 0}, kX,
             kCurvedEllipse},
        Case{"capsule_cap", [] { return std::make_unique<btCapsuleShapeZ>(0.02, 0.06); }, kUpright, {0, 0, 0.05}, kZ,
             kCurvedDisc},
        // btCylinderShape along y: its side (Bullet's point and normal are off there: read from
        // the point, the normal from the shape), its cap, its rim.
        Case{"cylinder_side",
             [] { return with_margin(std::make_unique<btCylinderShape>(btVector3(0.02, 0.03, 0.02))); }, kUpright,
             {0.02, 0, 0}, kX, kCurvedEllipse},
        Case{"cylinder_cap",
             [] { return with_margin(std::make_unique<btCylinderShape>(btVector3(0.02, 0.03, 0.02))); }, kUpright,
             {0, 0.03, 0}, kY, kFlatDisc},
        Case{"cylinder_rim",
             [] { return with_margin(std::make_unique<btCylinderShape>(btVector3(0.02, 0.03, 0.02))); }, kUpright,
             {btScalar(0.02 / std::sqrt(2.0)), 0.03, btScalar(0.02 / std::sqrt(2.0))},
             btVector3(1, 1.4142135f, 1).normalized(), kEdge},
        // A cone along y (radius 30 mm, height 60 mm, base at y = -0.03): its side half way up, its base.
        Case{"cone_side", [] { return with_margin(std::make_unique<btConeShape>(0.03, 0.06)); }, kUpright,
             {0.015, 0, 0}, btVector3(2, 1, 0).normalized(), kCurvedEllipse},
        Case{"cone_base", [] { return with_margin(std::make_unique<btConeShape>(0.03, 0.06)); }, kUpright,
             {0, -0.03, 0}, -kY, kFlatDisc},
        // A compound: each child read as itself.
        Case{"compound_box_child", box_and_sphere, kUpright, {0, 0, 0.03}, kZ, kFlatDisc},
        Case{"compound_sphere_child", box_and_sphere, kUpright, {0.12, 0, 0}, kX, kCurvedDisc},
        // Polyhedra: a face flat with its own normal, an edge or a corner flagged.
        Case{"hull_face", cube_hull, kUpright, {0.005f, -0.01f, 0.03f}, kZ, kFlatDisc},
        Case{"hull_face_turned", cube_hull, kTurned, quatRotate(kTurned, btVector3(0.01f, 0.005f, 0.03f)), kTurnedZ,
             kFlatDisc},
        Case{"hull_edge", cube_hull, kUpright, {0.03f, 0.01f, 0.03f}, kEdgeXZ, kEdge},
        Case{"hull_corner", cube_hull, kUpright, {0.03f, 0.03f, 0.03f}, kCorner, kEdge},
        Case{"shrunk_hull_face", shrunk_cube_hull, kUpright, {-0.01f, 0.01f, 0.03f}, kZ, kFlatDisc},
        Case{"shrunk_hull_edge", shrunk_cube_hull, kUpright,
             btVector3(0.0295f, 0.0f, 0.0295f) + kEdgeXZ * btScalar(0.0005), kEdgeXZ, kEdge},
        Case{"shrunk_hull_corner", shrunk_cube_hull, kUpright,
             btVector3(0.0295f, 0.0295f, 0.0295f) + kCorner * btScalar(0.0005), kCorner, kEdge},
        Case{"point_cloud_face", cube_point_cloud, kUpright, {0, 0, -0.03f}, -kZ, kFlatDisc},
        Case{"point_cloud_edge", cube_point_cloud, kUpright, {0.03f, 0, 0.03f}, kEdgeXZ, kEdge},
        Case{"convex_triangle_mesh_face", cube_triangle_mesh, kUpright, {0.01f, 0.012f, 0.03f}, kZ, kFlatDisc},
        Case{"convex_triangle_mesh_edge", cube_triangle_mesh, kUpright, {0.03f, -0.005f, 0.03f}, kEdgeXZ, kEdge},
        Case{"hexagonal_prism_side", hexagonal_prism, kUpright,
             btVector3(btScalar(0.03 * 0.75), btScalar(0.03 * std::sqrt(3.0) / 4.0), 0.01f),
             btVector3(btScalar(std::sqrt(3.0) / 2.0), 0.5f, 0), kFlatDisc},
        Case{"hexagonal_prism_side_edge", hexagonal_prism, kUpright, {0.03f, 0, 0}, kX, kEdge},
        Case{"hexagonal_prism_end", hexagonal_prism, kUpright, {0.01f, 0.005f, 0.03f}, kZ, kFlatDisc},
        // A triangle mesh: inside a triangle flat with its normal; on the seam not read.
        Case{"mesh_triangle", square_mesh, kUpright, {0.01f, -0.01f, 0}, kZ, kFlatDisc},
        Case{"mesh_triangle_turned", square_mesh, kTurned, quatRotate(kTurned, btVector3(-0.012f, 0.008f, 0)), kTurnedZ,
             kFlatDisc},
        Case{"mesh_seam", square_mesh, kUpright, {0.005f, 0.005f, 0}, kZ, kUnread},
        Case{"scaled_mesh_triangle", scaled_square_mesh, kUpright, {0.035f, -0.02f, 0}, kZ, kFlatDisc},
        Case{"scaled_mesh_seam", scaled_square_mesh, kUpright, {-0.02f, -0.02f, 0}, kZ, kUnread}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace softfinger::plugin

namespace softfinger::plugin {
namespace {

// A hemicylinder (a capsule of R 10 mm, 20 mm long, along y, tilted by `tilt` about x so that its
// +y end dips) lying on the top face (at z = top) of a static object, at x = x and its middle at
// y = y, pressed with 5 N for 150 steps of 1 ms; its last report.
struct Line {
  double x, y, tilt;
};
PatchReport pressed_line_report(btCollisionShape& object_shape, const btQuaternion& orientation, double top,
                                const Line& line) {
  constexpr double R = 0.01, L = 0.02;
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  solver.attach(world);
  world.setGravity(btVector3(0, 0, 0));
  btDefaultMotionState object_state(btTransform(orientation, btVector3(0, 0, 0)));
  btRigidBody object(btRigidBody::btRigidBodyConstructionInfo(0, &object_state, &object_shape));
  world.addRigidBody(&object);
  btCapsuleShape tip_shape{btScalar(R), btScalar(L)};
  btVector3 inertia;
  tip_shape.calculateLocalInertia(btScalar(0.05), inertia);
  const btVector3 middle(btScalar(line.x), btScalar(line.y), btScalar(top + R + 0.5 * L * std::sin(line.tilt)));
  btDefaultMotionState tip_state(btTransform(btQuaternion(btVector3(1, 0, 0), btScalar(-line.tilt)), middle));
  btRigidBody tip(btRigidBody::btRigidBodyConstructionInfo(btScalar(0.05), &tip_state, &tip_shape, inertia));
  tip.setLinearFactor(btVector3(0, 0, 1));
  tip.setAngularFactor(btVector3(0, 0, 0));
  tip.setActivationState(DISABLE_DEACTIVATION);
  tip.setFriction(1);
  object.setFriction(1);
  world.addRigidBody(&tip);
  FingertipDescription hemicylinder;
  hemicylinder.shape = models::FingertipShape::hemicylinder;
  hemicylinder.axis = {0, 1, 0};
  solver.register_fingertip(tip, hemicylinder);
  PatchReport last;
  for (int i = 0; i < 150; ++i) {
    tip.applyCentralForce(btVector3(0, 0, -5));
    world.stepSimulation(btScalar(1e-3), 0, btScalar(1e-3));
    if (!solver.patch_reports().empty()) last = solver.patch_reports().front();
  }
  world.removeRigidBody(&tip);
  world.removeRigidBody(&object);
  return last;
}

// The part of the fingertip's line (x = x, y from y - L/2 to y + L/2) over a convex polygon given
// in order: the crossings of its sides with the line x = x, clipped to the fingertip.
struct Span {
  double from, to;
};
Span span_over_polygon(const std::vector<std::array<double, 2>>& corners, const Line& line) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const auto& p = corners[k];
    const auto& q = corners[(k + 1) % corners.size()];
    if ((p[0] - line.x) * (q[0] - line.x) > 0.0 || p[0] == q[0]) continue;
    const double y = p[1] + (q[1] - p[1]) * (line.x - p[0]) / (q[0] - p[0]);
    lo = std::min(lo, y), hi = std::max(hi, y);
  }
  return {std::max(lo, line.y - 0.01), std::min(hi, line.y + 0.01)};
}
Span span_over_disc(double radius, const Line& line) {
  const double half = std::sqrt(radius * radius - line.x * line.x);
  return {std::max(-half, line.y - 0.01), std::min(half, line.y + 0.01)};
}

void expect_line_over(const PatchReport& r, const Span& expected, const char* name) {
  ASSERT_GT(r.normal_force, 1.0) << name << ": no contact";
  EXPECT_EQ(r.object_surface, ObjectSurfaceReading::flat) << name;
  EXPECT_FALSE(r.outside_model) << name;
  EXPECT_TRUE(r.cut_by_edge) << name;
  EXPECT_NEAR(r.half_length, 0.5 * (expected.to - expected.from), 1e-6) << name;
  EXPECT_NEAR(double(r.centre.y()), 0.5 * (expected.from + expected.to), 2e-5) << name;
  std::printf("%s: l %.6f mm (geometry %.6f), centre %.6f mm (%.6f)\n", name, 1e3 * r.half_length,
              0.5e3 * (expected.to - expected.from), 1e3 * double(r.centre.y()), 0.5e3 * (expected.from + expected.to));
}

// A 40 mm cube as a btBoxShape (margin 0.5 mm, inside its extents), as a hull of its 8 corners
// with no margin, and as a hull of the corners moved in by a 0.5 mm margin: one surface.
struct Cubes {
  btBoxShape box{btVector3(0.02f, 0.02f, 0.02f)};
  btConvexHullShape hull, shrunk;
  Cubes() {
    box.setMargin(0.0005f);
    for (int i = 0; i < 8; ++i) {
      btVector3 corner;
      box.getVertex(i, corner);
      hull.addPoint(corner, false);
      shrunk.addPoint(corner * btScalar(0.0195 / 0.02), false);
    }
    hull.recalcLocalAabb();
    hull.setMargin(0);
    shrunk.setMargin(0);
    shrunk.recalcLocalAabb();
    shrunk.setMargin(0.0005f);
  }
};

// Overhanging the cube's edge by 5 mm: 15 mm of the 20 on the face, and the same patch on the
// box and on either hull.
TEST(LineOverAFace, OverhangingAHullsEdgeIsTheBoxs) {
  Cubes cubes;
  const Line line{0.003, 0.015, 0.0};
  const Span expected{0.005, 0.02};
  const PatchReport box = pressed_line_report(cubes.box, btQuaternion::getIdentity(), 0.02, line);
  expect_line_over(box, expected, "box");
  for (btCollisionShape* hull : {static_cast<btCollisionShape*>(&cubes.hull), static_cast<btCollisionShape*>(&cubes.shrunk)}) {
    const PatchReport r = pressed_line_report(*hull, btQuaternion::getIdentity(), 0.02, line);
    expect_line_over(r, expected, hull == &cubes.hull ? "hull" : "shrunk hull");
    // Measured: the same to float rounding.
    EXPECT_NEAR(r.half_length, box.half_length, 1e-9);
    EXPECT_NEAR(r.half_width / box.half_width, 1.0, 1e-5);
    EXPECT_GT(double(r.normal.dot(box.normal)), 1.0 - 1e-9);
  }
}

// Tilted by 3 degrees: Bullet's normal is then perpendicular to the capsule's axis, 3 degrees off
// the face; on the box and on the hull the patch's normal is the face's and the line the same.
TEST(LineOverAFace, TiltedOnAHullIsAsOnTheBox) {
  Cubes cubes;
  const Line line{0.0, 0.0, 3.0 * std::numbers::pi / 180.0};
  const PatchReport box = pressed_line_report(cubes.box, btQuaternion::getIdentity(), 0.02, line);
  ASSERT_GT(box.normal_force, 1.0);
  EXPECT_GT(double(box.normal.z()), 1.0 - 1e-9);
  for (btCollisionShape* hull : {static_cast<btCollisionShape*>(&cubes.hull), static_cast<btCollisionShape*>(&cubes.shrunk)}) {
    const PatchReport r = pressed_line_report(*hull, btQuaternion::getIdentity(), 0.02, line);
    ASSERT_GT(r.normal_force, 1.0);
    EXPECT_EQ(r.object_surface, ObjectSurfaceReading::flat);
    EXPECT_GT(double(r.normal.z()), 1.0 - 1e-9);
    std::printf("tilted 3 deg: l %.6f mm on the hull, %.6f on the box; centre %.6f, %.6f mm\n", 1e3 * r.half_length,
                1e3 * box.half_length, 1e3 * double(r.centre.y()), 1e3 * double(box.centre.y()));
    EXPECT_NEAR(r.half_length, box.half_length, 1e-7);
    EXPECT_NEAR(double(r.centre.y()), double(box.centre.y()), 1e-7);
    EXPECT_NEAR(r.half_width / box.half_width, 1.0, 1e-4);
  }
}

// A hexagonal prism along z (circumradius 10 mm, a corner at 100 degrees from x), the line at
// x = 2 mm across its top: cut by two slanted sides.
TEST(LineOverAFace, AcrossAHullsPolygonIsItsChord) {
  constexpr double rho = 0.01, h = 0.01, start = 100.0 * std::numbers::pi / 180.0;
  btConvexHullShape prism;
  std::vector<std::array<double, 2>> corners;
  for (int k = 0; k < 6; ++k) {
    const double angle = start + k * std::numbers::pi / 3.0;
    corners.push_back({rho * std::cos(angle), rho * std::sin(angle)});
    for (const double z : {-h, h}) prism.addPoint(btVector3(btScalar(corners.back()[0]), btScalar(corners.back()[1]), btScalar(z)), false);
  }
  prism.recalcLocalAabb();
  prism.setMargin(0);
  const Line line{0.002, 0.0, 0.0};
  expect_line_over(pressed_line_report(prism, btQuaternion::getIdentity(), h, line), span_over_polygon(corners, line),
                   "hexagon");
}

// A cylinder's cap (btCylinderShapeZ, radius 8 mm, its margin inside it) and a cone's base
// (radius 8 mm, 20 mm high, turned base up; Bullet grows it by its 0.5 mm margin): the chord at
// x = 3 mm, the fingertip's middle 2 mm along it.
TEST(LineOverAFace, AcrossACapOrABaseIsTheDiscsChord) {
  const Line line{0.003, 0.002, 0.0};
  btCylinderShapeZ cylinder(btVector3(0.008f, 0.008f, 0.01f));
  cylinder.setMargin(0.0005f);
  expect_line_over(pressed_line_report(cylinder, btQuaternion::getIdentity(), 0.01, line), span_over_disc(0.008, line),
                   "cylinder cap");
  btConeShapeZ cone(0.008f, 0.02f);
  cone.setMargin(0.0005f);
  expect_line_over(pressed_line_report(cone, btQuaternion(btVector3(1, 0, 0), btScalar(std::numbers::pi)), 0.0105, line),
                   span_over_disc(0.0085, line), "cone base");
}

}  // namespace
}  // namespace softfinger::plugin
