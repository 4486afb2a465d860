// Several separate regions of one object under one fingertip (docs/model.md section 8, "Several
// regions"): the two boxes 2 mm apart of several_objects_test.cpp made the two children of ONE
// btCompoundShape. Each child's region is a patch of its own, with its own part of the length
// (from this scene's own geometry), centre and a; children whose footprints touch are one patch.
//
// The spin test is determinate: the fingertip is held fixed, and the compound, free to move but
// for its roll about the fingertip's axis, is pushed onto it at its centre of mass, which lies
// midway between the regions: its tilt along the axis balances, so that each region carries half
// the push. The compound is then twisted about the normal until it spins. It spins about its
// centre (the regions' friction forces cancel by symmetry), so each region slides at its centre
// with the spin w and the speed d w across the axis (d = 5.5 mm its centre's distance from the
// middle); on the ellipse limit surface (docs/model.md section 5) the largest torque it resists
// is then sqrt((mu N d)^2 + (lambda a mu N)^2), its support in that twist's direction, and the
// compound spins above the sum of the two. The prediction takes a from section 3's Hertz line
// contact over each region's 9 mm at N = half the push and lambda(k, l / a) by integration
// (models/), not the solver's table or its clipping.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

// Bullet's GImpact headers trip clang's -Wdeprecated-copy (a copy constructor of their own, the
// assignment implicit), in their code, not this file's.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wdeprecated-copy-with-user-provided-copy"
#endif
#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <BulletCollision/Gimpact/btGImpactShape.h>
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

#include "softfinger/models/limit_surface.hpp"

namespace softfinger::plugin {
namespace {

constexpr double kBoxWidth = 0.02;  // each child along the fingertip's axis y (m)
constexpr double kDt = 1e-3;

// A compound of two 20 x 20 x 20 mm boxes whose tops are at z = 0, at y = +-(gap + width) / 2
// about its origin, which is at z = 0 too: its centre of mass lies in the contact plane, so that
// the friction forces there do not tilt it (its tilt is the normal forces' alone); a capsule fingertip of R 10 mm, length 20 mm along y,
// centred above the gap.
struct CompoundScene {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btBoxShape box_shape{btVector3(0.01f, 0.01f, 0.01f)};
  btCompoundShape compound_shape;
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btSphereShape ball_shape{0.01f};
  btDefaultMotionState states[2];
  std::unique_ptr<btRigidBody> object, tip;
  FingertipDescription description;

  // mass 0: a static compound. hemisphere: a sphere fingertip instead of the capsule.
  CompoundScene(double gap, double mass, bool hemisphere = false) {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
    box_shape.setMargin(0.0005f);
    const btScalar y = btScalar(0.5 * (gap + kBoxWidth));
    compound_shape.addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0, -y, -0.01f)), &box_shape);
    compound_shape.addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0, y, -0.01f)), &box_shape);
    btVector3 inertia(0, 0, 0);
    if (mass > 0.0) compound_shape.calculateLocalInertia(btScalar(mass), inertia);
    states[0].setWorldTransform(btTransform::getIdentity());
    object = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(btScalar(mass), &states[0], &compound_shape, inertia));
    btCollisionShape* shape = hemisphere ? static_cast<btCollisionShape*>(&ball_shape) : &tip_shape;
    shape->calculateLocalInertia(0.05f, inertia);
    states[1].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.01f)));
    tip = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[1], shape, inertia));
    tip->setAngularFactor(btVector3(0, 0, 0));
    for (btRigidBody* b : {object.get(), tip.get()}) {
      b->setFriction(1);
      b->setActivationState(DISABLE_DEACTIVATION);
      world.addRigidBody(b);
    }
    description.shape = hemisphere ? models::FingertipShape::hemisphere : models::FingertipShape::hemicylinder;
    description.axis = {0, 1, 0};
    solver.register_fingertip(*tip, description);
  }
  ~CompoundScene() {
    for (btRigidBody* b : {tip.get(), object.get()}) world.removeRigidBody(b);
  }
  void step() { world.stepSimulation(btScalar(kDt), 0, btScalar(kDt)); }
  // The patch whose centre lies on the side of y's sign.
  const PatchReport* report_on(double side) const {
    for (const PatchReport& r : solver.patch_reports())
      if (double(r.centre.y()) * side > 0.0) return &r;
    return nullptr;
  }
};

double half_width_over(const FingertipDescription& d, double normal_force, double length) {
  const double nu = d.contact_size.poisson;
  return std::sqrt(4.0 * normal_force * d.radius / (std::numbers::pi * length * d.contact_size.modulus / (1.0 - nu * nu)));
}

constexpr double kGap = 0.002;
// Each child holds the fingertip over (width - gap) / 2 of its 20 mm: 9 mm, centred 5.5 mm off
// the fingertip's middle.
constexpr double kLengthOnEachChild = 0.5 * (0.02 - kGap);
constexpr double kCentreOffset = 0.5 * kGap + 0.5 * kLengthOnEachChild;

// The static compound, the fingertip pressed down (translating only), as several_objects_test's
// first scene: how two rigid contacts at one height share the load is Bullet's, so a is checked
// where there is load and the total is the press.
TEST(SeveralRegions, EachChildOfOneCompoundGetsItsOwnPatchOverItsOwnPart) {
  constexpr double kPress = 10.0;
  CompoundScene scene(kGap, 0.0);
  scene.tip->setLinearFactor(btVector3(0, 0, 1));
  for (int i = 0; i < 300; ++i) {
    scene.tip->applyCentralForce(btVector3(0, 0, btScalar(-kPress)));
    scene.step();
  }
  ASSERT_EQ(scene.solver.patch_reports().size(), 2u);
  double total = 0.0;
  for (double side : {-1.0, 1.0}) {
    const PatchReport* r = scene.report_on(side);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->object, scene.object.get());
    EXPECT_EQ(r->shape, models::PatchShape::rectangle);
    EXPECT_TRUE(r->cut_by_edge);
    EXPECT_NEAR(r->half_length, 0.5 * kLengthOnEachChild, 1e-6);
    EXPECT_NEAR(double(r->centre.y()), side * kCentreOffset, 2e-5);
    if (r->normal_force > 0.0) {
      EXPECT_NEAR(r->half_width / half_width_over(scene.description, r->normal_force, kLengthOnEachChild), 1.0, 1e-6);
    }
    std::printf("side %+.0f: N %.6f N, l - 4.5 mm %.3g m, centre y - %+.1f mm %.3g m, a / closed form - 1 %.3g\n",
                side, r->normal_force, r->half_length - 0.5 * kLengthOnEachChild, 1e3 * side * kCentreOffset,
                double(r->centre.y()) - side * kCentreOffset,
                r->normal_force > 0.0
                    ? r->half_width / half_width_over(scene.description, r->normal_force, kLengthOnEachChild) - 1.0
                    : 0.0);
    total += r->normal_force;
  }
  EXPECT_NEAR(total, kPress, 1e-3 * kPress);
}

// Two children side by side with no gap: their footprints touch, so they are one patch over the
// fingertip's whole length, not cut (the line lies over the union of the two faces).
TEST(SeveralRegions, TouchingChildrenAreOnePatch) {
  constexpr double kPress = 10.0;
  CompoundScene scene(0.0, 0.0);
  scene.tip->setLinearFactor(btVector3(0, 0, 1));
  for (int i = 0; i < 300; ++i) {
    scene.tip->applyCentralForce(btVector3(0, 0, btScalar(-kPress)));
    scene.step();
  }
  ASSERT_EQ(scene.solver.patch_reports().size(), 1u);
  const PatchReport& r = scene.solver.patch_reports()[0];
  EXPECT_FALSE(r.cut_by_edge);
  EXPECT_NEAR(r.half_length, 0.5 * scene.description.length, 1e-6);
  EXPECT_NEAR(double(r.centre.y()), 0.0, 2e-5);
  EXPECT_NEAR(r.normal_force / kPress, 1.0, 1e-3);
  EXPECT_NEAR(r.half_width / half_width_over(scene.description, r.normal_force, scene.description.length), 1.0, 1e-6);
}

// A hemisphere on the seam of two touching children: one disc (its footprints, discs of a about
// each child's point, overlap). Its two points lie on the children's rounded edges (their
// margins), with normals tilted either way along y: the rows' normal forces add up to 1.0011 of
// the press (measured).
TEST(SeveralRegions, HemisphereOnTheSeamOfTouchingChildrenIsOnePatch) {
  constexpr double kPress = 5.0;
  CompoundScene scene(0.0, 0.0, true);
  scene.tip->setLinearFactor(btVector3(0, 0, 1));
  for (int i = 0; i < 1000; ++i) {
    scene.tip->applyCentralForce(btVector3(0, 0, btScalar(-kPress)));
    scene.step();
  }
  ASSERT_EQ(scene.solver.patch_reports().size(), 1u);
  const PatchReport& r = scene.solver.patch_reports()[0];
  std::printf("points %d, N / press - 1 %.3g, centre y %.3g m\n", r.point_count, r.normal_force / kPress - 1.0,
              double(r.centre.y()));
  EXPECT_EQ(r.shape, models::PatchShape::disc);
  EXPECT_NEAR(r.normal_force / kPress, 1.0, 3e-3);
}

// ---- Spinning the compound ------------------------------------------------------------------

constexpr double kPush = 10.0;  // the compound pushed up onto the fingertip at its centre of mass (N)

// The prediction from this file's constants: each region l = 4.5 mm, N = kPush / 2,
// a = sqrt(4 N R / (pi L_c E*)) over L_c = 9 mm, lambda(k, l / a) by integration; the compound
// spins above the sum of the regions' supports sqrt((mu N d)^2 + (lambda a mu N)^2).
struct Prediction {
  double normal_force, half_width, moment_limit, onset;
};
Prediction predicted(const FingertipDescription& d) {
  Prediction p;
  p.normal_force = 0.5 * kPush;
  p.half_width = half_width_over(d, p.normal_force, kLengthOnEachChild);
  p.moment_limit = models::rectangle_pitch(d.k, 0.5 * kLengthOnEachChild / p.half_width) * p.half_width * d.mu *
                   p.normal_force;
  p.onset = 2.0 * std::hypot(d.mu * p.normal_force * kCentreOffset, p.moment_limit);
  return p;
}


// The determinate scene: the regions before the twist, then the onset. The centres' offsets
// from the scene's geometry across the fingertip's axis (x) and along the normal (z) are bounded
// by `across` and `up` (m).
void spin_two_regions(CompoundScene& scene, double across, double up) {
  // The fingertip held by a fixed joint to a static body, as a gripper's is held by its finger:
  // with the joint coupling its level line's normal force acts at each patch's centre, so the
  // compound's tilt along the axis sets each region's share of the push: half.
  btDefaultMotionState palm_state(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.05f)));
  btSphereShape palm_shape(0.005f);
  btRigidBody palm(btRigidBody::btRigidBodyConstructionInfo(0, &palm_state, &palm_shape));
  scene.world.addRigidBody(&palm, 0, 0);
  btFixedConstraint joint(palm, *scene.tip, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.04f)),
                          btTransform::getIdentity());
  scene.world.addConstraint(&joint, true);
  // Free but for the roll about the fingertip's axis, which a line contact does not hold.
  scene.object->setAngularFactor(btVector3(1, 0, 1));
  const Prediction p = predicted(scene.description);
  const auto step = [&](double torque) {
    scene.object->applyCentralForce(btVector3(0, 0, btScalar(kPush)));
    scene.object->applyTorque(btVector3(0, 0, btScalar(torque)));
    scene.step();
  };
  for (int i = 0; i < 500; ++i) step(0.0);

  // Both patches before the twist: each over its own 9 mm, centred 5.5 mm off the middle on its
  // own side, carrying half the push, with a and the moment limit at that load.
  ASSERT_EQ(scene.solver.patch_reports().size(), 2u);
  for (double side : {-1.0, 1.0}) {
    const PatchReport* r = scene.report_on(side);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->object, scene.object.get());
    EXPECT_EQ(r->regions, 2);
    EXPECT_EQ(r->shape, models::PatchShape::rectangle);
    EXPECT_TRUE(r->cut_by_edge);
    EXPECT_FALSE(r->outside_model);
    const double closed_a = half_width_over(scene.description, r->normal_force, kLengthOnEachChild);
    const double closed_limit = models::rectangle_pitch(scene.description.k, r->half_length / closed_a) * closed_a *
                                scene.description.mu * r->normal_force;
    std::printf("side %+.0f: N / (push / 2) - 1 %.3g, l - 4.5 mm %.3g m, centre - (0, %+.1f mm, 0) (%.3g, %.3g, %.3g) "
                "m, a / closed form at N - 1 %.3g, moment limit / closed form - 1 %.3g\n",
                side, r->normal_force / p.normal_force - 1.0, r->half_length - 0.5 * kLengthOnEachChild,
                1e3 * side * kCentreOffset, double(r->centre.x()), double(r->centre.y()) - side * kCentreOffset,
                double(r->centre.z()), r->half_width / closed_a - 1.0, r->moment_limit / closed_limit - 1.0);
    // Measured: N within 8.2e-7 of half the push, l within 1.1e-9 m, the centre within 1.5e-9 m,
    // a within 1.2e-7 of the closed form at the solver's N and the moment limit within 2.7e-8:
    // float rounding; bounded at a few times.
    EXPECT_NEAR(r->half_length, 0.5 * kLengthOnEachChild, 5e-9);
    EXPECT_NEAR(double(r->centre.x()), 0.0, across);
    EXPECT_NEAR(double(r->centre.y()), side * kCentreOffset, 5e-9);
    EXPECT_NEAR(double(r->centre.z()), 0.0, up);
    EXPECT_NEAR(r->normal_force / p.normal_force, 1.0, 3e-6);
    EXPECT_NEAR(r->half_width / closed_a, 1.0, 5e-7);
    EXPECT_NEAR(r->moment_limit / closed_limit, 1.0, 1e-7);
  }

  // The twist, ramped from 0 until the object spins relative to the fingertip.
  constexpr double kRate = 1.5e-2;         // N m/s
  constexpr double kSpinThreshold = 1e-3;  // rad/s
  double onset = -1.0;
  for (long i = 1; i <= long(2.0 * p.onset / kRate / kDt) && onset < 0.0; ++i) {
    const double torque = kRate * kDt * double(i);
    step(torque);
    if (std::abs(double(scene.object->getAngularVelocity().z())) > kSpinThreshold) onset = torque;
  }
  scene.world.removeConstraint(&joint);
  scene.world.removeRigidBody(&palm);
  ASSERT_GT(onset, 0.0) << "no spin up to twice the prediction";
  std::printf("onset %.7g N m, predicted %.7g N m (%+.4f %%; the regions' moment limits alone %.5g N m)\n", onset,
              p.onset, 100.0 * (onset / p.onset - 1.0), 2.0 * p.moment_limit);
  // Measured: -0.18 % (-0.24 % to -0.06 % as the regions' common share is refined in 1 to 6
  // rounds instead of 3: solve_grasp). Bounded at 0.3 %, under twice that, so that an error of
  // 0.5 % either way fails. The even share alone, which loads the regions' spin and leaves out
  // their couple, slipped at 0.654 of the prediction.
  EXPECT_NEAR(onset / p.onset, 1.0, 3e-3);
}

TEST(SeveralRegions, CompoundSpinsAtItsTwoRegionsTorque) {
  CompoundScene scene(kGap, 0.05);
  spin_two_regions(scene, 5e-9, 5e-9);
}

// ---- One concave triangle mesh ----------------------------------------------------------------

// The two boxes as one triangle mesh (12 triangles each, tops at z = 0): Bullet reports all its
// points under the fingertip in one manifold (four points: each region's two ends for a
// btBvhTriangleMeshShape, its outer end and its middle for GImpact), and the solver splits them
// where the line does not lie over the mesh between them. How the load is shared is Bullet's, as
// on the static compound. A movable GImpact object free to tilt did not settle under the fixed
// fingertip (with or without the joint: its manifold's points alternate between sets and it
// rocks about the fingertip's cross axis at up to 0.5 rad/s), so the determinate spin is the
// compound's only.
void add_box(btTriangleMesh& mesh, const btVector3& lo, const btVector3& hi) {
  btVector3 c[8];
  for (int i = 0; i < 8; ++i)
    c[i] = btVector3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : faces) {
    mesh.addTriangle(c[q[0]], c[q[1]], c[q[2]]);
    mesh.addTriangle(c[q[0]], c[q[2]], c[q[3]]);
  }
}

struct MeshScene {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btTriangleMesh mesh;
  std::unique_ptr<btCollisionShape> shape;
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btDefaultMotionState states[2];
  std::unique_ptr<btRigidBody> object, tip;
  FingertipDescription description;

  // gimpact: a movable btGImpactMeshShape of the given mass, else a static btBvhTriangleMeshShape.
  MeshScene(bool gimpact, double mass) {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
    const btScalar y0 = btScalar(0.5 * kGap), y1 = btScalar(0.5 * kGap + kBoxWidth);
    add_box(mesh, btVector3(-0.01f, -y1, -0.02f), btVector3(0.01f, -y0, 0));
    add_box(mesh, btVector3(-0.01f, y0, -0.02f), btVector3(0.01f, y1, 0));
    btVector3 inertia(0, 0, 0);
    if (gimpact) {
      btGImpactCollisionAlgorithm::registerAlgorithm(&dispatcher);
      auto g = std::make_unique<btGImpactMeshShape>(&mesh);
      g->setMargin(0.0005f);
      g->updateBound();
      g->calculateLocalInertia(btScalar(mass), inertia);
      shape = std::move(g);
    } else {
      auto b = std::make_unique<btBvhTriangleMeshShape>(&mesh, true);
      b->setMargin(0.0005f);
      shape = std::move(b);
      mass = 0.0;
    }
    states[0].setWorldTransform(btTransform::getIdentity());
    object = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(btScalar(mass), &states[0], shape.get(), inertia));
    tip_shape.calculateLocalInertia(0.05f, inertia);
    states[1].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.01f)));
    tip = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[1], &tip_shape, inertia));
    tip->setAngularFactor(btVector3(0, 0, 0));
    for (btRigidBody* b : {object.get(), tip.get()}) {
      b->setFriction(1);
      b->setActivationState(DISABLE_DEACTIVATION);
      world.addRigidBody(b);
    }
    description.shape = models::FingertipShape::hemicylinder;
    description.axis = {0, 1, 0};
    solver.register_fingertip(*tip, description);
  }
  ~MeshScene() {
    for (btRigidBody* b : {tip.get(), object.get()}) world.removeRigidBody(b);
  }
  const PatchReport* report_on(double side) const {
    for (const PatchReport& r : solver.patch_reports())
      if (double(r.centre.y()) * side > 0.0) return &r;
    return nullptr;
  }
  void step() { world.stepSimulation(btScalar(kDt), 0, btScalar(kDt)); }
};

class ConcaveMesh : public ::testing::TestWithParam<bool> {};

TEST_P(ConcaveMesh, EachPartUnderTheFingertipGetsItsOwnPatch) {
  constexpr double kPress = 10.0;
  MeshScene scene(GetParam(), 0.05);
  scene.tip->setLinearFactor(btVector3(0, 0, 1));
  if (GetParam()) scene.object->setLinearFactor(btVector3(0, 0, 0)), scene.object->setAngularFactor(btVector3(0, 0, 0));
  for (int i = 0; i < 300; ++i) {
    scene.tip->applyCentralForce(btVector3(0, 0, btScalar(-kPress)));
    scene.world.stepSimulation(btScalar(kDt), 0, btScalar(kDt));
  }
  ASSERT_EQ(scene.solver.patch_reports().size(), 2u);
  double total = 0.0;
  for (double side : {-1.0, 1.0}) {
    const PatchReport* r = scene.report_on(side);
    ASSERT_NE(r, nullptr);
    std::printf("side %+.0f: %d points, N %.6f N, l - 4.5 mm %.3g m, centre - (0, %+.1f mm, 0) (%.3g, %.3g, %.3g) m, "
                "regions %d\n",
                side, r->point_count, r->normal_force, r->half_length - 0.5 * kLengthOnEachChild, 1e3 * side * kCentreOffset,
                double(r->centre.x()), double(r->centre.y()) - side * kCentreOffset, double(r->centre.z()), r->regions);
    EXPECT_EQ(r->regions, 2);
    EXPECT_EQ(r->shape, models::PatchShape::rectangle);
    EXPECT_TRUE(r->cut_by_edge);
    // Measured: l and the centre along the axis within 5e-10 m of the geometry (the parts of the
    // line over the mesh's faces, read from its triangles). Across the axis the centre is placed
    // under the fingertip's axis (Bullet's point at each region's outer end lies 0.48 mm off it,
    // on the capsule's rounded end), and along the normal at the mesh's margin (0.5 mm); not
    // checked.
    EXPECT_NEAR(r->half_length, 0.5 * kLengthOnEachChild, 2e-9);
    EXPECT_NEAR(double(r->centre.y()), side * kCentreOffset, 2e-9);
    total += r->normal_force;
  }
  EXPECT_NEAR(total, kPress, 1e-3 * kPress);
}

INSTANTIATE_TEST_SUITE_P(SeveralRegions, ConcaveMesh, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "GImpact" : "BvhTriangleMesh");
                         });


}  // namespace
}  // namespace softfinger::plugin
