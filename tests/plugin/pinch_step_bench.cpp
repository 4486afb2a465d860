// pinch_step: steps per second of the pinch scene, soft-finger plugin against Bullet's
// own friction in the same run, at 10 and 50 solver iterations. Also counts heap allocations
// per step in steady state (a replaced global operator new; the plugin's Eigen matrices all have
// fixed capacities, so std::vector growth is its only heap path), reported as allocs_per_step.
// pinch_step/jointed_*: the same squeeze with each fingertip (5 g) on a fixed joint to a 50 g
// finger that slides along x on a 6-dof joint to the world, pushed at the finger: the joint
// coupling's path (support chain and grasp block), as in a gripper.
// pinch_step/soft_integrated*: the fingertips on the integrated limit surface; *_sliding: the box
// kept sliding (spinning), so that every friction block is projected every iteration.
// pinch_step/multibody_*: the fingertips as links of fixed-base Featherstone multibodies on
// prismatic joints along x (btMultiBodyDynamicsWorld): MultiBodySoftFingerSolver against Bullet's
// btMultiBodyConstraintSolver with the same friction values, in the same run. Bullet's own arrays
// allocate through btAlignedAlloc, not operator new: both are counted (btAlignedAllocSetCustom).
// pinch_step/crossed_*: a capsule of 20 mm radius (its side a cylinder) crossing the fingertips
// at 90 degrees instead of the box, its patches elliptical Hertz contacts (from_contact) or, in
// the same run, the fingertip's flat-face patches (flat_face): what reading the object's
// curvature and solving Hertz costs a step. *_sliding spins the capsule about the grip axis, so
// that the crossing angle changes and the contact is solved again every step.
// pinch_step/soft_hull: the box as a btConvexHullShape of its 8 corners: the faces found from
// the vertices every step, against pinch_step/soft in the same run.
//
// The scene is the one of sim/pinch_scene.hpp rebuilt here with Bullet and the plugin only (the
// benchmark links softfinger::plugin, not softfinger::sim): a 40 mm, 0.1 kg box squeezed with 5 N
// between two capsule fingertips (R = 10 mm, L = 20 mm, axis y, free along x only), gravity
// off, dt = 1 ms, after 0.2 s of settling, holding the grip without load: Bullet's own friction
// lets the box go under any load in this scene (tests/sim/pinch_creep_test.cpp), and a box
// that has flown away costs nothing to step, which would flatter native. Both solvers stop
// early when Bullet's least-squares residual reaches its threshold (0 by default): the soft
// finger's blocks converge exactly at rest, so at 50 iterations it does fewer than native.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/plugin/multibody_soft_finger_solver.hpp"
#include "softfinger/plugin/soft_finger_solver.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC cannot see that every pointer freed here came from the malloc in operator new below.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Bullet's btAlignedAlloc (its arrays, its pools) counted with operator new.
void* counted_bullet_alloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void bullet_free(void* p) { std::free(p); }
const bool g_bullet_counted = [] {
  btAlignedAllocSetCustom(counted_bullet_alloc, bullet_free);
  return true;
}();

using namespace softfinger;

struct BenchScene {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  btBoxShape box_shape{btVector3(0.02f, 0.02f, 0.02f)};
  btCapsuleShapeZ capsule_shape{0.02f, 0.06f};  // along z, across the fingertips' axis y
  btConvexHullShape hull_shape;                  // the box's 8 corners, no margin (hull scenes)
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btDefaultMotionState states[5];
  std::unique_ptr<btRigidBody> box, tips[2], fingers[2];
  btSphereShape finger_shape{0.005f};
  std::vector<std::unique_ptr<btTypedConstraint>> joints;
  btRigidBody* pushed[2] = {nullptr, nullptr};
  double force = 0, torque = 0;
  double sliding_spin = 0;  // rad/s about the grip axis, set on the box before every step (sliding)

  BenchScene(bool soft, int iterations, bool jointed = false, bool integrated = false,
             const plugin::PatchGeometry* crossed = nullptr, bool hull = false) {
    plugin::FingertipDescription tip;
    tip.axis = {0, 1, 0};
    // Named, as a URDF's fingertips are (after their link), longer than a short string's inline
    // capacity: a message naming a field, built where nothing fails, would show in allocs_per_step.
    tip.name = "pinch_bench_fingertip";
    if (integrated) tip.limit_surface = models::LimitSurfaceKind::integrated;
    const models::PatchLimits patch = models::SoftFingerLaw(tip).patch(5.0, 0.5 * tip.length);  // 5 N grip
    force = 2 * patch.force_limit();
    torque = 2 * patch.moment_limit();
    plugin::SoftFingerSolver* soft_solver = nullptr;
    if (soft) {
      auto s = std::make_unique<plugin::SoftFingerSolver>();
      if (crossed != nullptr) s->set_patch_geometry(*crossed);
      soft_solver = s.get();
      solver = std::move(s);
    } else {
      solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    }
    world = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher, &broadphase, solver.get(), &configuration);
    if (soft_solver) soft_solver->attach(*world);
    world->setGravity(btVector3(0, 0, 0));
    world->getSolverInfo().m_numIterations = iterations;
    box_shape.setMargin(0.0005f);
    for (int i = 0; i < 8 && hull; ++i) {
      btVector3 corner;
      box_shape.getVertex(i, corner);
      hull_shape.addPoint(corner, false);
    }
    hull_shape.setMargin(0);
    hull_shape.recalcLocalAabb();
    btCollisionShape& object_shape = crossed != nullptr ? static_cast<btCollisionShape&>(capsule_shape)
                                     : hull                ? static_cast<btCollisionShape&>(hull_shape)
                                                           : box_shape;
    btVector3 inertia;
    object_shape.calculateLocalInertia(0.1f, inertia);
    box = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.1f, &states[0], &object_shape, inertia));
    box->setActivationState(DISABLE_DEACTIVATION);
    box->setFriction(1);
    world->addRigidBody(box.get());
    const btScalar tip_mass = jointed ? 0.005f : 0.05f;
    tip_shape.calculateLocalInertia(tip_mass, inertia);
    for (int side = 0; side < 2; ++side) {
      const btScalar x = side ? 0.03f : -0.03f;
      states[side + 1].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, 0, 0)));
      tips[side] = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(tip_mass, &states[side + 1], &tip_shape, inertia));
      if (!jointed) {
        tips[side]->setLinearFactor(btVector3(1, 0, 0));
        tips[side]->setAngularFactor(btVector3(0, 0, 0));
      }
      tips[side]->setActivationState(DISABLE_DEACTIVATION);
      world->addRigidBody(tips[side].get());
      pushed[side] = tips[side].get();
      if (jointed) add_finger(side, 2 * x);
      if (soft_solver) {
        soft_solver->register_fingertip(*tips[side], tip);
      } else {
        const btScalar spin = btScalar(patch.pitch * patch.half_width * tip.mu);
        tips[side]->setFriction(btScalar(tip.mu));
        tips[side]->setSpinningFriction(spin);
        tips[side]->setRollingFriction(spin);
      }
    }
    for (int i = 0; i < 200; ++i) step(0.0);
  }
  // A 50 g finger at x, fixed to the fingertip, sliding along x on a 6-dof joint to the world.
  void add_finger(int side, btScalar x) {
    btVector3 inertia;
    finger_shape.calculateLocalInertia(0.05f, inertia);
    states[side + 3].setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, 0, 0)));
    fingers[side] = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(0.05f, &states[side + 3], &finger_shape, inertia));
    fingers[side]->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(fingers[side].get());
    const btTransform tip_from_finger(btQuaternion::getIdentity(), btVector3(-x / 2, 0, 0));
    joints.push_back(std::make_unique<btFixedConstraint>(*fingers[side], *tips[side], tip_from_finger,
                                                         btTransform::getIdentity()));
    auto slide = std::make_unique<btGeneric6DofSpring2Constraint>(
        btTypedConstraint::getFixedBody(), *fingers[side],
        btTransform(btQuaternion::getIdentity(), btVector3(x, 0, 0)), btTransform::getIdentity());
    slide->setLinearLowerLimit(btVector3(1, 0, 0));  // x free (lower > upper), the rest locked
    slide->setLinearUpperLimit(btVector3(-1, 0, 0));
    slide->setAngularLowerLimit(btVector3(0, 0, 0));
    slide->setAngularUpperLimit(btVector3(0, 0, 0));
    joints.push_back(std::move(slide));
    for (std::size_t j = joints.size() - 2; j < joints.size(); ++j) world->addConstraint(joints[j].get(), true);
    pushed[side] = fingers[side].get();
  }
  ~BenchScene() {
    for (auto& j : joints) world->removeConstraint(j.get());
    for (auto& f : fingers)
      if (f) world->removeRigidBody(f.get());
    for (auto& t : tips) world->removeRigidBody(t.get());
    world->removeRigidBody(box.get());
  }
  void step(double s) {
    pushed[0]->applyCentralForce(btVector3(5, 0, 0));
    pushed[1]->applyCentralForce(btVector3(-5, 0, 0));
    const double c = std::cos(M_PI / 4);
    box->applyCentralForce(btVector3(0, 0, btScalar(s * force * c)));
    box->applyTorque(btVector3(btScalar(s * torque * c), 0, 0));
    if (sliding_spin != 0) {
      box->setLinearVelocity(btVector3(0, 0, 0));
      box->setAngularVelocity(btVector3(btScalar(sliding_spin), 0, 0));
    }
    world->stepSimulation(1e-3f, 0, 1e-3f);
  }
};

// Steps the scene in the timed loop after 100 steps of settling, and reports allocations per step
// and where the box is (it must still be between the fingertips, or the steps measured would be
// of an empty scene).
void run_steps(benchmark::State& state, BenchScene& scene) {
  for (int i = 0; i < 100; ++i) scene.step(0.0);  // reach steady state before counting
  const long before = g_allocations.load();
  long steps = 0;
  for (auto _ : state) {
    scene.step(0.0);
    ++steps;
  }
  state.counters["allocs_per_step"] = double(g_allocations.load() - before) / double(steps);
  state.counters["box_offset_mm"] = 1e3 * double(scene.box->getCenterOfMassPosition().length());
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
}

void pinch_step(benchmark::State& state, bool soft, bool jointed = false, bool integrated = false) {
  BenchScene scene(soft, int(state.range(0)), jointed, integrated);
  run_steps(state, scene);
}

// Sliding: the box is set spinning about the grip axis at 5 rad/s before every step, faster than
// the patches can stop in one step (I omega = 1.3e-4 N m s for the 0.1 kg box, 3.3 times the
// pair's torque capacity times dt at 5 N, 4.1e-5 N m s): both patches slide in every iteration,
// so every friction block is projected onto its surface, the integrated surface's Newton solve
// included.
void pinch_sliding(benchmark::State& state, bool integrated) {
  BenchScene scene(true, int(state.range(0)), false, integrated);
  scene.sliding_spin = 5.0;
  run_steps(state, scene);
  state.counters["box_spin_rad_s"] = double(scene.box->getAngularVelocity().x());  // still sliding
}

// The capsule crossing the fingertips, its patches from the contact or flat-face (see the top).
void crossed(benchmark::State& state, plugin::PatchGeometry geometry, double spin) {
  BenchScene scene(true, int(state.range(0)), false, false, &geometry);
  scene.sliding_spin = spin;
  run_steps(state, scene);
}

// The box as a convex hull of its corners: the patches' faces found from the vertices every step
// (docs/model.md section 8, "In the solver"), against the box's in the same run.
void soft_hull(benchmark::State& state) {
  BenchScene scene(true, int(state.range(0)), false, false, nullptr, true);
  run_steps(state, scene);
}

void soft(benchmark::State& state) { pinch_step(state, true); }
void native(benchmark::State& state) { pinch_step(state, false); }

void jointed_soft(benchmark::State& state) { pinch_step(state, true, true); }
// The fingertips on the integrated limit surface (its stick test every iteration) instead of the
// ellipse, in the same run.
void soft_integrated(benchmark::State& state) { pinch_step(state, true, false, true); }
void jointed_native(benchmark::State& state) { pinch_step(state, false, true); }
void soft_sliding(benchmark::State& state) { pinch_sliding(state, false); }
void soft_integrated_sliding(benchmark::State& state) { pinch_sliding(state, true); }

// The pinch with multibody fingers (see the top).
struct MultiBodyBenchScene {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  btBoxShape box_shape{btVector3(0.02f, 0.02f, 0.02f)};
  btCapsuleShape tip_shape{0.01f, 0.02f};
  btDefaultMotionState box_state;
  std::unique_ptr<btRigidBody> box;
  std::unique_ptr<btMultiBody> fingers[2];
  std::unique_ptr<btMultiBodyLinkCollider> colliders[2];

  MultiBodyBenchScene(bool soft, int iterations) {
    plugin::FingertipDescription tip;
    tip.axis = {0, 1, 0};
    tip.name = "pinch_bench_fingertip";
    const models::PatchLimits patch = models::SoftFingerLaw(tip).patch(5.0, 0.5 * tip.length);
    plugin::MultiBodySoftFingerSolver* soft_solver = nullptr;
    if (soft) {
      auto s = std::make_unique<plugin::MultiBodySoftFingerSolver>();
      soft_solver = s.get();
      solver = std::move(s);
    } else {
      solver = std::make_unique<btMultiBodyConstraintSolver>();
    }
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, solver.get(), &configuration);
    if (soft_solver) soft_solver->attach(*world);
    world->setGravity(btVector3(0, 0, 0));
    world->getSolverInfo().m_numIterations = iterations;
    box_shape.setMargin(0.0005f);
    btVector3 inertia;
    box_shape.calculateLocalInertia(0.1f, inertia);
    box = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.1f, &box_state, &box_shape, inertia));
    box->setActivationState(DISABLE_DEACTIVATION);
    box->setFriction(1);
    world->addRigidBody(box.get());
    tip_shape.calculateLocalInertia(0.05f, inertia);
    for (int side = 0; side < 2; ++side) {
      const btScalar x = side ? 0.03f : -0.03f;
      fingers[side] = std::make_unique<btMultiBody>(1, 1.0f, btVector3(1, 1, 1), true, false);
      fingers[side]->setBasePos(btVector3(x, 0, 0));
      fingers[side]->setupPrismatic(0, 0.05f, inertia, -1, btQuaternion::getIdentity(), btVector3(1, 0, 0),
                                    btVector3(0, 0, 0), btVector3(0, 0, 0), true);
      fingers[side]->finalizeMultiDof();
      fingers[side]->setLinearDamping(0);
      fingers[side]->setAngularDamping(0);
      colliders[side] = std::make_unique<btMultiBodyLinkCollider>(fingers[side].get(), 0);
      colliders[side]->setCollisionShape(&tip_shape);
      colliders[side]->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, 0, 0)));
      colliders[side]->setActivationState(DISABLE_DEACTIVATION);
      fingers[side]->getLink(0).m_collider = colliders[side].get();
      world->addMultiBody(fingers[side].get());
      world->addCollisionObject(colliders[side].get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      if (soft_solver) {
        soft_solver->register_fingertip(*colliders[side], tip);
      } else {
        const btScalar spin = btScalar(patch.pitch * patch.half_width * tip.mu);
        colliders[side]->setFriction(btScalar(tip.mu));
        colliders[side]->setSpinningFriction(spin);
        colliders[side]->setRollingFriction(spin);
      }
    }
    for (int i = 0; i < 200; ++i) step(0.0);
  }
  ~MultiBodyBenchScene() {
    for (int side = 0; side < 2; ++side) {
      world->removeCollisionObject(colliders[side].get());
      world->removeMultiBody(fingers[side].get());
    }
    world->removeRigidBody(box.get());
  }
  void step(double) {
    fingers[0]->addJointTorque(0, 5);
    fingers[1]->addJointTorque(0, -5);
    world->stepSimulation(1e-3f, 0, 1e-3f);
  }
};

void multibody(benchmark::State& state, bool soft) {
  MultiBodyBenchScene scene(soft, int(state.range(0)));
  for (int i = 0; i < 100; ++i) scene.step(0.0);
  const long before = g_allocations.load();
  long steps = 0;
  for (auto _ : state) {
    scene.step(0.0);
    ++steps;
  }
  state.counters["allocs_per_step"] = double(g_allocations.load() - before) / double(steps);
  state.counters["box_offset_mm"] = 1e3 * double(scene.box->getCenterOfMassPosition().length());
}
void multibody_soft(benchmark::State& state) { multibody(state, true); }
void multibody_native(benchmark::State& state) { multibody(state, false); }

BENCHMARK(soft)->Name("pinch_step/soft")->Arg(10)->Arg(50);
BENCHMARK(native)->Name("pinch_step/native")->Arg(10)->Arg(50);
BENCHMARK(multibody_soft)->Name("pinch_step/multibody_soft")->Arg(10);
BENCHMARK(multibody_native)->Name("pinch_step/multibody_native")->Arg(10);
BENCHMARK(soft_hull)->Name("pinch_step/soft_hull")->Arg(10);
BENCHMARK(jointed_soft)->Name("pinch_step/jointed_soft")->Arg(10);
BENCHMARK(soft_integrated)->Name("pinch_step/soft_integrated")->Arg(10);
BENCHMARK(jointed_native)->Name("pinch_step/jointed_native")->Arg(10);
BENCHMARK(soft_sliding)->Name("pinch_step/soft_sliding")->Arg(10);
BENCHMARK(soft_integrated_sliding)->Name("pinch_step/soft_integrated_sliding")->Arg(10);
BENCHMARK_CAPTURE(crossed, from_contact, plugin::PatchGeometry::from_contact, 0.0)
    ->Name("pinch_step/crossed_from_contact")->Arg(10);
BENCHMARK_CAPTURE(crossed, flat_face, plugin::PatchGeometry::flat_face, 0.0)->Name("pinch_step/crossed_flat_face")->Arg(10);
BENCHMARK_CAPTURE(crossed, from_contact_sliding, plugin::PatchGeometry::from_contact, 5.0)
    ->Name("pinch_step/crossed_from_contact_sliding")->Arg(10);
BENCHMARK_CAPTURE(crossed, flat_face_sliding, plugin::PatchGeometry::flat_face, 5.0)
    ->Name("pinch_step/crossed_flat_face_sliding")->Arg(10);

}  // namespace
