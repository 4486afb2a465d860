// The multibody solver in small Featherstone worlds of its own: a fingertip that is a multibody's
// base, or the last link of a jointed chain, pressed on a static ground; an object that is a
// multibody's link (a turntable). Sliding and torsion against the model computed here from the
// fingertip's own values (Hertz and the disc's closed-form pitch), the articulated effective
// mass (the chain's masses, not the fingertip's), Bullet's own friction kept for other
// contacts, and misuse refused.
#include "softfinger/plugin/multibody_soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "softfinger/plugin/soft_finger_solver.hpp"

namespace softfinger::plugin {
namespace {

using models::FingertipShape;

FingertipDescription hemisphere() {
  FingertipDescription f;
  f.shape = FingertipShape::hemisphere;
  return f;
}

// The hemisphere's limits from its own description: Hertz a = (3 N R / (4 E*))^(1/3) with
// E* = E / (1 - nu^2) (docs/model.md section 3) and the disc's lambda(k = 2) = 3 pi / 16
// (section 5).
struct HemisphereLimits {
  double force, moment;  // mu N (N), lambda a mu N (N m)
};
HemisphereLimits hemisphere_limits(const FingertipDescription& f, double N) {
  const double e_star = f.contact_size.modulus / (1.0 - f.contact_size.poisson * f.contact_size.poisson);
  const double a = std::cbrt(3.0 * N * f.radius / (4.0 * e_star));
  return {f.mu * N, 3.0 * std::numbers::pi / 16.0 * a * f.mu * N};
}

constexpr double kRadius = 0.01;  // the fingertip sphere's (the description's default radius)
constexpr double kTipMass = 0.05;
// The fingertip's inertia about the normal (z) where it spins; kTipInertia where friction at the
// contact must not tip it (a free sphere would roll), as a finger holds its fingertip.
constexpr double kSpinInertia = 0.4 * kTipMass * kRadius * kRadius;  // a solid sphere's
constexpr double kTipInertia = 1e3;

// A Featherstone world with a static rigid ground (top face at z = 0), gravity off: forces are
// applied by hand so that N is known exactly.
struct World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver bullet_solver;  // the world's own until attach
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &bullet_solver, &configuration};
  MultiBodySoftFingerSolver solver;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBody>> multibodies;

  World() {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
  }
  ~World() {
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    for (auto& m : multibodies) world.removeMultiBody(m.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
  btRigidBody& rigid(std::unique_ptr<btCollisionShape> shape, double mass, const btVector3& at) {
    shape->setMargin(btScalar(0.0005));
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(btScalar(mass), inertia);
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, shape.get(), inertia);
    info.m_startWorldTransform.setOrigin(at);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    shapes.push_back(std::move(shape));
    btRigidBody& body = *bodies.back();
    if (mass > 0) body.setActivationState(DISABLE_DEACTIVATION);
    body.setFriction(1);
    world.addRigidBody(&body);
    return body;
  }
  btRigidBody& ground() { return rigid(std::make_unique<btBoxShape>(btVector3(1, 1, 0.05)), 0.0, btVector3(0, 0, -0.05)); }

  btMultiBodyLinkCollider& collider(btMultiBody& mb, int link, std::unique_ptr<btCollisionShape> shape,
                                    const btTransform& at) {
    shape->setMargin(btScalar(0.0005));
    colliders.push_back(std::make_unique<btMultiBodyLinkCollider>(&mb, link));
    btMultiBodyLinkCollider& c = *colliders.back();
    c.setCollisionShape(shape.get());
    c.setWorldTransform(at);
    c.setFriction(1);
    c.setActivationState(DISABLE_DEACTIVATION);
    shapes.push_back(std::move(shape));
    world.addCollisionObject(&c, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (link < 0)
      mb.setBaseCollider(&c);
    else
      mb.getLink(link).m_collider = &c;
    return c;
  }
  btMultiBody& add(std::unique_ptr<btMultiBody> mb) {
    mb->setLinearDamping(0);
    mb->setAngularDamping(0);
    mb->setHasSelfCollision(false);
    mb->finalizeMultiDof();
    multibodies.push_back(std::move(mb));
    world.addMultiBody(multibodies.back().get());
    return *multibodies.back();
  }
  // A fingertip sphere that is a floating multibody's base, resting on the ground at x, with
  // the same inertia about every axis (Featherstone's base inverts its 6x6 inertia in float:
  // a spin inertia 1e8 times below the tilt's gave the spin-up 6 % off).
  btMultiBodyLinkCollider& floating_tip(double inertia, double x = 0.0) {
    auto mb = std::make_unique<btMultiBody>(0, btScalar(kTipMass), btVector3(1, 1, 1) * btScalar(inertia), false, false);
    const btVector3 at(btScalar(x), 0, btScalar(kRadius));
    mb->setBasePos(at);
    btMultiBody& body = add(std::move(mb));
    return collider(body, -1, std::make_unique<btSphereShape>(btScalar(kRadius)), btTransform(btQuaternion::getIdentity(), at));
  }
  void step(double dt) { world.stepSimulation(btScalar(dt), 0, btScalar(dt)); }
};

// A fingertip on a jointed finger: a fixed base 0.1 m above the ground, a prismatic joint along x
// (a carriage of 0.2 kg), one along z (a slide of 0.1 kg) and a revolute joint about z carrying
// the fingertip sphere (link 2). Its motion along x moves 0.35 kg, along z 0.15 kg: what the
// patch's effective mass must come from.
struct JointedFinger {
  static constexpr double kCarriage = 0.2, kSlide = 0.1;
  btMultiBody* body = nullptr;
  btMultiBodyLinkCollider* tip = nullptr;

  explicit JointedFinger(World& w) {
    const btVector3 base_at(0, 0, btScalar(0.1 + kRadius));
    auto mb = std::make_unique<btMultiBody>(3, btScalar(1), btVector3(1, 1, 1), true, false);
    mb->setBasePos(base_at);
    const btQuaternion level = btQuaternion::getIdentity();
    const btVector3 none(0, 0, 0);
    mb->setupPrismatic(0, btScalar(kCarriage), btVector3(1, 1, 1), -1, level, btVector3(1, 0, 0), none, none, true);
    mb->setupPrismatic(1, btScalar(kSlide), btVector3(1, 1, 1), 0, level, btVector3(0, 0, 1), none, none, true);
    mb->setupRevolute(2, btScalar(kTipMass), btVector3(btScalar(kTipInertia), btScalar(kTipInertia), btScalar(kSpinInertia)), 1,
                      level, btVector3(0, 0, 1), btVector3(0, 0, btScalar(-0.1)), none, true);
    body = &w.add(std::move(mb));
    // At zero joint positions the fingertip's centre is 0.1 m below the base: on the ground.
    tip = &w.collider(*body, 2, std::make_unique<btSphereShape>(btScalar(kRadius)),
                      btTransform(level, btVector3(0, 0, btScalar(kRadius))));
  }
};

const PatchReport& only_report(const MultiBodySoftFingerSolver& s) {
  EXPECT_EQ(s.patch_reports().size(), 1u);
  return s.patch_reports().at(0);
}

// A floating fingertip pressed with N and pushed along x by 1.5 mu N slides with
// (F - mu N) / m; at 0.9 mu N it holds. Bullet's default 10 iterations.
TEST(MultiBodySoftFingerSolver, FloatingFingertipSlidesAtTheModelsLimit) {
  const double dt = 1e-3, N = 2.0;
  FingertipDescription f = hemisphere();
  f.mu = 0.5;
  for (const double fraction : {0.9, 1.5}) {
    World w;
    w.ground();
    btMultiBodyLinkCollider& tip = w.floating_tip(kTipInertia);
    w.solver.register_fingertip(tip, f);
    btMultiBody& mb = *tip.m_multiBody;
    for (int i = 0; i < 100; ++i) {
      mb.addBaseForce(btVector3(0, 0, btScalar(-N)));
      w.step(dt);
    }
    const double x0 = mb.getBasePos().x(), v0 = mb.getBaseVel().x();
    const double F = fraction * f.mu * N;
    for (int i = 0; i < 200; ++i) {
      mb.addBaseForce(btVector3(btScalar(F), 0, btScalar(-N)));
      w.step(dt);
    }
    const PatchReport& r = only_report(w.solver);
    // Bullet's multibody normal rows correct penetration in the velocity (no split impulse):
    // measured 2.8e-4 above N while sliding at 2 m/s.
    EXPECT_NEAR(r.normal_force, N, 1e-3 * N);
    EXPECT_EQ(r.shape, models::PatchShape::disc);
    if (fraction < 1.0) {
      EXPECT_LT(std::abs(mb.getBasePos().x() - x0), 1e-6) << "crept at 0.9 mu N";
      EXPECT_EQ(r.regime, PatchRegime::stick);
    } else {
      const double acceleration = (mb.getBaseVel().x() - v0) / 0.2;
      EXPECT_NEAR(acceleration / ((F - f.mu * N) / kTipMass), 1.0, 5e-5);  // measured 1.1e-5
      EXPECT_EQ(r.regime, PatchRegime::slip);
      EXPECT_NEAR(r.utilisation, 1.0, 1e-3);
    }
  }
}

// Torsion: the floating fingertip twisted about the normal holds below lambda a mu N without
// turning and, above, spins up at (tau - M) / I_z.
TEST(MultiBodySoftFingerSolver, FloatingFingertipTorsionAtTheMomentLimit) {
  const FingertipDescription f = hemisphere();
  const double dt = 1e-3, N = 2.0;
  const HemisphereLimits limit = hemisphere_limits(f, N);
  for (const double fraction : {0.95, 1.2}) {
    World w;
    w.ground();
    btMultiBodyLinkCollider& tip = w.floating_tip(kSpinInertia);  // no tangential force: it does not roll
    w.solver.register_fingertip(tip, f);
    btMultiBody& mb = *tip.m_multiBody;
    const auto load = [&](double torque, int steps) {
      for (int i = 0; i < steps; ++i) {
        mb.addBaseForce(btVector3(0, 0, btScalar(-N)));
        mb.addBaseTorque(btVector3(0, 0, btScalar(torque)));
        w.step(dt);
      }
    };
    load(0.0, 100);
    const double torque = fraction * limit.moment;
    const double spin0 = mb.getBaseOmega().z();
    const btQuaternion turn0 = mb.getWorldToBaseRot();
    load(torque, 300);  // 0.3 s: the spin stays below Bullet's 100 rad/s cap on a multibody's velocities
    const double turned = double(mb.getWorldToBaseRot().angleShortestPath(turn0));
    const PatchReport& r = only_report(w.solver);
    EXPECT_NEAR(r.moment_limit / limit.moment, 1.0, 1e-6);
    if (fraction < 1.0) {
      EXPECT_LT(turned, 1e-6) << "crept at 0.95 of the moment limit";
      EXPECT_EQ(r.regime, PatchRegime::stick);
    } else {
      const double expected = (torque - limit.moment) / kSpinInertia;
      EXPECT_NEAR((mb.getBaseOmega().z() - spin0) / 0.3 / expected, 1.0, 1e-5);  // measured 1.2e-6
      EXPECT_EQ(r.regime, PatchRegime::slip);
    }
  }
}

// The fingertip at the end of a jointed chain: pressed down through the z joint, pushed along x
// through the carriage's joint and twisted through its own revolute joint. Sliding accelerates
// the whole x chain, (F - mu N) / (m_carriage + m_slide + m_tip); the twist spins up the
// fingertip alone, (tau - M) / I_z. Both need the articulated effective mass: the fingertip's
// own would give 7 times the acceleration.
TEST(MultiBodySoftFingerSolver, JointedFingertipUsesTheArticulatedMass) {
  const FingertipDescription f = hemisphere();
  const double dt = 1e-3, N = 2.0;
  const HemisphereLimits limit = hemisphere_limits(f, N);
  World w;
  w.ground();
  JointedFinger finger(w);
  w.solver.register_fingertip(*finger.tip, f);
  btMultiBody& mb = *finger.body;
  const auto load = [&](double force, double torque, int steps) {
    for (int i = 0; i < steps; ++i) {
      mb.addJointTorque(1, btScalar(-N));
      mb.addJointTorque(0, btScalar(force));
      mb.addJointTorque(2, btScalar(torque));
      w.step(dt);
    }
  };
  load(0.0, 0.0, 100);
  EXPECT_NEAR(only_report(w.solver).normal_force, N, 1e-4 * N);
  // Twist at 1.2 of the limit with no push: the fingertip spins, the carriage stays.
  const double spin0 = mb.getJointVel(2), x0 = mb.getJointPos(0);
  load(0.0, 1.2 * limit.moment, 300);
  EXPECT_NEAR((mb.getJointVel(2) - spin0) / 0.3 / (0.2 * limit.moment / kSpinInertia), 1.0, 5e-5);  // measured 1.2e-5
  EXPECT_LT(std::abs(mb.getJointPos(0) - x0), 1e-6);
  // Push at 1.5 mu N, no twist (the spin the twist left keeps the patch sliding: the force is
  // then held at mu N along the slip, which is the sum of the spin's and the slide's).
  World w2;
  w2.ground();
  JointedFinger finger2(w2);
  w2.solver.register_fingertip(*finger2.tip, f);
  btMultiBody& mb2 = *finger2.body;
  for (int i = 0; i < 100; ++i) {
    mb2.addJointTorque(1, btScalar(-N));
    w2.step(dt);
  }
  const double v0 = mb2.getJointVel(0);
  const double F = 1.5 * limit.force;
  for (int i = 0; i < 200; ++i) {
    mb2.addJointTorque(1, btScalar(-N));
    mb2.addJointTorque(0, btScalar(F));
    w2.step(dt);
  }
  const double chain = JointedFinger::kCarriage + JointedFinger::kSlide + kTipMass;
  EXPECT_NEAR((mb2.getJointVel(0) - v0) / 0.2 / ((F - limit.force) / chain), 1.0, 1e-4);  // measured 2.8e-5
}

// The object a multibody link: a disc on a revolute joint about z (a turntable), a fingertip that
// cannot spin pressed on it. A torque on the turntable below the patch's moment limit leaves it
// still; above, it spins up at (tau - M) / I_table.
TEST(MultiBodySoftFingerSolver, ObjectThatIsAMultibodyLink) {
  const FingertipDescription f = hemisphere();
  const double dt = 1e-3, N = 2.0;
  const HemisphereLimits limit = hemisphere_limits(f, N);
  const double table_inertia = 2e-5;  // kg m^2 about z
  for (const double fraction : {0.95, 1.2}) {
    World w;
    auto table_mb = std::make_unique<btMultiBody>(1, btScalar(1), btVector3(1, 1, 1), true, false);
    table_mb->setBasePos(btVector3(0, 0, -0.05));
    table_mb->setupRevolute(0, btScalar(0.1), btVector3(1, 1, btScalar(table_inertia)), -1, btQuaternion::getIdentity(),
                            btVector3(0, 0, 1), btVector3(0, 0, 0), btVector3(0, 0, 0), true);
    btMultiBody& table = w.add(std::move(table_mb));
    w.collider(table, 0, std::make_unique<btCylinderShapeZ>(btVector3(0.05f, 0.05f, 0.05f)),
               btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.05)));
    // The fingertip: a floating base whose spin is as stiff as its tilt.
    auto tip_mb = std::make_unique<btMultiBody>(0, btScalar(kTipMass),
                                                btVector3(btScalar(kTipInertia), btScalar(kTipInertia), btScalar(kTipInertia)),
                                                false, false);
    tip_mb->setBasePos(btVector3(0, 0, btScalar(kRadius)));
    btMultiBody& tip_body = w.add(std::move(tip_mb));
    btMultiBodyLinkCollider& tip = w.collider(tip_body, -1, std::make_unique<btSphereShape>(btScalar(kRadius)),
                                              btTransform(btQuaternion::getIdentity(), btVector3(0, 0, btScalar(kRadius))));
    w.solver.register_fingertip(tip, f);
    const auto load = [&](double torque, int steps) {
      for (int i = 0; i < steps; ++i) {
        tip_body.addBaseForce(btVector3(0, 0, btScalar(-N)));
        table.addJointTorque(0, btScalar(torque));
        w.step(dt);
      }
    };
    load(0.0, 100);
    const double angle0 = table.getJointPos(0), spin0 = table.getJointVel(0);
    const double torque = fraction * limit.moment;
    load(torque, 300);
    const PatchReport& r = only_report(w.solver);
    EXPECT_EQ(r.object, table.getLink(0).m_collider);
    if (fraction < 1.0) {
      EXPECT_LT(std::abs(table.getJointPos(0) - angle0), 1e-6);
      EXPECT_EQ(r.regime, PatchRegime::stick);
    } else {
      // The fingertip's spin inertia is 1e3 kg m^2: it takes the reaction without turning.
      const double expected = (torque - limit.moment) / table_inertia;
      EXPECT_NEAR((table.getJointVel(0) - spin0) / 0.3 / expected, 1.0, 1e-5);  // measured 1.5e-6
      EXPECT_EQ(r.regime, PatchRegime::slip);
    }
  }
}

// Contacts without a fingertip keep Bullet's friction: a rigid box pushed along the ground in the
// same world decelerates at mu g (Bullet's friction, combined mu = 1 x 0.5).
TEST(MultiBodySoftFingerSolver, OtherContactsKeepBulletsFriction) {
  World w;
  w.world.setGravity(btVector3(0, 0, -9.81f));
  btRigidBody& ground = w.ground();
  ground.setFriction(0.5);
  btMultiBodyLinkCollider& tip = w.floating_tip(kTipInertia, 0.5);  // registered, away from the box
  w.solver.register_fingertip(tip, hemisphere());
  btRigidBody& box = w.rigid(std::make_unique<btBoxShape>(btVector3(0.02f, 0.02f, 0.02f)), 0.1, btVector3(0, 0, 0.02f));
  for (int i = 0; i < 50; ++i) w.step(1e-3);
  box.setLinearVelocity(btVector3(1, 0, 0));
  for (int i = 0; i < 100; ++i) w.step(1e-3);
  EXPECT_NEAR((1.0 - box.getLinearVelocity().x()) / 0.1, 0.5 * 9.81, 0.01 * 0.5 * 9.81);  // measured 0.4 %
}

// Misuse is refused with a clear error: the rigid-body solver on a multibody world, registering
// before attach or a link not in the world, a second world, the world's solver replaced by
// setConstraintSolver (which Bullet does not pass to the islands), and reading the reports once
// another solver solves the world.
TEST(MultiBodySoftFingerSolver, RefusesMisuseWithAClearError) {
  {
    World w;
    SoftFingerSolver rigid_solver;
    EXPECT_THROW(rigid_solver.attach(w.world), std::logic_error);
  }
  {
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher(&configuration);
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver bullet_solver;
    btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &bullet_solver, &configuration);
    MultiBodySoftFingerSolver solver;  // never attached
    btMultiBody mb(0, 1, btVector3(1, 1, 1), false, false);
    btMultiBodyLinkCollider link(&mb, -1);
    EXPECT_THROW(solver.register_fingertip(link, hemisphere()), std::logic_error);
  }
  {
    World w;
    btMultiBody mb(0, 1, btVector3(1, 1, 1), false, false);
    btMultiBodyLinkCollider outside(&mb, -1);  // not in the world
    btSphereShape sphere(0.01f);
    outside.setCollisionShape(&sphere);
    EXPECT_THROW(w.solver.register_fingertip(outside, hemisphere()), std::invalid_argument);
    World other;
    EXPECT_THROW(w.solver.attach(other.world), std::logic_error);
  }
  {
    World w;
    w.ground();
    w.solver.register_fingertip(w.floating_tip(kTipInertia), hemisphere());
    w.step(1e-3);
    btMultiBodyConstraintSolver another;
    w.world.setConstraintSolver(&another);  // islands still go to w.solver
    EXPECT_THROW(w.step(1e-3), std::logic_error);
    EXPECT_THROW(w.solver.patch_reports(), std::logic_error);
    w.world.setMultiBodyConstraintSolver(&another);  // a proper switch: the fingertip is ordinary
    EXPECT_NO_THROW(w.step(1e-3));
    EXPECT_THROW(w.solver.patch_reports(), std::logic_error);
    w.solver.attach(w.world);
    EXPECT_NO_THROW(w.step(1e-3));
    EXPECT_EQ(w.solver.patch_reports().size(), 1u);
  }
}

// A registration lasts while the link's collider is in the world.
TEST(MultiBodySoftFingerSolver, RegistrationEndsWhenTheColliderLeavesTheWorld) {
  World w;
  w.ground();
  btMultiBodyLinkCollider& tip = w.floating_tip(kTipInertia);
  w.solver.register_fingertip(tip, hemisphere());
  w.step(1e-3);
  EXPECT_EQ(w.solver.fingertip_count(), 1);
  w.world.removeCollisionObject(&tip);
  w.step(1e-3);
  EXPECT_EQ(w.solver.fingertip_count(), 0);
  EXPECT_EQ(w.solver.fingertip_description(tip), nullptr);
  w.world.addCollisionObject(&tip, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
}

}  // namespace
}  // namespace softfinger::plugin
