// What the solver reads of the object's surface under a patch (docs/model.md section 8, "In the
// solver"): a hemispherical fingertip pressed onto static objects of each of Bullet's shapes, at
// places whose surface is known from the scene's own geometry, and the patch's shape that follows.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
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

class ObjectSurface : public ::testing::TestWithParam<Case> {};

TEST_P(ObjectSurface, IsReadFromTheShapeWhereTheFingertipTouchesIt) {
  const Case& c = GetParam();
  const PatchReport r = pressed_report(c);
  ASSERT_GT(r.normal_force, 1.0) << "no contact";
  EXPECT_EQ(r.object_surface, c.expected.reading);
  EXPECT_EQ(r.shape, c.expected.shape);
  EXPECT_EQ(r.outside_model, c.expected.outside_model);
  // A curved surface's own normal is the patch's (Bullet's may be tilted on a cylinder).
  if (c.expected.reading == ObjectSurfaceReading::curved) {
    EXPECT_GT(double(r.normal.dot(c.normal)), 1.0 - 1e-6);
  }
}

const Expected kCurvedDisc{ObjectSurfaceReading::curved, PatchShape::disc, false};
const Expected kCurvedEllipse{ObjectSurfaceReading::curved, PatchShape::ellipse, false};
const Expected kFlatDisc{ObjectSurfaceReading::flat, PatchShape::disc, false};
const Expected kEdge{ObjectSurfaceReading::edge, PatchShape::disc, true};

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
        Case{"compound_sphere_child", box_and_sphere, kUpright, {0.12, 0, 0}, kX, kCurvedDisc}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace softfinger::plugin
