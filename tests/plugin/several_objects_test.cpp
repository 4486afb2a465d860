// One hemicylindrical fingertip across two boxes 2 mm apart (docs/model.md section 8, "Edges"):
// one patch per box, each with its own part of the length (from this scene's own geometry),
// centre and a, at the normal force the solver gives it. How two rigid contacts at one height
// share the load is not decided by the model: Bullet's sequential solve gives it all to the box
// whose row comes first (measured: 10 N and 0 N, the fingertip free to tilt or not), so a is
// checked where there is load, and the total is the press.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>


namespace softfinger::plugin {
namespace {

constexpr double kGap = 0.002;        // between the boxes, centred under the fingertip (m)
constexpr double kBoxWidth = 0.02;    // each box along the fingertip's axis y (m)
constexpr double kPress = 10.0;       // the fingertip pressed down (N)
constexpr double kDt = 1e-3;

// Two 20 x 20 x 20 mm boxes whose tops are at z = 0, at y = +-(gap + width) / 2; the left one
// static, the right one free to turn about z only.
// The fingertip: a capsule of R 10 mm, length 20 mm along y, on both, translating only.
struct TwoBoxes {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btBoxShape box_shape{btVector3(0.01f, 0.01f, 0.01f)};
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btDefaultMotionState states[3];
  std::unique_ptr<btRigidBody> fixed_box, free_box, tip;
  FingertipDescription description;

  TwoBoxes() {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
    box_shape.setMargin(0.0005f);
    const btScalar y = btScalar(0.5 * (kGap + kBoxWidth));
    states[0].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, -y, -0.01f)));
    fixed_box = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, &states[0], &box_shape));
    btVector3 inertia;
    box_shape.calculateLocalInertia(0.05f, inertia);
    states[1].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, y, -0.01f)));
    free_box =
        std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[1], &box_shape, inertia));
    free_box->setLinearFactor(btVector3(0, 0, 0));
    free_box->setAngularFactor(btVector3(0, 0, 1));
    free_box->setActivationState(DISABLE_DEACTIVATION);
    tip_shape.calculateLocalInertia(0.05f, inertia);
    states[2].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.01f)));
    tip = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[2], &tip_shape, inertia));
    tip->setLinearFactor(btVector3(0, 0, 1));
    tip->setAngularFactor(btVector3(0, 0, 0));
    tip->setActivationState(DISABLE_DEACTIVATION);
    for (btRigidBody* b : {fixed_box.get(), free_box.get(), tip.get()}) {
      b->setFriction(1);
      world.addRigidBody(b);
    }
    description.shape = models::FingertipShape::hemicylinder;
    description.axis = {0, 1, 0};
    solver.register_fingertip(*tip, description);
  }
  ~TwoBoxes() {
    for (btRigidBody* b : {tip.get(), free_box.get(), fixed_box.get()}) world.removeRigidBody(b);
  }
  void step(double torque_on_free_box) {
    tip->applyCentralForce(btVector3(0, 0, btScalar(-kPress)));
    free_box->applyTorque(btVector3(0, 0, btScalar(torque_on_free_box)));
    world.stepSimulation(btScalar(kDt), 0, btScalar(kDt));
  }
  const PatchReport* report_on(const btRigidBody& box) const {
    for (const PatchReport& r : solver.patch_reports())
      if (r.object == &box) return &r;
    return nullptr;
  }
};

// Each box holds the fingertip over (width - gap) / 2 of its 20 mm: 9 mm, centred 5.5 mm off
// the fingertip's middle.
constexpr double kLengthOnEachBox = 0.5 * (0.02 - kGap);
constexpr double kCentreOffset = 0.5 * kGap + 0.5 * kLengthOnEachBox;

double half_width_over(const FingertipDescription& d, double normal_force, double length) {
  const double nu = d.contact_size.poisson;
  return std::sqrt(4.0 * normal_force * d.radius / (std::numbers::pi * length * d.contact_size.modulus / (1.0 - nu * nu)));
}

TEST(SeveralObjects, EachBoxGetsItsOwnPatchOverItsOwnPart) {
  TwoBoxes scene;
  for (int i = 0; i < 300; ++i) scene.step(0.0);
  ASSERT_EQ(scene.solver.patch_reports().size(), 2u);
  double total = 0.0;
  for (const btRigidBody* box : {scene.fixed_box.get(), scene.free_box.get()}) {
    const PatchReport* r = scene.report_on(*box);
    ASSERT_NE(r, nullptr);
    const double side = box == scene.fixed_box.get() ? -1.0 : 1.0;
    EXPECT_TRUE(r->cut_by_edge);
    EXPECT_NEAR(r->half_length, 0.5 * kLengthOnEachBox, 1e-6);
    EXPECT_NEAR(double(r->centre.y()), side * kCentreOffset, 2e-5);
    if (r->normal_force > 0.0) {
      EXPECT_NEAR(r->half_width / half_width_over(scene.description, r->normal_force, kLengthOnEachBox), 1.0, 1e-6);
    }
    total += r->normal_force;
  }
  EXPECT_NEAR(total, kPress, 1e-3 * kPress);
}

}  // namespace
}  // namespace softfinger::plugin
