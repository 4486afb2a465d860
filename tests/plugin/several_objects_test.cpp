// One hemicylindrical fingertip across two boxes 2 mm apart (docs/model.md section 8, "Edges"):
// one patch per box, each with its own part of the length (from this scene's own geometry),
// centre and a, at the normal force the solver gives it. How two rigid contacts at one height
// share the load is not decided by the model: Bullet's sequential solve gives it all to the box
// whose row comes first (measured: 10 N and 0 N, the fingertip free to tilt or not), so a is
// checked where there is load, and the total is the press.
//
// The spin test makes the split determinate: the fingertip is held fixed and each box is pushed
// onto it by a force of its own, which is then its patch's normal force. One box is twisted about
// the normal until it spins; the prediction is the rectangle over that box's 9 mm (l = 4.5 mm),
// a from section 3's Hertz line contact over 9 mm at the push, and lambda(k, l / a) by
// integration (models/), not the solver's table or its clipping.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "softfinger/models/limit_surface.hpp"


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

// ---- Spinning one of the two boxes ----------------------------------------------------------

constexpr double kPush = 5.0;  // each box pushed up onto the fingertip (N)

// The same fingertip and boxes, the fingertip held fixed (linear and angular factors 0), each box
// free to translate and to turn about the normal z only, pushed up by kPush of its own; gravity
// off. boxes[0] is added to the world first, at y < 0.
struct PushedBoxes {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btBoxShape box_shape{btVector3(0.01f, 0.01f, 0.01f)};
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btDefaultMotionState states[3];
  std::unique_ptr<btRigidBody> boxes[2], tip;
  FingertipDescription description;

  PushedBoxes() {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
    box_shape.setMargin(0.0005f);
    const btScalar y = btScalar(0.5 * (kGap + kBoxWidth));
    btVector3 inertia;
    box_shape.calculateLocalInertia(0.05f, inertia);
    for (int i = 0; i < 2; ++i) {
      states[i].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, i == 0 ? -y : y, -0.01f)));
      boxes[i] = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[i], &box_shape, inertia));
      boxes[i]->setAngularFactor(btVector3(0, 0, 1));
    }
    tip_shape.calculateLocalInertia(0.05f, inertia);
    states[2].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.01f)));
    tip = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[2], &tip_shape, inertia));
    tip->setLinearFactor(btVector3(0, 0, 0));
    tip->setAngularFactor(btVector3(0, 0, 0));
    for (btRigidBody* b : {boxes[0].get(), boxes[1].get(), tip.get()}) {
      b->setFriction(1);
      b->setActivationState(DISABLE_DEACTIVATION);
      world.addRigidBody(b);
    }
    description.shape = models::FingertipShape::hemicylinder;
    description.axis = {0, 1, 0};
    solver.register_fingertip(*tip, description);
  }
  ~PushedBoxes() {
    for (btRigidBody* b : {tip.get(), boxes[1].get(), boxes[0].get()}) world.removeRigidBody(b);
  }
  // torques[i]: on boxes[i] about z (N m).
  void step(const double (&torques)[2]) {
    for (int i = 0; i < 2; ++i) {
      boxes[i]->applyCentralForce(btVector3(0, 0, btScalar(kPush)));
      boxes[i]->applyTorque(btVector3(0, 0, btScalar(torques[i])));
    }
    world.stepSimulation(btScalar(kDt), 0, btScalar(kDt));
  }
  const PatchReport* report_on(const btRigidBody& box) const {
    for (const PatchReport& r : solver.patch_reports())
      if (r.object == &box) return &r;
    return nullptr;
  }
  // The box's spin about the normal relative to the fingertip (rad/s).
  double spin(int box) const { return double(boxes[box]->getAngularVelocity().z() - tip->getAngularVelocity().z()); }
};

// The prediction, from this file's constants and the description's own values: the rectangle of
// l = 4.5 mm, a = sqrt(4 N R / (pi L_c E*)) with L_c = 9 mm at N = kPush, lambda(k, l / a) by
// integration, m_z,max = lambda a mu N.
double predicted_spin_onset(const FingertipDescription& d) {
  const double a = half_width_over(d, kPush, kLengthOnEachBox);
  return models::rectangle_pitch(d.k, 0.5 * kLengthOnEachBox / a) * a * d.mu * kPush;
}

// The spun box is boxes[GetParam()], added to the world first (0) or second (1), which orders
// their manifolds and so their rows in Bullet's solve.
class SpinOneOfTwoBoxes : public ::testing::TestWithParam<int> {};

TEST_P(SpinOneOfTwoBoxes, SpinsAtItsOwnPatchsTorqueWhileTheOtherHolds) {
  PushedBoxes scene;
  const int spun = GetParam(), held = 1 - spun;
  const double predicted = predicted_spin_onset(scene.description);
  // The held box carries a steady torque of 0.8 of its own capacity the other way, so that it is
  // held by its own patch, not merely left alone.
  double torques[2] = {0.0, 0.0};
  torques[held] = -0.8 * predicted;
  for (int i = 0; i < 500; ++i) scene.step(torques);

  // Both patches, before any twist of the spun box: each over its own 9 mm, centred 5.5 mm off
  // the middle on its own side, carrying its own push, with a at that load. Measured (either box
  // spun): N within 7e-8 of the push, l within 9e-10 m, the centre within 9e-10 m along x and y
  // and 4e-8 m along z, a within 1.3e-7 of the closed form: float rounding; bounded at a few times.
  ASSERT_EQ(scene.solver.patch_reports().size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const PatchReport* r = scene.report_on(*scene.boxes[i]);
    ASSERT_NE(r, nullptr);
    const double side = i == 0 ? -1.0 : 1.0;
    EXPECT_EQ(r->shape, models::PatchShape::rectangle);
    EXPECT_TRUE(r->cut_by_edge);
    EXPECT_FALSE(r->outside_model);
    EXPECT_NEAR(r->half_length, 0.5 * kLengthOnEachBox, 5e-9);
    EXPECT_NEAR(double(r->centre.x()), 0.0, 5e-9);
    EXPECT_NEAR(double(r->centre.y()), side * kCentreOffset, 5e-9);
    EXPECT_NEAR(double(r->centre.z()), 0.0, 2e-7);
    EXPECT_NEAR(r->normal_force / kPush, 1.0, 5e-7);
    EXPECT_NEAR(r->half_width / half_width_over(scene.description, r->normal_force, kLengthOnEachBox), 1.0, 5e-7);
    EXPECT_NEAR(r->half_width / half_width_over(scene.description, kPush, kLengthOnEachBox), 1.0, 5e-7);
    std::printf("box %d: N / push - 1 %.3g, l - 4.5 mm %.3g m, centre - (0, %+.1f mm, 0) (%.3g, %.3g, %.3g) m, "
                "a / closed form at N - 1 %.3g, at the push %.3g\n",
                i, r->normal_force / kPush - 1.0, r->half_length - 0.5 * kLengthOnEachBox, 1e3 * side * kCentreOffset,
                double(r->centre.x()), double(r->centre.y()) - side * kCentreOffset, double(r->centre.z()),
                r->half_width / half_width_over(scene.description, r->normal_force, kLengthOnEachBox) - 1.0,
                r->half_width / half_width_over(scene.description, kPush, kLengthOnEachBox) - 1.0);
  }

  // The twist: ramped from 0 at kRate until the spun box spins relative to the fingertip. The
  // detection lag: past the limit the excess torque r t spins the box (I about z) up to the
  // threshold w after t = sqrt(2 I w / r), a lag of sqrt(2 I w r) = 3.2e-6 N m, 0.03 % here.
  constexpr double kRate = 1.5e-3;        // N m/s
  constexpr double kSpinThreshold = 1e-3;  // rad/s
  double onset = -1.0, held_spin = 0.0;
  for (long i = 1; i <= long(2.0 * predicted / kRate / kDt) && onset < 0.0; ++i) {
    torques[spun] = kRate * kDt * double(i);
    scene.step(torques);
    held_spin = std::max(held_spin, std::abs(scene.spin(held)));
    if (std::abs(scene.spin(spun)) > kSpinThreshold) onset = torques[spun];
  }
  ASSERT_GT(onset, 0.0) << "no spin up to twice the prediction";
  // The spun box spinning on at its onset torque, the other still held.
  for (int i = 0; i < 200; ++i) {
    scene.step(torques);
    held_spin = std::max(held_spin, std::abs(scene.spin(held)));
  }
  EXPECT_GT(std::abs(scene.spin(spun)), kSpinThreshold);
  const PatchReport* holding = scene.report_on(*scene.boxes[held]);
  ASSERT_NE(holding, nullptr);
  std::printf("spun box %d: onset %.7g N m, predicted %.7g N m (%+.4f %%); held box's largest spin %.3g rad/s, "
              "its patch's moment / its torque - 1 %.3g\n",
              spun, onset, predicted, 100.0 * (onset / predicted - 1.0), held_spin,
              holding->friction_moment / -torques[held] - 1.0);
  // Measured: +0.038 % with either box spun (+0.020 % at a quarter of the rate, +0.052 % at four
  // times it: the detection lag); about four times that.
  EXPECT_NEAR(onset / predicted, 1.0, 1.5e-3);
  // Measured: 0 (the fingertip is fixed, and the held box's own patch holds its torque: the
  // moment it applies to the box is that torque's opposite within 7e-8).
  EXPECT_LT(held_spin, 0.1 * kSpinThreshold);
  EXPECT_NEAR(holding->friction_moment / -torques[held], 1.0, 5e-7);
}

INSTANTIATE_TEST_SUITE_P(SeveralObjects, SpinOneOfTwoBoxes, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == 0 ? "FirstAddedSpun" : "SecondAddedSpun");
                         });

}  // namespace
}  // namespace softfinger::plugin
