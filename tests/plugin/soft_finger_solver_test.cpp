// The solver in small Bullet worlds of its own: robustness (force and time-step ranges, static
// bodies, one to four points, contacts that come and go, many fingertips, tip on tip), the
// state it keeps (none global) and the life of a registration, and determinism; and torsion, a
// combined load and the warm start with a fingertip free to spin, against the model computed here
// from the fingertip's own values. The pinch scene's physics is tested in tests/sim/.
#include "softfinger/plugin/soft_finger_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "softfinger/models/hertz_contact.hpp"

namespace softfinger::plugin {
namespace {

using models::FingertipShape;

// A world with a static ground (top face at z = 0), gravity off: forces are applied by hand so
// that N is known exactly.
struct World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  World() {
    solver.attach(world);
    world.setGravity(btVector3(0, 0, 0));
  }
  ~World() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
  btRigidBody& add(std::unique_ptr<btCollisionShape> shape, double mass, const btVector3& at) {
    shape->setMargin(btScalar(0.0005));
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(btScalar(mass), inertia);
    states.push_back(std::make_unique<btDefaultMotionState>(btTransform(btQuaternion::getIdentity(), at)));
    bodies.push_back(std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(btScalar(mass), states.back().get(), shape.get(), inertia)));
    shapes.push_back(std::move(shape));
    btRigidBody& body = *bodies.back();
    if (mass > 0) body.setActivationState(DISABLE_DEACTIVATION);
    body.setFriction(1);
    world.addRigidBody(&body);
    return body;
  }
  btRigidBody& ground() {
    return add(std::make_unique<btBoxShape>(btVector3(1, 1, 0.05)), 0.0, btVector3(0, 0, -0.05));
  }
  // A fingertip as on a finger: it translates but does not turn (a free sphere would roll).
  btRigidBody& sphere(double x, double y) {
    btRigidBody& b = add(std::make_unique<btSphereShape>(btScalar(0.01)), 0.05, btVector3(btScalar(x), btScalar(y), 0.01));
    b.setAngularFactor(btVector3(0, 0, 0));
    return b;
  }
  // A fingertip free to slide on the ground and to spin about the normal (z); tipping (a free
  // sphere would roll) stays locked.
  btRigidBody& spinning_sphere() {
    btRigidBody& b = sphere(0, 0);
    b.setAngularFactor(btVector3(0, 0, 1));
    return b;
  }
  void step(double dt) { world.stepSimulation(btScalar(dt), 0, btScalar(dt)); }
  // `steps` steps of dt with the tip pressed down by N, pushed along x by `force` and twisted
  // about z by `torque`.
  void load(btRigidBody& tip, double N, double force, double torque, int steps, double dt) {
    for (int i = 0; i < steps; ++i) {
      tip.applyCentralForce(btVector3(btScalar(force), 0, btScalar(-N)));
      tip.applyTorque(btVector3(0, 0, btScalar(torque)));
      step(dt);
    }
  }
};

FingertipDescription hemisphere() {
  FingertipDescription f;
  f.shape = FingertipShape::hemisphere;
  return f;
}

bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

const PatchReport* report_for(const SoftFingerSolver& s, const btCollisionObject* tip) {
  for (const PatchReport& r : s.patch_reports())
    if (r.fingertip == tip) return &r;
  return nullptr;
}

// A fingertip pressed on a static body with N from 0.01 to 1000 N and dt from 1/2000 to 1/120 s
// stays in contact, reports N (the sum of its normal impulses over dt) and holds a tangential
// force of 90 % of mu N without sliding.
TEST(SoftFingerSolver, PressedOnStaticBodyOverForceAndStepRanges) {
  for (double N : {0.01, 1.0, 1000.0}) {
    for (double dt : {1.0 / 2000.0, 1.0 / 120.0}) {
      World w;
      w.ground();
      btRigidBody& tip = w.sphere(0, 0);
      w.solver.register_fingertip(tip, hemisphere());
      const double mu = 0.8;
      const int steps = int(0.5 / dt);
      btVector3 start(0, 0, 0);
      for (int i = 0; i < steps; ++i) {
        tip.applyCentralForce(btVector3(0, 0, btScalar(-N)));
        if (i >= steps / 2) tip.applyCentralForce(btVector3(btScalar(0.9 * mu * N), 0, 0));
        if (i == steps / 2) start = tip.getWorldTransform().getOrigin();
        w.step(dt);
        ASSERT_TRUE(finite(tip.getWorldTransform().getOrigin())) << "N " << N << " dt " << dt;
        if (i > 10) {
          ASSERT_NE(report_for(w.solver, &tip), nullptr) << "lost contact, N " << N << " dt " << dt;
        }
      }
      const PatchReport* r = report_for(w.solver, &tip);
      // The normal rows carry exactly the applied force at rest; 1e-3 relative is float Bullet.
      EXPECT_NEAR(r->normal_force / N, 1.0, 1e-3) << "N " << N << " dt " << dt;
      EXPECT_EQ(r->regime, PatchRegime::stick);
      // No explosion: the tip sank less than 1 mm and did not slide (float rounding: 1e-6 m).
      EXPECT_GT(tip.getWorldTransform().getOrigin().z(), 0.009);
      EXPECT_LT((tip.getWorldTransform().getOrigin() - start).length(), 1e-6) << "N " << N << " dt " << dt;
    }
  }
}

// Bullet's own friction is off on fingertip contacts: above mu N the tip slides with the
// acceleration (F - mu N) / m of Coulomb friction at mu, although both bodies have Bullet
// friction 1 (which would hold it).
TEST(SoftFingerSolver, SlidesAtTheModelsLimitNotBullets) {
  World w;
  w.ground();
  btRigidBody& tip = w.sphere(0, 0);
  FingertipDescription f = hemisphere();
  f.mu = 0.5;
  w.solver.register_fingertip(tip, f);
  const double dt = 1e-3, N = 2.0, F = 1.5;  // F = 1.5 mu N
  for (int i = 0; i < 100; ++i) {
    tip.applyCentralForce(btVector3(0, 0, btScalar(-N)));
    w.step(dt);
  }
  const double v0 = tip.getLinearVelocity().x();
  for (int i = 0; i < 200; ++i) {
    tip.applyCentralForce(btVector3(btScalar(F), 0, btScalar(-N)));
    w.step(dt);
  }
  const double acceleration = (tip.getLinearVelocity().x() - v0) / 0.2;
  EXPECT_NEAR(acceleration, (F - 0.5 * N) / 0.05, 0.01 * (F - 0.5 * N) / 0.05);  // 1 %: float
  EXPECT_EQ(w.solver.patch_reports().at(0).regime, PatchRegime::slip);
  EXPECT_NEAR(w.solver.patch_reports().at(0).utilisation, 1.0, 1e-3);
}

// The hemisphere's limits from its own description, not from the solver's law or table: Hertz
// a = (3 N R / (4 E*))^(1/3), E* = E / (1 - nu^2) (docs/model.md section 3), and the disc's
// lambda(k = 2) = 3 pi / 16 in closed form (section 5).
struct HemisphereLimits {
  double force, moment;  // mu N (N), lambda a mu N (N m)
};
HemisphereLimits hemisphere_limits(const FingertipDescription& f, double N) {
  const double e_star = f.contact_size.modulus / (1.0 - f.contact_size.poisson * f.contact_size.poisson);
  const double a = std::cbrt(3.0 * N * f.radius / (4.0 * e_star));
  return {f.mu * N, 3.0 * M_PI / 16.0 * a * f.mu * N};
}

// Torsion in a Bullet world: a fingertip pressed on the ground with N and twisted about the
// normal holds up to lambda a mu N without turning and, above, spins up at (tau - M) / I, where
// I = 2/5 m R^2 of the 50 g sphere: the torsional Coulomb law, with the moment limit computed
// independently above. At Bullet's default 10 iterations with warm starting.
TEST(SoftFingerSolver, TorsionHoldsBelowTheMomentLimitAndSlidesAtItAbove) {
  const FingertipDescription f = hemisphere();
  ASSERT_EQ(f.k, 2.0);
  const double dt = 1e-3, N = 2.0;
  const HemisphereLimits limit = hemisphere_limits(f, N);
  const double inertia = 0.4 * 0.05 * 0.01 * 0.01;
  for (const double fraction : {0.95, 1.2}) {
    World w;
    w.ground();
    btRigidBody& tip = w.spinning_sphere();
    w.solver.register_fingertip(tip, f);
    w.load(tip, N, 0.0, 0.0, 100, dt);  // settle under N
    const double torque = fraction * limit.moment;
    const double spin0 = tip.getAngularVelocity().z();
    const btQuaternion turn0 = tip.getWorldTransform().getRotation();
    w.load(tip, N, 0.0, torque, 500, dt);
    const double spin = tip.getAngularVelocity().z();
    const double turned = double(tip.getWorldTransform().getRotation().angleShortestPath(turn0));
    if (fraction < 1.0) {
      // Measured: no turn at all (0 rad in 0.5 s).
      EXPECT_LT(turned, 1e-6) << "crept at " << fraction << " of the moment limit";
      EXPECT_EQ(w.solver.patch_reports().at(0).regime, PatchRegime::stick);
    } else {
      // (tau - M) / I: measured 1.000000 (to 1e-6, float Bullet over 500 steps); 1e-5 bound, so
      // that a moment limit off by a thousandth fails.
      const double expected = (torque - limit.moment) / inertia;
      EXPECT_NEAR((spin - spin0) / 0.5 / expected, 1.0, 1e-5);
      EXPECT_EQ(w.solver.patch_reports().at(0).regime, PatchRegime::slip);
    }
  }
}

// A combined load, a tangential force at 60 % of mu N and a twist: the patch holds it inside the
// ellipse (f / F)^2 + (m / M)^2 <= 1 and slides outside it, 4 % either side of the surface
// (measured: nothing moves at 0.96; at 1.04 the tip slides 2.5 mm and turns 2.3 rad in 0.3 s).
TEST(SoftFingerSolver, CombinedForceAndTwistHoldInsideTheEllipseAndSlideOutside) {
  const FingertipDescription f = hemisphere();
  const double dt = 1e-3, N = 2.0;
  const HemisphereLimits limit = hemisphere_limits(f, N);
  const double force = 0.6 * limit.force;
  for (const double level : {0.96, 1.04}) {
    // (0.6 F, 0.8 M) lies on the ellipse; the load is that scaled by `level`.
    const double moment = 0.8 * limit.moment;
    World w;
    w.ground();
    btRigidBody& tip = w.spinning_sphere();
    w.solver.register_fingertip(tip, f);
    w.load(tip, N, 0.0, 0.0, 100, dt);  // settle under N
    const btVector3 start = tip.getWorldTransform().getOrigin();
    const btQuaternion turn0 = tip.getWorldTransform().getRotation();
    w.load(tip, N, level * force, level * moment, 300, dt);
    const double slid = double((tip.getWorldTransform().getOrigin() - start).length());
    const double turned = double(tip.getWorldTransform().getRotation().angleShortestPath(turn0));
    if (level < 1.0) {
      EXPECT_LT(slid, 1e-6) << "slid inside the ellipse";
      EXPECT_LT(turned, 1e-6) << "turned inside the ellipse";
    } else {
      EXPECT_GT(slid, 1e-4) << "held outside the ellipse";
      EXPECT_GT(turned, 1e-3) << "held outside the ellipse";
    }
  }
}

// The warm start carries the patch's friction from one step to the next: a twist at 95 % of the
// moment limit held for 1 s at 10 iterations, with Bullet's warm starting on and off, turns the
// fingertip by nothing (measured: 0 rad either way), and the moment the patch reports is the
// applied one (measured to 3e-8).
TEST(SoftFingerSolver, WarmStartHoldsASustainedTwistWithoutCreep) {
  const FingertipDescription f = hemisphere();
  const double dt = 1e-3, N = 2.0;
  const double torque = 0.95 * hemisphere_limits(f, N).moment;
  for (const bool warm : {true, false}) {
    World w;
    btContactSolverInfo& info = w.world.getSolverInfo();
    info.m_solverMode = warm ? (info.m_solverMode | SOLVER_USE_WARMSTARTING) : (info.m_solverMode & ~SOLVER_USE_WARMSTARTING);
    w.ground();
    btRigidBody& tip = w.spinning_sphere();
    w.solver.register_fingertip(tip, f);
    w.load(tip, N, 0.0, 0.0, 100, dt);  // settle under N
    const btQuaternion turn0 = tip.getWorldTransform().getRotation();
    w.load(tip, N, 0.0, torque, 1000, dt);
    const double turned = double(tip.getWorldTransform().getRotation().angleShortestPath(turn0));
    EXPECT_LT(turned, 1e-6) << (warm ? "warm" : "cold") << " start crept";
    const PatchReport& r = w.solver.patch_reports().at(0);
    EXPECT_NEAR(std::abs(r.friction_moment) / torque, 1.0, 1e-6) << (warm ? "warm" : "cold");
  }
}

// ContactFriction::native: Bullet's own friction acts (Coulomb at the bodies' combined friction,
// spinning friction as a moment limit of spinning * N per point), and the patch reports say what
// it applied. A sphere fingertip that may only spin about the normal, on the ground (friction 1):
// combined friction 0.5, spinning friction 0.002 m, so limits 1 N and 4e-3 N m at N = 2 N.
TEST(SoftFingerSolver, NativeFrictionIsBulletsOwnAndIsReported) {
  const double dt = 1e-3, N = 2.0, mu = 0.5, spinning = 0.002;
  struct Load {
    double force, torque;  // applied to the fingertip along x and about z
  };
  const auto run = [&](Load load, double& speed, double& spin) {
    World w;
    w.ground();
    btRigidBody& tip = w.sphere(0, 0);
    tip.setAngularFactor(btVector3(0, 0, 1));
    tip.setFriction(btScalar(mu));
    tip.setSpinningFriction(btScalar(spinning));
    tip.setRollingFriction(btScalar(spinning));  // Bullet makes spinning rows only with rolling > 0
    FingertipDescription f = hemisphere();
    f.mu = 0.8;  // the soft-finger limits of the report; not applied in native mode
    w.solver.register_fingertip(tip, f);
    w.solver.set_contact_friction(ContactFriction::native);
    for (int i = 0; i < 300; ++i) {
      tip.applyCentralForce(btVector3(btScalar(i >= 100 ? load.force : 0.0), 0, btScalar(-N)));
      tip.applyTorque(btVector3(0, 0, btScalar(i >= 100 ? load.torque : 0.0)));
      w.step(dt);
    }
    speed = tip.getLinearVelocity().x();
    spin = tip.getAngularVelocity().z();
    EXPECT_EQ(w.solver.patch_reports().size(), 1u);
    return w.solver.patch_reports().at(0);
  };
  double speed = 0, spin = 0;
  const double mass = 0.05, inertia = 0.4 * mass * 0.01 * 0.01;  // the World's 10 mm sphere
  // Below both limits: the force is held and the report has the applied load (on the ground: the
  // tip pushes it along +x and twists it about +z, the normal from the ground into the tip). The
  // tip still turns: Bullet's spinning row aims at the spin before the step's external torque,
  // so each step the torque adds T dt / I that the row takes out again in the next: Bullet's own
  // torsional creep, which the report shows as slip.
  const Load below{0.6 * mu * N, 0.6 * spinning * N};
  PatchReport r = run(below, speed, spin);
  EXPECT_NEAR(r.normal_force, N, 1e-3 * N);
  EXPECT_NEAR(r.friction_force.x(), below.force, 1e-3 * below.force);
  EXPECT_NEAR(r.friction_force.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.friction_moment, below.torque, 1e-3 * below.torque);
  EXPECT_LT(std::abs(speed), 1e-5);
  EXPECT_NEAR(spin, below.torque * dt / inertia, 1e-3 * below.torque * dt / inertia);
  EXPECT_EQ(r.regime, PatchRegime::slip);
  // Above: it slides and spins at Bullet's limits, not the soft finger's (over the 200 steps of
  // the load; the first step's torque goes unopposed, as above).
  const Load above{1.5 * mu * N, 1.5 * spinning * N};
  r = run(above, speed, spin);
  EXPECT_EQ(r.regime, PatchRegime::slip);
  EXPECT_NEAR(r.friction_force.x(), mu * N, 1e-3 * mu * N);
  EXPECT_NEAR(r.friction_moment, spinning * N, 1e-3 * spinning * N);
  const double t = 0.2;
  EXPECT_NEAR(speed, (above.force - mu * N) / mass * t, 1e-3 * (above.force - mu * N) / mass * t);
  const double spin_above = (above.torque * dt + (above.torque - spinning * N) * (t - dt)) / inertia;
  EXPECT_NEAR(spin, spin_above, 1e-3 * spin_above);
}

// One point (sphere) and four points (a box face registered as a fingertip): one patch each,
// N summed over the points.
TEST(SoftFingerSolver, PatchOfOneToFourPoints) {
  World w;
  w.ground();
  btRigidBody& sphere = w.sphere(-0.1, 0);
  btRigidBody& box = w.add(std::make_unique<btBoxShape>(btVector3(0.01, 0.01, 0.01)), 0.05, btVector3(0.1, 0, 0.01));
  w.solver.register_fingertip(sphere, hemisphere());
  w.solver.register_fingertip(box, FingertipDescription{});  // hemicylinder along z: tilted
  for (int i = 0; i < 200; ++i) {
    sphere.applyCentralForce(btVector3(0, 0, -3));
    box.applyCentralForce(btVector3(0, 0, -3));
    w.step(1e-3);
  }
  const PatchReport* one = report_for(w.solver, &sphere);
  const PatchReport* four = report_for(w.solver, &box);
  ASSERT_NE(one, nullptr);
  ASSERT_NE(four, nullptr);
  EXPECT_EQ(one->point_count, 1);
  EXPECT_EQ(four->point_count, 4);
  EXPECT_NEAR(one->normal_force, 3.0, 3e-3);
  EXPECT_NEAR(four->normal_force, 3.0, 3e-3);
  EXPECT_EQ(w.solver.patch_reports().size(), 2u);
}

// Contacts that appear and vanish: a fingertip tapping on the ground; reports come and go,
// nothing becomes NaN, and warm-start data of a vanished contact does no harm.
TEST(SoftFingerSolver, ContactsAppearAndVanish) {
  World w;
  w.ground();
  btRigidBody& tip = w.sphere(0, 0);
  w.solver.register_fingertip(tip, hemisphere());
  int with = 0, without = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool pressing = (i / 100) % 2 == 0;
    tip.applyCentralForce(btVector3(0.5f, 0, pressing ? -5.0f : 5.0f));
    w.step(1e-3);
    ASSERT_TRUE(finite(tip.getLinearVelocity()));
    (w.solver.patch_reports().empty() ? without : with) += 1;
    if (!pressing) tip.setLinearVelocity(btVector3(0, 0, 0.05f));  // lift off, then come back
  }
  EXPECT_GT(with, 100);
  EXPECT_GT(without, 100);
}

// Ten fingertips at once, each with its own force: ten patches, each with its own N.
TEST(SoftFingerSolver, TenFingertips) {
  World w;
  w.ground();
  std::vector<btRigidBody*> tips;
  for (int i = 0; i < 10; ++i) {
    tips.push_back(&w.sphere(0.03 * i, 0));
    w.solver.register_fingertip(*tips.back(), hemisphere());
  }
  for (int s = 0; s < 200; ++s) {
    for (int i = 0; i < 10; ++i) tips[i]->applyCentralForce(btVector3(0.1f * i, 0, -float(i + 1)));
    w.step(1e-3);
  }
  ASSERT_EQ(w.solver.patch_reports().size(), 10u);
  for (int i = 0; i < 10; ++i) {
    const PatchReport* r = report_for(w.solver, tips[i]);
    ASSERT_NE(r, nullptr);
    EXPECT_NEAR(r->normal_force, i + 1.0, 1e-3 * (i + 1));
    EXPECT_EQ(r->fingertip_index, i);
  }
}

// Two fingertips pressed against each other: one patch, owned by the first registered.
TEST(SoftFingerSolver, FingertipAgainstFingertip) {
  World w;
  btRigidBody& a = w.sphere(-0.01, 0);
  btRigidBody& b = w.sphere(0.01, 0);
  w.solver.register_fingertip(a, hemisphere());
  w.solver.register_fingertip(b, hemisphere());
  for (int s = 0; s < 300; ++s) {
    a.applyCentralForce(btVector3(2, 0, 0));
    b.applyCentralForce(btVector3(-2, 0, 0.5f));  // 0.5 N < mu N = 1.6 N: they stick
    w.step(1e-3);
  }
  ASSERT_EQ(w.solver.patch_reports().size(), 1u);
  const PatchReport& r = w.solver.patch_reports()[0];
  EXPECT_EQ(r.fingertip, &a);
  EXPECT_EQ(r.object, &b);
  EXPECT_NEAR(r.normal_force, 2.0, 2e-3);
  EXPECT_EQ(r.regime, PatchRegime::stick);
  // Both move together along z under the shared 0.5 N: no relative slip.
  EXPECT_NEAR(a.getLinearVelocity().z(), b.getLinearVelocity().z(), 1e-5);
}

// A static fingertip and a dynamic object pushed onto it.
TEST(SoftFingerSolver, StaticFingertip) {
  World w;
  btRigidBody& tip = w.add(std::make_unique<btSphereShape>(btScalar(0.01)), 0.0, btVector3(0, 0, 0));
  btRigidBody& box = w.add(std::make_unique<btBoxShape>(btVector3(0.02, 0.02, 0.02)), 0.1, btVector3(0, 0, 0.03));
  box.setAngularFactor(btVector3(0, 0, 0));  // a box balanced on a sphere would tip over
  w.solver.register_fingertip(tip, hemisphere());
  for (int s = 0; s < 300; ++s) {
    box.applyCentralForce(btVector3(0.5f, 0, -4));  // 0.5 N < mu N = 3.2 N
    w.step(1e-3);

  }
  ASSERT_EQ(w.solver.patch_reports().size(), 1u);
  EXPECT_NEAR(w.solver.patch_reports()[0].normal_force, 4.0, 4e-3);
  EXPECT_LT(std::abs(box.getLinearVelocity().x()), 1e-5);
  EXPECT_EQ(tip.getWorldTransform().getOrigin(), btVector3(0, 0, 0));
}

// The contact callback chains to one installed before it and restores it when the last solver
// goes; registered bodies get CF_CUSTOM_MATERIAL_CALLBACK, and lose it when unregistered.
int g_user_calls = 0;
bool user_callback(btManifoldPoint&, const btCollisionObjectWrapper*, int, int, const btCollisionObjectWrapper*, int, int) {
  ++g_user_calls;
  return false;
}

// No global state: a user's contact callback stays installed and is still called, and
// registration does not touch the body's collision flags.
TEST(SoftFingerSolver, LeavesTheContactCallbackAndTheBodyFlagsAlone) {
  gContactAddedCallback = &user_callback;
  g_user_calls = 0;
  {
    World w;
    w.ground();
    btRigidBody& tip = w.sphere(0, 0);
    tip.setCollisionFlags(tip.getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    const int flags = tip.getCollisionFlags();
    w.solver.register_fingertip(tip, hemisphere());
    EXPECT_EQ(tip.getCollisionFlags(), flags);
    for (int s = 0; s < 20; ++s) {
      tip.applyCentralForce(btVector3(0, 0, -1));
      w.step(1e-3);
    }
    EXPECT_GT(g_user_calls, 0);
    EXPECT_EQ(gContactAddedCallback, &user_callback);
    ASSERT_NE(report_for(w.solver, &tip), nullptr);
    EXPECT_TRUE(w.solver.unregister_fingertip(tip));
    EXPECT_EQ(tip.getCollisionFlags(), flags);
  }
  EXPECT_EQ(gContactAddedCallback, &user_callback);
  gContactAddedCallback = nullptr;
}

// A box of mass 1 kg on the ground, pushed sideways by 0.5 N (Bullet's friction: coefficient 1,
// so it holds), for 1 s. Returns how far it moved.
double pushed_box_slide(World& w, btRigidBody& box) {
  const btVector3 start = box.getCenterOfMassPosition();
  for (int s = 0; s < 1000; ++s) {
    box.applyCentralForce(btVector3(0.5f, 0, -9.81f));
    w.step(1e-3);
  }
  return double((box.getCenterOfMassPosition() - start).length());
}

btRigidBody& box_on_ground(World& w) {
  w.ground();
  return w.add(std::make_unique<btBoxShape>(btVector3(0.02f, 0.02f, 0.02f)), 1.0, btVector3(0, 0, 0.02f));
}

// A registered body keeps Bullet's friction in a world that steps with another solver (the
// registration belongs to the solver, not to the process), and two soft-finger solvers in two
// worlds do not see each other's fingertips.
TEST(SoftFingerSolver, RegistrationBelongsToTheSolversOwnWorld) {
  double plain = 0.0;
  {
    World w;
    btSequentialImpulseConstraintSolver bullet;  // Bullet's own solver, nothing registered
    w.world.setConstraintSolver(&bullet);
    plain = pushed_box_slide(w, box_on_ground(w));
  }
  EXPECT_LT(plain, 1e-4);
  {
    World w;
    btRigidBody& box = box_on_ground(w);
    w.solver.register_fingertip(box, hemisphere());
    btSequentialImpulseConstraintSolver bullet;
    w.world.setConstraintSolver(&bullet);  // the world no longer uses the soft-finger solver
    EXPECT_NEAR(pushed_box_slide(w, box), plain, 1e-9);
  }
  {
    World with_fingertip, without;
    btRigidBody& tip = with_fingertip.sphere(0, 0);
    with_fingertip.ground();
    with_fingertip.solver.register_fingertip(tip, hemisphere());
    btRigidBody& box = box_on_ground(without);
    for (int s = 0; s < 50; ++s) {
      tip.applyCentralForce(btVector3(0, 0, -1));
      with_fingertip.step(1e-3);
    }
    EXPECT_NEAR(pushed_box_slide(without, box), plain, 1e-9);
    EXPECT_EQ(without.solver.fingertip_count(), 0);
    EXPECT_TRUE(without.solver.patch_reports().empty());
    EXPECT_EQ(with_fingertip.solver.fingertip_count(), 1);
    EXPECT_FALSE(with_fingertip.solver.patch_reports().empty());
  }
}

// A fingertip removed from the world and deleted without unregistering leaves no registration
// behind, and a plain body built later at the very same address (placement new into the same
// storage) keeps Bullet's friction. A second fingertip is deleted from the heap: a solver that
// read it would be a heap-use-after-free under AddressSanitizer.
TEST(SoftFingerSolver, RegistrationEndsWhenTheBodyLeavesTheWorld) {
  World w;
  w.ground();
  btBoxShape shape(btVector3(0.02f, 0.02f, 0.02f));
  shape.setMargin(0.0005f);
  btVector3 inertia;
  shape.calculateLocalInertia(1.0f, inertia);
  btDefaultMotionState state(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.02f)));
  const btRigidBody::btRigidBodyConstructionInfo info(1.0f, &state, &shape, inertia);
  alignas(btRigidBody) unsigned char storage[sizeof(btRigidBody)];

  auto* fingertip = new (storage) btRigidBody(info);
  fingertip->setActivationState(DISABLE_DEACTIVATION);
  w.world.addRigidBody(fingertip);
  FingertipDescription slippery = hemisphere();
  slippery.mu = 0.0;
  w.solver.register_fingertip(*fingertip, slippery);
  btSphereShape sphere(0.01f);
  auto* on_heap = new btRigidBody(1.0f, nullptr, &sphere);
  w.world.addRigidBody(on_heap);
  w.solver.register_fingertip(*on_heap, slippery);
  w.step(1e-3);
  EXPECT_EQ(w.solver.fingertip_count(), 2);
  w.world.removeRigidBody(fingertip);
  fingertip->~btRigidBody();  // deleted, never unregistered
  w.world.removeRigidBody(on_heap);
  delete on_heap;  // likewise

  state.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.02f)));
  auto* plain = new (storage) btRigidBody(info);  // the same address
  plain->setActivationState(DISABLE_DEACTIVATION);
  plain->setFriction(1);
  w.world.addRigidBody(plain);
  const double slide = pushed_box_slide(w, *plain);
  EXPECT_EQ(w.solver.fingertip_count(), 0);
  EXPECT_EQ(w.solver.fingertip_description(*plain), nullptr);
  EXPECT_TRUE(w.solver.patch_reports().empty());
  EXPECT_LT(slide, 1e-4);  // with the fingertip's mu 0 it would have slid 0.25 m
  w.world.removeRigidBody(plain);
  plain->~btRigidBody();
}

// The joint coupling: a light fingertip (5 g, 2e-7 kg m^2) fixed by a joint to a static palm
// carries a box (200 g) pressed on it at 2 N and twisted at half the patch's moment limit. The
// twist has to pass through the fingertip and its joint; row after row, each iteration passes on
// I_tip / (I_tip + I_box) of it, so at Bullet's 10 iterations the box creeps. With the joint
// coupling the patch is solved with the joint's rows and the box holds.
double twisted_box_spin(bool joint_coupling) {
  World w;
  w.world.getSolverInfo().m_numIterations = 10;
  w.solver.set_joint_coupling(joint_coupling);
  btRigidBody& palm = w.add(std::make_unique<btBoxShape>(btVector3(0.01, 0.01, 0.01)), 0.0, btVector3(0.5, 0, 0));
  btRigidBody& tip = w.add(std::make_unique<btSphereShape>(btScalar(0.01)), 0.005, btVector3(0, 0, 0));
  btRigidBody& box = w.add(std::make_unique<btBoxShape>(btVector3(0.03, 0.03, 0.01)), 0.2, btVector3(0, 0, 0.02));
  box.setLinearFactor(btVector3(0, 0, 1));  // it can press down and spin about z, nothing else
  box.setAngularFactor(btVector3(0, 0, 1));
  btFixedConstraint joint(palm, tip, btTransform(btQuaternion::getIdentity(), btVector3(-0.5, 0, 0)),
                          btTransform::getIdentity());
  w.world.addConstraint(&joint, /*disableCollisionsBetweenLinkedBodies=*/true);
  w.solver.register_fingertip(tip, hemisphere());
  const double dt = 1e-3, N = 2.0;
  double torque = 0.0;
  double spin = 0.0;
  for (int i = 0; i < 1500; ++i) {
    box.applyCentralForce(btVector3(0, 0, btScalar(-N)));
    box.applyTorque(btVector3(0, 0, btScalar(torque)));
    w.step(dt);
    const PatchReport* r = report_for(w.solver, &tip);
    if (i == 300 && r != nullptr) torque = 0.5 * r->moment_limit;  // from here on: half the limit
    if (i >= 1000) spin = std::max(spin, std::abs(double(box.getAngularVelocity().z())));
  }
  w.world.removeConstraint(&joint);
  EXPECT_GT(torque, 0.0);
  return spin;
}

TEST(SoftFingerSolver, JointCouplingCarriesTheTwistThroughTheFingertipsJoint) {
  const double uncoupled = twisted_box_spin(false);
  const double coupled = twisted_box_spin(true);
  // Measured: 0 rad/s coupled; 0.195 rad/s without the coupling (the mechanism: the same scene,
  // solved row by row, creeps).
  EXPECT_LT(coupled, 1e-5) << "uncoupled " << uncoupled;
  EXPECT_GT(uncoupled, 1e-2);
}

TEST(SoftFingerSolver, RefusesMisuseWithAClearError) {
  {
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher(&configuration);
    btDbvtBroadphase broadphase;
    SoftFingerSolver solver;  // never attached
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
    btSphereShape sphere(0.01f);
    btRigidBody body(1.0f, nullptr, &sphere);
    world.addRigidBody(&body);
    EXPECT_THROW(solver.register_fingertip(body, hemisphere()), std::logic_error);
    world.removeRigidBody(&body);
  }
  {
    World w;
    btSphereShape sphere(0.01f);
    btRigidBody outside(1.0f, nullptr, &sphere);  // not in the world
    EXPECT_THROW(w.solver.register_fingertip(outside, hemisphere()), std::invalid_argument);
    World other;
    EXPECT_THROW(w.solver.attach(other.world), std::logic_error);
  }
  {
    // A solver stepped by a world it is not attached to says so on that step.
    World w;
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher(&configuration);
    btDbvtBroadphase broadphase;
    btDiscreteDynamicsWorld stranger(&dispatcher, &broadphase, &w.solver, &configuration);
    btSphereShape sphere(0.01f);
    btRigidBody body(1.0f, nullptr, &sphere);
    stranger.addRigidBody(&body);
    EXPECT_THROW(stranger.stepSimulation(1e-3f, 0, 1e-3f), std::logic_error);
    stranger.removeRigidBody(&body);
  }
}

// Static fingertips pushed 0.5 mm into a free box under gravity: the interference gives normal
// forces far beyond the model's range. Every patch that moves is reported as slipping (with
// mu 0.8 the box is held, with mu 1e-4 it slides out), and a patch whose half-width exceeds a
// third of the radius is flagged as outside the model.
TEST(SoftFingerSolver, ReportsSlidingAndOutOfModelPatchesHonestly) {
  for (const double mu : {0.8, 1e-4}) {
    World w;
    w.world.setGravity(btVector3(0, 0, -9.81f));
    const double R = 0.01, half = 0.02, interference = 0.0005;
    w.add(std::make_unique<btBoxShape>(btVector3(btScalar(half), btScalar(half), btScalar(half))), 0.1,
          btVector3(0, 0, 0.2f));
    FingertipDescription tip = hemisphere();
    tip.mu = mu;
    for (const double side : {-1.0, 1.0}) {
      btRigidBody& t = w.add(std::make_unique<btSphereShape>(btScalar(R)), 0.0,
                             btVector3(btScalar(side * (half + R - interference)), 0, 0.2f));
      w.solver.register_fingertip(t, tip);
    }
    int moving = 0, outside = 0, reports = 0;
    for (int s = 0; s < 300; ++s) {
      w.step(1e-3);
      for (const PatchReport& r : w.solver.patch_reports()) {
        ++reports;
        const double sliding = double(r.slip_velocity.length()) + r.half_width * std::abs(r.slip_spin);
        if (sliding > kStickSpeed) {
          ++moving;
          EXPECT_EQ(r.regime, PatchRegime::slip) << "step " << s << ": sliding at " << sliding << " m/s";
        }
        if (r.half_width > R / 3.0) ++outside;
        EXPECT_EQ(r.outside_model, r.half_width > R / 3.0)
            << "a = " << r.half_width << " m, N = " << r.normal_force << " N";
      }
    }
    EXPECT_GT(reports, 0);
    if (mu > 0.1) {
      EXPECT_EQ(outside, reports);  // held in the interference: thousands of newtons
    }
    if (mu < 0.01) {
      EXPECT_GT(moving, 0);  // the box does slide out
    }
  }
}

// A hemicylinder pressed with 5 N across a static capsule's side (20 mm) and turned about the
// normal, so that the crossing angle moves by up to a milliradian every step through every
// crossing, the ellipse's and the line contact's, then held: every step's patch has the a and b
// of Hertz's exact solution (models' hertz_contact, neither the solver's table nor its reuse of
// an earlier step's size) at the report's crossing angle and normal force.
TEST(SoftFingerSolver, SizesATurningCurvedContactAsHertzEveryStep) {
  World w;
  const double R = 0.01, Ro = 0.02, N = 5.0;
  w.add(std::make_unique<btCapsuleShapeX>(btScalar(Ro), btScalar(0.2)), 0.0, btVector3(0, 0, 0));
  btRigidBody& tip =
      w.add(std::make_unique<btCapsuleShape>(btScalar(R), btScalar(0.02)), 0.05, btVector3(0, 0, btScalar(Ro + R)));
  tip.setLinearFactor(btVector3(0, 0, 1));
  tip.setAngularFactor(btVector3(0, 0, 1));
  FingertipDescription f;  // the default hemicylinder, R 10 mm, L 20 mm, along the capsule's y
  f.axis = {0, 1, 0};
  w.solver.register_fingertip(tip, f);
  models::ObjectSurface capsule;
  capsule.radii = models::cylinder_surface(Ro);
  // The angle from parallel (rad) below which the contact at this load is the line contact.
  const auto switch_angle = [&](double load) {
    double line = 1e-3, ellipse = 0.5 * M_PI;
    for (int i = 0; i < 60; ++i) {
      capsule.crossing_angle = 0.5 * (line + ellipse);
      (models::curved_contact(f, capsule, load).shape == models::HertzShape::line ? line : ellipse) =
          capsule.crossing_angle;
    }
    return line;
  };
  // The shape is read at the load the rows were warm started with, Bullet's warm-starting factor
  // (0.85) times the last step's: between the switches at those two loads it may be either.
  const double factor = double(w.world.getSolverInfo().m_warmstartingFactor);
  const double switch_lo = switch_angle(0.99 * factor * N), switch_hi = switch_angle(1.01 * N);
  double worst_a = 0.0, worst_b = 0.0;
  int checked = 0, ellipses = 0, switching = 0;
  for (int s = 0; s < 2900; ++s) {
    // Held at 90 deg, turned by 150 deg, held again.
    tip.applyCentralForce(btVector3(0, 0, btScalar(-N)));
    tip.setAngularVelocity(btVector3(0, 0, s >= 200 && s < 2700 ? 3.0f : 0.0f));
    w.step(1e-3);
    const PatchReport* r = report_for(w.solver, &tip);
    if (s < 100 || r == nullptr) continue;
    ASSERT_EQ(r->object_surface, ObjectSurfaceReading::curved) << "step " << s;
    ASSERT_GT(r->normal_force, 0.0) << "step " << s;
    // The crossing angle from the report's frame: from the fingertip's axis t1 to the capsule's x.
    const btVector3 t1 = r->tangent1, t2 = r->normal.cross(t1);
    capsule.crossing_angle = std::atan2(double(t2.x()), double(t1.x()));
    const models::HertzContact exact = models::curved_contact(f, capsule, r->normal_force);
    const bool ellipse = exact.shape == models::HertzShape::ellipse;
    ASSERT_TRUE(ellipse || exact.shape == models::HertzShape::line);
    if (r->shape != (ellipse ? models::PatchShape::ellipse : models::PatchShape::rectangle)) {
      const double from_parallel = std::acos(std::abs(std::cos(capsule.crossing_angle)));
      EXPECT_TRUE(from_parallel > switch_lo && from_parallel < switch_hi)
          << "step " << s << ": " << from_parallel * 180 / M_PI << " deg from parallel";
      ++switching;
      continue;
    }
    ++checked;
    if (ellipse) {
      ++ellipses;
      worst_a = std::max(worst_a, std::abs(r->half_width / exact.semi_major - 1.0));
      worst_b = std::max(worst_b, std::abs(r->semi_minor / exact.semi_minor - 1.0));
    } else {
      worst_a = std::max(worst_a, std::abs(r->half_width / exact.semi_minor - 1.0));
    }
  }
  std::printf("%d steps (%d ellipses), %d between the switches at %.2f and %.2f deg: a within %.3g, b within "
              "%.3g\n",
              checked, ellipses, switching, switch_lo * 180 / M_PI, switch_hi * 180 / M_PI, worst_a, worst_b);
  EXPECT_GT(ellipses, 500);
  EXPECT_GT(checked - ellipses, 500);  // line contacts about the parallel crossing
  // Measured 1.1e-8 and 4.1e-9, from the crossing angle the solver reads in float (the table's
  // error is 1e-10, the reuse's bound 5e-7 for contacts that move by less than 2.5e-7).
  EXPECT_LT(worst_a, 5e-8);
  EXPECT_LT(worst_b, 2e-8);
}

TEST(SoftFingerSolver, RefusesInvalidFingertip) {
  World w;
  btRigidBody& tip = w.sphere(0, 0);
  FingertipDescription f = hemisphere();
  f.radius = -1.0;
  EXPECT_THROW(w.solver.register_fingertip(tip, f), std::invalid_argument);
  EXPECT_EQ(w.solver.fingertip_count(), 0);
}

// Same inputs, same outputs, to the bit.
TEST(SoftFingerSolver, Deterministic) {
  const auto run = [] {
    World w;
    w.ground();
    btRigidBody& tip = w.sphere(0, 0);
    w.solver.register_fingertip(tip, hemisphere());
    for (int s = 0; s < 500; ++s) {
      tip.applyCentralForce(btVector3(btScalar(0.01 * s), 0, -2));
      tip.applyTorque(btVector3(0, 0, 1e-4f));
      w.step(1e-3);
    }
    return tip.getWorldTransform();
  };
  const btTransform a = run(), b = run();
  EXPECT_EQ(a.getOrigin(), b.getOrigin());
  EXPECT_EQ(a.getRotation(), b.getRotation());
}

}  // namespace
}  // namespace softfinger::plugin
