// URDF loader (sim/urdf/src/urdf_loader.cpp, urdf_extension.cpp) and the gripper handle: every model in
// urdf/ loads into Bullet with the structure its file describes, joints move about the right axes
// within their limits, effort drives apply their setpoint, and bad files give messages naming the
// file, the link or joint and the problem. Bad files live in tests/data/urdf/.
#include <btBulletDynamicsCommon.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <iterator>
#include <fstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include "softfinger/plugin/soft_finger_solver.hpp"
#include "softfinger/sim/gripper_handle.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim {
namespace {

using ::testing::HasSubstr;

const std::string kUrdfDir = SOFTFINGER_URDF_DIR;
const std::string kBadDir = std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf";
constexpr double kGravity = 9.81;
constexpr double kDt = 1.0 / 1000.0;  // s; one substep per call so kinematic velocities are exact

// A plain Bullet world (Bullet's own solver unless a test swaps in the plugin's).
struct World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  double dt;

  explicit World(int solver_iterations = 10, double time_step = kDt)  // 10: Bullet's default
      : dt(time_step) {
    world.setGravity(btVector3(0, 0, btScalar(-kGravity)));
    world.getSolverInfo().m_numIterations = solver_iterations;
  }
  void step(int steps) {
    for (int i = 0; i < steps; ++i) world.stepSimulation(btScalar(dt), 0, btScalar(dt));
  }
};

UrdfLoadOptions fixed_at(const btVector3& origin) {
  UrdfLoadOptions options;
  options.fixed_base = true;
  options.base_pose = btTransform(btQuaternion::getIdentity(), origin);
  return options;
}

// The message of the std::invalid_argument that loading `path` throws ("" and a failure if none).
std::string load_error(const std::string& path,
                       const UrdfLoadOptions& options = fixed_at({0, 0, 0})) {
  World w;
  try {
    UrdfModel::load(path, w.world, options);
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(w.world.getNumCollisionObjects(), 0) << "a failed load must leave the world empty";
    return e.what();
  }
  ADD_FAILURE() << path << " loaded but should not have";
  return "";
}

// Total contact force (normal and friction, N, world) between two bodies in the last step.
btVector3 contact_force(btDiscreteDynamicsWorld& world, const btCollisionObject* a,
                        const btCollisionObject* b, double dt = kDt) {
  btVector3 impulse(0, 0, 0);
  btDispatcher* dispatcher = world.getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const bool pair =
        (m->getBody0() == a && m->getBody1() == b) || (m->getBody0() == b && m->getBody1() == a);
    if (!pair) continue;
    // Bullet's normal points towards body 0 and the impulses act on body 0 along it; report the
    // force on `b`.
    const btScalar sign = m->getBody0() == b ? 1 : -1;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      const btManifoldPoint& p = m->getContactPoint(j);
      impulse += sign * (p.m_normalWorldOnB * p.getAppliedImpulse() +
                         p.m_lateralFrictionDir1 * p.m_appliedImpulseLateral1 +
                         p.m_lateralFrictionDir2 * p.m_appliedImpulseLateral2);
    }
  }
  return impulse / btScalar(dt);
}

// ---- every file in urdf/ -----------------------------------------------------------------------

TEST(UrdfLoader, EveryModelInUrdfDirLoads) {
  std::set<std::string> loaded;
  for (const auto& entry : std::filesystem::directory_iterator(kUrdfDir)) {
    if (entry.path().extension() != ".urdf") continue;
    const std::string file = entry.path().filename().string();
    World w;
    // Grippers have kinematic wrists and need a fixed base; objects are free bodies.
    UrdfLoadOptions options;
    options.fixed_base = file.rfind("gripper_", 0) == 0;
    const UrdfModel model = UrdfModel::load(entry.path().string(), w.world, options);
    EXPECT_EQ(w.world.getNumCollisionObjects(), int(model.link_names().size())) << file;
    w.step(10);
    for (const auto& link : model.link_names()) {
      const btVector3 p = model.body(link).getWorldTransform().getOrigin();
      EXPECT_TRUE(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))
          << file << " " << link;
    }
    loaded.insert(file);
  }
  // The five models shipped, so that an empty or renamed urdf/ cannot pass.
  for (const char* file : {"gripper_hemicylinder.urdf", "gripper_hemisphere.urdf", "box.urdf",
                           "cylinder.urdf", "bar.urdf"})
    EXPECT_EQ(loaded.count(file), 1u) << file;
}

TEST(UrdfLoader, GripperStructureAndFingertipParameters) {
  for (const char* file : {"gripper_hemicylinder.urdf", "gripper_hemisphere.urdf"}) {
    World w;
    const UrdfModel gripper =
        UrdfModel::load(kUrdfDir + "/" + file, w.world, fixed_at({0, 0, 0.3}));
    EXPECT_EQ(gripper.joint_drive("lift"), JointDrive::kinematic);
    EXPECT_EQ(gripper.joint_drive("wrist_pitch"), JointDrive::kinematic);
    EXPECT_EQ(gripper.joint_drive("left_finger"), JointDrive::effort);
    EXPECT_EQ(gripper.joint_type("left_tip_joint"), JointType::fixed);
    // Kinematic wrist (no constraint), dynamic fingers held by constraints.
    EXPECT_TRUE(gripper.body("palm").isKinematicObject());
    EXPECT_TRUE(gripper.body("lift_link").isKinematicObject());
    EXPECT_FALSE(gripper.body("left_finger_link").isStaticOrKinematicObject());
    EXPECT_EQ(gripper.constraint("wrist_roll"), nullptr);
    ASSERT_NE(gripper.constraint("left_finger"), nullptr);
    ASSERT_NE(gripper.constraint("right_tip_joint"), nullptr);
    // The finger's mass and principal inertia as written in the file (0.0432 kg aluminium box).
    const btRigidBody& finger = gripper.body("left_finger_link");
    EXPECT_NEAR(1.0 / finger.getInvMass(), 0.0432, 1e-7);  // float storage of the mass
    EXPECT_NEAR(1.0 / finger.getInvInertiaDiagLocal().x(), 2.3400e-5, 1e-10);

    ASSERT_EQ(gripper.fingertips().size(), 2u);
    const bool cylinder = std::string(file) == "gripper_hemicylinder.urdf";
    for (const auto& tip : gripper.fingertips()) {
      const plugin::FingertipDescription& d = tip.description;
      EXPECT_EQ(tip.body, &gripper.body(tip.link));
      EXPECT_EQ(d.name, tip.link);
      EXPECT_EQ(d.shape, cylinder ? models::FingertipShape::hemicylinder
                                  : models::FingertipShape::hemisphere);
      EXPECT_DOUBLE_EQ(d.radius, 0.01);
      EXPECT_DOUBLE_EQ(d.mu, 0.8);
      EXPECT_DOUBLE_EQ(d.k, 2.0);
      EXPECT_EQ(d.contact_size.kind, plugin::ContactSizeSpec::Kind::hertz);
      EXPECT_DOUBLE_EQ(d.contact_size.modulus, 1.0e6);
      EXPECT_DOUBLE_EQ(d.contact_size.poisson, 0.5);
      EXPECT_NEAR(tip.body->getFriction(), 0.8, 1e-7);  // Bullet's fallback friction is mu
      if (cylinder) {
        EXPECT_DOUBLE_EQ(d.length, 0.02);
        // The approach axis: world z with the wrist at rest, whatever the finger's rotation.
        const btVector3 axis_world =
            tip.body->getWorldTransform().getBasis() *
            btVector3(btScalar(d.axis[0]), btScalar(d.axis[1]), btScalar(d.axis[2]));
        EXPECT_NEAR(axis_world.z(), 1.0, 1e-6);
      }
    }
  }
}

TEST(UrdfLoader, OpenGripperPlacesFingertipsAt70mmEitherSideOfTheGripPoint) {
  World w;
  const btVector3 base(0.1f, -0.2f, 0.3f);
  const UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemicylinder.urdf", w.world, fixed_at(base));
  // float positions: 1e-6 m is a few ulps at 0.3 m.
  const btVector3 left = gripper.link_world_transform("left_fingertip").getOrigin() - base;
  const btVector3 right = gripper.link_world_transform("right_fingertip").getOrigin() - base;
  EXPECT_NEAR(left.x(), 0.0, 1e-6);
  EXPECT_NEAR(left.y(), 0.07, 1e-6);
  EXPECT_NEAR(left.z(), 0.0, 1e-6);
  EXPECT_NEAR(right.y(), -0.07, 1e-6);
  EXPECT_NEAR(gripper.joint_position("left_finger"), 0.0, 1e-6);
}

TEST(UrdfLoader, CentreOfMassOverrideMovesTheBarsCentreOfMass) {
  for (const double offset : {0.05, 0.08, -0.03}) {
    World w;
    UrdfLoadOptions options;
    if (offset != 0.05) options.centre_of_mass["bar"] = {offset, 0.0, 0.0};  // 0.05: the file's own
    const UrdfModel bar = UrdfModel::load(kUrdfDir + "/bar.urdf", w.world, options);
    const btVector3 com = bar.body("bar").getCenterOfMassPosition();
    EXPECT_NEAR(com.x(), offset, 1e-7) << offset;
    // The link frame (the grip point) stays at the origin and the geometry with it: the collision
    // box (a compound child offset by -com) is still centred there, 300 mm long.
    EXPECT_NEAR(bar.link_world_transform("bar").getOrigin().length(), 0.0, 1e-7);
    btVector3 low, high;
    bar.body("bar").getAabb(low, high);
    EXPECT_NEAR((low.x() + high.x()) / 2, 0.0, 1e-6);
    EXPECT_GE(high.x() - low.x(), 0.30 - 1e-6);
    EXPECT_LE(high.x() - low.x(), 0.30 + 0.01);  // plus Bullet's collision margins (mm)
  }
}

// ---- joints ------------------------------------------------------------------------------------

// Pendulum of tests/data/urdf/pendulum.urdf: bob m = 0.5 kg at L = 0.2 m along +y from a hinge
// about x; I about the hinge = 8e-5 + m L^2.
constexpr double kBobMass = 0.5;
constexpr double kArm = 0.2;
constexpr double kPivotInertia = 8e-5 + kBobMass * kArm * kArm;

TEST(UrdfLoader, PassiveRevoluteJointFallsOntoItsLowerLimitAboutItsAxis) {
  // 100 solver iterations: resting on its limit, the bob leaves Bullet's unconverged solve a
  // steady error that shrinks as 1/iterations (5 mrad and 0.4 mm stretch at 10, 0.4 mrad and
  // 0.04 mm at 100); the tolerances below are about twice that, far below the 1 rad or 0.1 m a
  // wrong axis, sign or frame would give.
  World w(100);
  const UrdfModel pendulum =
      UrdfModel::load(kBadDir + "/pendulum.urdf", w.world, fixed_at({0, 0, 1}));
  w.step(3000);
  EXPECT_NEAR(pendulum.joint_position("hinge"), -0.5, 1e-3);
  // Rotation about +x by -0.5 takes the bob from (0, L, 0) to (0, L cos 0.5, -L sin 0.5).
  const btVector3 bob = pendulum.body("bob").getCenterOfMassPosition() - btVector3(0, 0, 1);
  EXPECT_NEAR(bob.x(), 0.0, 1e-6);  // nothing acts along x: float rounding only
  EXPECT_NEAR(bob.y(), kArm * std::cos(0.5), 2e-4);
  EXPECT_NEAR(bob.z(), -kArm * std::sin(0.5), 2e-4);
}

// Self-collision off (the default): a model's links never collide with each other, and collide
// with every other model's. Two overlapping bobs of one model stay put; two pendulums loaded
// overlapping the same way push each other's bob away (centres 10 mm apart along z, across the
// hinges' axis x, so that a contact would turn them). (The loader gives each model a collision-filter
// bit; the same holds with any number of links.)
TEST(UrdfLoader, LinksOfOneModelIgnoreEachOtherAndCollideWithOtherModels) {
  std::ifstream in(kBadDir + "/pendulum.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string twin = R"(  <joint name="hinge2" type="revolute">
    <parent link="base"/><child link="bob2"/><origin xyz="0 0 0.01"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="2" velocity="10"/>
  </joint>
  <link name="bob2">
    <inertial><origin xyz="0 0.2 0"/><mass value="0.5"/><inertia ixx="8e-5" ixy="0" ixz="0" iyy="8e-5" iyz="0" izz="8e-5"/></inertial>
    <collision><origin xyz="0 0.2 0"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
)";
  urdf.insert(urdf.rfind("</robot>"), twin);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("softfinger-two-bobs-" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(path) << urdf;
  {
    World w;
    w.world.setGravity(btVector3(0, 0, 0));
    const UrdfModel one = UrdfModel::load(path.string(), w.world, fixed_at({0, 0, 1}));
    w.step(100);
    EXPECT_NEAR(one.joint_position("hinge"), 0.0, 1e-9);
    EXPECT_NEAR(one.joint_position("hinge2"), 0.0, 1e-9);
  }
  std::filesystem::remove(path);
  World w;
  w.world.setGravity(btVector3(0, 0, 0));
  const UrdfModel first = UrdfModel::load(kBadDir + "/pendulum.urdf", w.world, fixed_at({0, 0, 1}));
  const UrdfModel second = UrdfModel::load(kBadDir + "/pendulum.urdf", w.world, fixed_at({0, 0, 1.01}));
  w.step(100);
  // The overlapping bobs (20 mm radius, centres 10 mm apart along z, across the hinges' axis x)
  // are pushed apart along their circles: they turn by far more than the 1e-9 above.
  EXPECT_GT(std::abs(first.joint_position("hinge")) + std::abs(second.joint_position("hinge")), 1e-3);
}

// Angular velocity after 40 ms from rest: (tau - m g L) / I * t while cos(theta) stays near 1.
double pendulum_spin_after_40ms(double torque) {
  World w;
  UrdfModel pendulum = UrdfModel::load(kBadDir + "/pendulum.urdf", w.world, fixed_at({0, 0, 1}));
  pendulum.set_joint_effort("hinge", torque);
  w.step(40);
  return pendulum.body("bob").getAngularVelocity().x();
}

TEST(UrdfLoader, EffortDrivenRevoluteJointAppliesItsTorqueSetpoint) {
  const double weight_torque = kBobMass * kGravity * kArm;  // 0.981 N m at theta = 0
  for (const double factor : {1.5, 0.5, 0.0}) {
    const double torque = factor * weight_torque;
    const double expected = (torque - weight_torque) / kPivotInertia * 0.040;
    // 2 %: in 40 ms theta reaches about 0.04 rad, cos(theta) = 0.9992 changes the gravity torque by
    // 0.08 % of m g L, i.e. up to 0.2 % of the net torque at factor 0.5 and 1.5; the rest is the
    // hinge's locked rows (ERP) and the symplectic Euler step, both well under 1 %.
    EXPECT_NEAR(pendulum_spin_after_40ms(torque), expected, 0.02 * std::abs(expected)) << factor;
  }
}

TEST(UrdfLoader, EffortDrivenFingersCloseToTheirLimitAndOpenAgain) {
  World w;
  UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemisphere.urdf", w.world, fixed_at({0, 0, 0.5}));
  GripperHandle handle(gripper);
  handle.set_grip_force(5.0);
  w.step(2000);  // 0.058 m at the motor's 0.05 m/s takes 1.16 s
  // On the upper limit within its ERP-level error (sub-millimetre at 5 N).
  EXPECT_NEAR(handle.finger_position(FingerSide::left), 0.058, 5e-4);
  EXPECT_NEAR(handle.finger_position(FingerSide::right), 0.058, 5e-4);
  // Closed: the fingertip surfaces 4 mm apart along the grip axis (world y).
  const double gap = gripper.link_world_transform("left_fingertip").getOrigin().y() -
                     gripper.link_world_transform("right_fingertip").getOrigin().y() - 2 * 0.01;
  EXPECT_NEAR(gap, 0.004, 1e-3);
  handle.open(5.0);
  w.step(2000);
  EXPECT_NEAR(handle.finger_position(FingerSide::left), 0.0, 5e-4);
  EXPECT_NEAR(handle.finger_position(FingerSide::right), 0.0, 5e-4);
}

// ---- the grip force is the setpoint ------------------------------------------------------------

// Fingertips close on a box (bolted to the world, or free in a world without gravity); the force
// each fingertip puts on the box along the grip axis (world y, from the fingertip into the box),
// averaged over 1 s after `settle_s` of closing (35 mm at 0.05 m/s) and settling, and the largest
// deviation of a single step's force from the setpoint in that second.
struct GripForce {
  std::array<double, 2> mean = {0.0, 0.0};  // {left, right}
  double largest_step_deviation = 0.0;
};
GripForce grip_force(const std::string& gripper_file, double setpoint, bool fixed_box,
                     bool coupled, int solver_iterations = 10, double dt = kDt,
                     double settle_s = 1.0) {
  World w(solver_iterations, dt);
  if (!fixed_box) {
    w.world.setGravity(btVector3(0, 0, 0));
    // Bullet's default single friction direction per point leaves the other tangent frictionless,
    // and a squeezed free box would squirt out along it.
    w.world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  }
  const btVector3 grip_point(0, 0, 0.3f);
  UrdfModel gripper = UrdfModel::load(kUrdfDir + "/" + gripper_file, w.world, fixed_at(grip_point));
  UrdfLoadOptions box_options = fixed_at(grip_point);
  box_options.fixed_base = fixed_box;
  UrdfModel box = UrdfModel::load(kUrdfDir + "/box.urdf", w.world, box_options);
  // A free box may translate but not turn: Bullet's own point contacts have no torsion about the
  // grip axis, so an impact would set it spinning (the very defect the plugin exists for).
  box.body("box").setAngularFactor(0);
  GripperHandle handle(gripper);
  handle.set_finger_coupling(coupled);
  handle.set_grip_force(setpoint);
  const int steps_per_second = int(std::lround(1.0 / dt));
  w.step(int(std::lround(settle_s / dt)));
  GripForce result;
  for (int i = 0; i < steps_per_second; ++i) {
    w.step(1);
    const double left =
        -contact_force(w.world, handle.fingertip(FingerSide::left).body, &box.body("box"), dt).y();
    const double right =
        contact_force(w.world, handle.fingertip(FingerSide::right).body, &box.body("box"), dt).y();
    result.mean[0] += left / steps_per_second;
    result.mean[1] += right / steps_per_second;
    result.largest_step_deviation =
        std::max({result.largest_step_deviation, std::abs(left - setpoint),
                  std::abs(right - setpoint)});
  }
  return result;
}

std::array<double, 2> mean_grip_force(const std::string& gripper_file, double setpoint,
                                      bool fixed_box, bool coupled) {
  return grip_force(gripper_file, setpoint, fixed_box, coupled).mean;
}

// Along the grip axis only the motor (exactly setpoint * dt per step while the finger is blocked:
// the effort drive's row has bounds lo = hi = setpoint * dt), the contact and, when on, the coupling act on a
// finger with its fingertip. So the mean contact force is set by impulse balance, up to the
// finger's momentum change over the window divided by it: the residual vibration (< 3e-4 m/s on
// 0.05 kg) bounds that by 3e-5 N; float sums of 1000 impulses add ~1e-6 relative.
double grip_tolerance(double setpoint) { return 5e-5 + 1e-5 * setpoint; }

TEST(GripperHandle, EachFingertipPressesWithTheGripForceOnAFixedObject) {
  for (const char* file : {"gripper_hemicylinder.urdf", "gripper_hemisphere.urdf"}) {
    for (const double setpoint : {0.5, 5.0, 20.0}) {
      // Uncoupled: each finger balances its own motor.
      const auto [left, right] = mean_grip_force(file, setpoint, /*fixed_box=*/true, false);
      EXPECT_NEAR(left, setpoint, grip_tolerance(setpoint)) << file << " " << setpoint << " N";
      EXPECT_NEAR(right, setpoint, grip_tolerance(setpoint)) << file << " " << setpoint << " N";
      // Coupled: the coupling pushes both fingers the same way along the grip axis (reacted by
      // the palm), so only the two fingers' mean is determined.
      const auto [left_c, right_c] = mean_grip_force(file, setpoint, true, /*coupled=*/true);
      EXPECT_NEAR((left_c + right_c) / 2, setpoint, grip_tolerance(setpoint)) << file << " coupled";
    }
  }
}

TEST(GripperHandle, EachFingertipPressesWithTheGripForceOnAFreeObjectWhenCoupled) {
  for (const char* file : {"gripper_hemicylinder.urdf", "gripper_hemisphere.urdf"}) {
    // Not 0.5 N: there Bullet's own cylinder-box contact makes the free box rattle between the
    // fingertips for seconds after the impact (1 to 3 mm penetration, pushed out again faster
    // than 0.5 N re-closes), so no steady grasp exists to measure; the fixed box covers 0.5 N.
    for (const double setpoint : {5.0, 20.0}) {
      // The free box balances the two contacts (N_left = N_right); each finger balances motor,
      // contact and coupling, so the coupling carries nothing and each contact is the setpoint.
      const auto [left, right] = mean_grip_force(file, setpoint, /*fixed_box=*/false, true);
      EXPECT_NEAR(left, setpoint, grip_tolerance(setpoint)) << file << " " << setpoint << " N";
      EXPECT_NEAR(right, setpoint, grip_tolerance(setpoint)) << file << " " << setpoint << " N";
    }
  }
}

// At Bullet's default 10 iterations and the largest common step (1/240 s) too: the effort is
// delivered by a row whose impulse bounds are both setpoint * dt, so the mean, and each step's
// force, follow from impulse balance alone and do not depend on how far the solver converges.
// 2 s of settling: at 20 N and 1/240 s, Bullet's own solver passes the finger's push through the
// fixed joint to the light fingertip only partly in 10 iterations, the fingertip sinks about
// 10 mm into the box on impact and split impulse takes 0.3 s to push it out again.
TEST(GripperHandle, TheGripForceIsTheSetpointAtEveryStepAtTenIterationsAndLargeSteps) {
  for (const double dt : {1.0 / 240, 1.0 / 500}) {
    for (const double setpoint : {4.0, 20.0}) {
      const GripForce f = grip_force("gripper_hemisphere.urdf", setpoint, /*fixed_box=*/true,
                                     /*coupled=*/false, 10, dt, /*settle_s=*/2.0);
      EXPECT_NEAR(f.mean[0], setpoint, grip_tolerance(setpoint)) << setpoint << " N, dt " << dt;
      EXPECT_NEAR(f.mean[1], setpoint, grip_tolerance(setpoint)) << setpoint << " N, dt " << dt;
      // Measured: every step within 1.4e-5 N.
      EXPECT_LT(f.largest_step_deviation, grip_tolerance(setpoint)) << setpoint << " N, dt " << dt;
    }
  }
}

// Through free space the drive moves at <limit velocity> (0.05 m/s), from the first step after it
// is switched on or reversed: then and while the joint moves at half the limit or more, its speed
// row brakes the effort (20 N on 50 g would otherwise reach 1.7 m/s in one 1/240 s step).
TEST(UrdfLoader, AnEffortDriveMovesAtItsVelocityLimitFromTheFirstStep) {
  constexpr double kLimit = 0.05;  // <limit velocity> of the fingers, m/s
  World w(10, 1.0 / 240);
  UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemisphere.urdf", w.world, fixed_at({0, 0, 0.5}));
  GripperHandle handle(gripper);
  handle.set_finger_coupling(false);
  // {slowest, fastest} finger speed along +q over `steps` steps.
  const auto speed_range = [&](int steps) {
    double previous = handle.finger_position(FingerSide::left);
    std::array<double, 2> range = {std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity()};
    for (int step = 0; step < steps; ++step) {
      w.step(1);
      const double position = handle.finger_position(FingerSide::left);
      const double speed = (position - previous) / w.dt;
      previous = position;
      range = {std::min(range[0], speed), std::max(range[1], speed)};
    }
    return range;
  };
  handle.set_grip_force(20.0);
  const auto closing = speed_range(240);  // 1 s: 50 mm of the 58 mm stroke
  handle.open(20.0);
  const auto opening = speed_range(240);
  // Measured within 3.6e-5 relative (float positions differenced over one step); the velocity
  // motor bounded by the effort overshot by 3.3e-3.
  EXPECT_NEAR(closing[0], kLimit, 2e-4 * kLimit);
  EXPECT_NEAR(closing[1], kLimit, 2e-4 * kLimit);
  EXPECT_NEAR(opening[0], -kLimit, 2e-4 * kLimit);
  EXPECT_NEAR(opening[1], -kLimit, 2e-4 * kLimit);
}

// ---- the coupled fingers (right_finger mimics left_finger) ------------------------------------

// A free box between the fingers, no gravity (only the fingers act on it), closed on with 5 N;
// returns the box's y (m) after `kick` (m/s along y) and 0.5 s more.
double box_offset_after_grasp(double start_y, double kick) {
  World w;
  w.world.setGravity(btVector3(0, 0, 0));
  const btVector3 grip_point(0, 0, 0.3f);
  UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemisphere.urdf", w.world, fixed_at(grip_point));
  UrdfLoadOptions free_box;
  free_box.base_pose.setOrigin(grip_point + btVector3(0, btScalar(start_y), 0));
  UrdfModel box = UrdfModel::load(kUrdfDir + "/box.urdf", w.world, free_box);
  GripperHandle handle(gripper);
  handle.set_grip_force(5.0);
  w.step(1000);
  box.body("box").setLinearVelocity(btVector3(0, btScalar(kick), 0));
  w.step(500);
  EXPECT_NEAR(handle.finger_position(FingerSide::left), handle.finger_position(FingerSide::right),
              1e-4);  // the coupling row's ERP-level error
  return box.body("box").getCenterOfMassPosition().y() - grip_point.y();
}

TEST(GripperHandle, CoupledFingersCentreAnOffCentreObject) {
  // Starts 5 mm towards the left finger, which touches it first; the fingers keep equal
  // openings, so the grasp ends centred. 0.2 mm: the two contacts' penetrations differ by the
  // coupling's residual error, well under a millimetre.
  EXPECT_NEAR(box_offset_after_grasp(0.005, 0.0), 0.0, 2e-4);
}

TEST(GripperHandle, CoupledFingersStopAGraspDriftingAlongTheGripAxis) {
  // With two independent force-controlled fingers a kicked grasp keeps moving (0.02 m/s for
  // 0.5 s is 10 mm); the coupling stops it within the impact, leaving well under 1 mm.
  EXPECT_NEAR(box_offset_after_grasp(0.0, 0.02), 0.0, 1e-3);
}

// ---- the kinematic wrist -----------------------------------------------------------------------

TEST(GripperHandle, WristFollowsLiftRollAndPitchAndTheFingersFollowTheWrist) {
  World w;
  const btVector3 base(0, 0, 0.3f);
  UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemicylinder.urdf", w.world, fixed_at(base));
  GripperHandle handle(gripper);
  // Passive fingers would slide along their joints as the wrist accelerates: hold them open.
  handle.open(1.0);
  const double lift = 0.1, roll = 0.3, pitch = -0.4;
  // Ramp over 0.5 s so that the fingers follow without a jolt.
  const int ramp = 500;
  for (int i = 1; i <= ramp; ++i) {
    const double s = double(i) / ramp;
    handle.set_lift(s * lift);
    handle.set_wrist_angles(s * roll, s * pitch);
    w.step(1);
  }
  w.step(500);
  EXPECT_DOUBLE_EQ(handle.lift(), lift);
  EXPECT_DOUBLE_EQ(handle.wrist_angles()[0], roll);
  EXPECT_DOUBLE_EQ(handle.wrist_angles()[1], pitch);
  // Palm frame = base * Tz(lift) * Rz(roll) * Ry(pitch) (lift, roll, pitch in that order).
  const btTransform expected_palm =
      btTransform(btQuaternion::getIdentity(), base + btVector3(0, 0, btScalar(lift))) *
      btTransform(btQuaternion(btVector3(0, 0, 1), btScalar(roll))) *
      btTransform(btQuaternion(btVector3(0, 1, 0), btScalar(pitch)));
  const btTransform palm = gripper.link_world_transform("palm");
  EXPECT_NEAR((palm.getOrigin() - expected_palm.getOrigin()).length(), 0.0, 1e-6);
  EXPECT_NEAR(palm.getRotation().angleShortestPath(expected_palm.getRotation()), 0.0, 1e-5);
  // The open fingertips sit 70 mm either side on the rotated grip axis (palm y); the constraint
  // chain under gravity sags by the locked rows' ERP error, far below 0.5 mm.
  const btVector3 left = gripper.link_world_transform("left_fingertip").getOrigin();
  EXPECT_NEAR((left - expected_palm * btVector3(0, 0.07f, 0)).length(), 0.0, 5e-4);
}

// ---- registration with the plugin --------------------------------------------------------------

TEST(UrdfLoader, RegisterFingertipsHandsBothFingertipsToTheSolver) {
  World w;
  plugin::SoftFingerSolver solver;
  solver.attach(w.world);
  const UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemicylinder.urdf", w.world, fixed_at({0, 0, 0.3}));
  gripper.register_fingertips(solver);
  EXPECT_EQ(solver.fingertip_count(), 2);
  const plugin::FingertipDescription* left =
      solver.fingertip_description(gripper.body("left_fingertip"));
  ASSERT_NE(left, nullptr);
  EXPECT_EQ(left->name, "left_fingertip");
  EXPECT_EQ(solver.fingertip_description(gripper.body("palm")), nullptr);
  w.world.setConstraintSolver(&w.solver);
}

TEST(UrdfLoader, MeasuredFitAndInfiniteShapeFactorAreRead) {
  World w;
  const UrdfModel model = UrdfModel::load(kBadDir + "/fingertip_fit.urdf", w.world);
  const plugin::FingertipDescription& d = model.fingertip("tip").description;
  EXPECT_EQ(d.contact_size.kind, plugin::ContactSizeSpec::Kind::fit);
  EXPECT_DOUBLE_EQ(d.contact_size.c, 0.0039);
  EXPECT_DOUBLE_EQ(d.contact_size.gamma, 0.2569);
  EXPECT_TRUE(std::isinf(d.k));
  EXPECT_DOUBLE_EQ(d.mu, 0.6);
}

TEST(UrdfLoader, LimitSurfaceIsTheEllipseUnlessTheFingertipSaysIntegrated) {
  World w;
  const UrdfModel integrated = UrdfModel::load(kBadDir + "/fingertip_integrated.urdf", w.world);
  EXPECT_EQ(integrated.fingertip("tip").description.limit_surface, models::LimitSurfaceKind::integrated);
  World w2;
  const UrdfModel fit = UrdfModel::load(kBadDir + "/fingertip_fit.urdf", w2.world);
  EXPECT_EQ(fit.fingertip("tip").description.limit_surface, models::LimitSurfaceKind::ellipse);
}

// ---- bad input ---------------------------------------------------------------------------------

struct BadFile {
  const char* file;
  std::vector<const char*> expected;  // substrings of the message, besides the file's path
};

class BadUrdf : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadUrdf, GivesAMessageNamingFileAndProblem) {
  const std::string path = kBadDir + "/" + GetParam().file;
  const std::string message = load_error(path);
  EXPECT_THAT(message, HasSubstr(path));
  for (const char* part : GetParam().expected) EXPECT_THAT(message, HasSubstr(part));
}

INSTANTIATE_TEST_SUITE_P(
    TestsDataUrdf, BadUrdf,
    ::testing::Values(
        BadFile{"malformed.urdf", {"malformed XML at line"}},
        BadFile{"not_utf8.urdf", {"not_utf8.urdf:9:", "not UTF-8 text (byte 0xDA)"}},
        BadFile{"unknown_entity.urdf", {"unknown_entity.urdf:7:", "'&' that starts no XML entity reference"}},
        BadFile{"space_after_lt.urdf", {"space_after_lt.urdf:8:", "'<' followed by white space"}},
        BadFile{"colon_element_name.urdf",
                {"colon_element_name.urdf:9:", "urdfdom's XML parser (TinyXML 1) reads this differently",
                 "where the checks read an element <:origin>, it reads <inertia>"}},
        BadFile{"joint_unknown_link.urdf", {"joint 'hinge'", "no_such_link", "is not a link"}},
        // What urdfdom would drop with an "Error:" line and go on without, or misread, or leak on:
        // refused before it reads the file, naming the file's line and the link or joint.
        BadFile{"collision_box_nan.urdf", {"collision_box_nan.urdf:20:", "link 'bob'", "not a finite number"}},
        BadFile{"collision_box_two_numbers.urdf",
                {"collision_box_two_numbers.urdf:20:", "link 'bob'", "needs 3 numbers (got 2)"}},
        BadFile{"inertial_mass_inf.urdf", {"inertial_mass_inf.urdf:15:", "link 'bob'", "<mass value=\"inf\">"}},
        BadFile{"limit_not_a_number.urdf", {"limit_not_a_number.urdf:10:", "joint 'hinge'", "'lots'"}},
        BadFile{"two_roots.urdf", {"2 trees", "'stray'", "one tree"}},
        BadFile{"joint_cycle.urdf", {"link 'a'", "not reachable from the root link 'base'", "cycle"}},
        BadFile{"fingertip_without_parameters.urdf",
                {"fingertip 'tip'", "missing attribute 'radius'"}},
        BadFile{"fingertip_unknown_link.urdf",
                {"fingertip 'no_such_link'", "unknown link 'no_such_link'"}},
        BadFile{"fingertip_radius_mismatch.urdf",
                {"fingertip 'tip'", "radius 0.012 differs", "0.01"}},
        BadFile{"fingertip_negative_mu.urdf", {"fingertip 'tip'", "mu", "must be in [0, 10]"}},
        BadFile{"fingertip_huge_mu.urdf", {"fingertip 'tip'", "mu", "must be in [0, 10]", "20"}},
        BadFile{"fingertip_two_contact_laws.urdf", {"fingertip 'tip'", "not both"}},
        BadFile{"fingertip_misspelt_attribute.urdf",
                {"fingertip 'tip'", "unknown attribute 'radus'"}},
        BadFile{"fingertip_wrong_geometry.urdf", {"fingertip 'tip'", "not a cylinder"}},
        BadFile{"fingertip_axis_mismatch.urdf", {"fingertip 'tip'", "axis"}},
        BadFile{"fingertip_bad_number.urdf",
                {"fingertip 'tip'", "attribute 'k'", "not a number", "two"}},
        BadFile{"fingertip_unknown_shape.urdf", {"fingertip 'tip'", "attribute 'shape'", "cone"}},
        BadFile{"fingertip_unknown_limit_surface.urdf",
                {"fingertip 'tip'", "attribute 'limit_surface'", "polygon", "ellipse or integrated"}},
        BadFile{"drive_unknown_joint.urdf", {"drive 'no_such_joint'", "unknown joint"}},
        BadFile{"unknown_extension_element.urdf",
                {"softfinger:fingertips", "unknown softfinger element"}},
        BadFile{"mesh_collision.urdf", {"link 'tip'", "mesh 'tip.stl'", "file not found"}},
        BadFile{"floating_joint.urdf", {"joint 'float'", "floating is not supported"}},
        BadFile{"missing_inertial.urdf", {"link 'body'", "needs <inertial>"}},
        BadFile{"mimic_revolute.urdf",
                {"joint 'second'", "<mimic> is supported between prismatic"}}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& c : name)
        if (c == '_') c = 'X';
      return name;
    });

// XML's own entity references, numeric character references and an '&' inside a comment read
// the same in urdfdom's TinyXML 1 and in the check: accepted, the name decoded.
TEST(UrdfLoader, EntityReferencesAndAnAmpersandInACommentLoad) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("softfinger-entities-" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(path) << R"(<?xml version="1.0"?>
<!-- R&D's link, <not an element> -->
<robot name="entities">
  <link name="arm&amp;base&#65;&#x42;&lt;&gt;&quot;&apos;">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
)";
  World w;
  const UrdfModel model = UrdfModel::load(path.string(), w.world);
  std::filesystem::remove(path);
  EXPECT_EQ(model.link_names(), std::vector<std::string>{"arm&baseAB<>\"'"});
}

TEST(UrdfLoader, MissingFileIsNamed) {
  const std::string path = kBadDir + "/no_such_file.urdf";
  EXPECT_THAT(load_error(path), HasSubstr(path + ": cannot open"));
}

TEST(UrdfLoader, KinematicWristWithoutFixedBaseIsRefused) {
  UrdfLoadOptions free;
  free.fixed_base = false;
  const std::string message = load_error(kUrdfDir + "/gripper_hemisphere.urdf", free);
  EXPECT_THAT(message, HasSubstr("joint 'lift'"));
  EXPECT_THAT(message, HasSubstr("fixed base"));
}

TEST(UrdfLoader, CentreOfMassOverrideOfAnUnknownLinkIsNamed) {
  UrdfLoadOptions options;
  options.centre_of_mass["handle"] = {0.1, 0, 0};
  EXPECT_THAT(load_error(kUrdfDir + "/bar.urdf", options), HasSubstr("unknown link 'handle'"));
}

TEST(UrdfLoader, CentreOfMassOverrideOutsideTheBarIsRefused) {
  UrdfLoadOptions options;
  options.centre_of_mass["bar"] = {0.2, 0, 0};  // the bar ends at 0.15 m
  const std::string message = load_error(kUrdfDir + "/bar.urdf", options);
  EXPECT_THAT(message, HasSubstr("link 'bar': centre_of_mass override (0.2, 0, 0)"));
  EXPECT_THAT(message, HasSubstr("outside the collision geometry"));
}

// Same file, same steps, same world setup: the same state to the last bit.
TEST(UrdfLoader, AGraspIsDeterministic) {
  auto final_state = [] {
    World w;
    const btVector3 grip_point(0, 0, 0.3f);
    UrdfModel gripper =
        UrdfModel::load(kUrdfDir + "/gripper_hemicylinder.urdf", w.world, fixed_at(grip_point));
    UrdfLoadOptions free_box;
    free_box.base_pose.setOrigin(grip_point);
    UrdfModel box = UrdfModel::load(kUrdfDir + "/cylinder.urdf", w.world, free_box);
    GripperHandle handle(gripper);
    handle.set_grip_force(10.0);
    w.step(1200);
    const btTransform t = box.body("cylinder").getWorldTransform();
    return std::array<btScalar, 7>{t.getOrigin().x(),   t.getOrigin().y(),   t.getOrigin().z(),
                                   t.getRotation().x(), t.getRotation().y(), t.getRotation().z(),
                                   t.getRotation().w()};
  };
  EXPECT_EQ(final_state(), final_state());
}

TEST(UrdfLoader, UnknownNamesAndOutOfRangeSetpointsAreRefusedByName) {
  World w;
  UrdfModel gripper =
      UrdfModel::load(kUrdfDir + "/gripper_hemicylinder.urdf", w.world, fixed_at({0, 0, 0.3}));
  GripperHandle handle(gripper);
  auto message = [](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_THAT(message([&] { gripper.body("thumb"); }), HasSubstr("unknown link 'thumb'"));
  EXPECT_THAT(message([&] { gripper.joint_position("elbow"); }),
              HasSubstr("unknown joint 'elbow'"));
  EXPECT_THAT(message([&] { gripper.fingertip("palm"); }),
              HasSubstr("link 'palm': is not a fingertip"));
  EXPECT_THAT(message([&] { handle.set_grip_force(-1.0); }), HasSubstr("grip force"));
  EXPECT_THAT(message([&] { handle.set_grip_force(25.0); }),
              HasSubstr("joint 'left_finger': effort 25"));
  EXPECT_THAT(message([&] { handle.set_grip_force(std::nan("")); }), HasSubstr("grip force"));
  EXPECT_THAT(message([&] { handle.set_wrist_angles(0.0, 2.0); }),
              HasSubstr("joint 'wrist_pitch': position 2"));
  EXPECT_THAT(message([&] { handle.set_lift(std::nan("")); }), HasSubstr("joint 'lift'"));
  EXPECT_THAT(message([&] { gripper.set_joint_position("left_finger", 0.01); }),
              HasSubstr("joint 'left_finger': set_joint_position needs a kinematic drive"));
  // A refused call changes nothing.
  EXPECT_DOUBLE_EQ(handle.wrist_angles()[0], 0.0);
  EXPECT_DOUBLE_EQ(handle.grip_force(), 0.0);
}

TEST(GripperHandle, RefusesAModelThatIsNotAGripper) {
  World w;
  UrdfModel box = UrdfModel::load(kUrdfDir + "/box.urdf", w.world);
  try {
    GripperHandle handle(box);
    ADD_FAILURE() << "a box is not a gripper";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("box.urdf: gripper: needs joint 'lift'"));
  }
}

}  // namespace
}  // namespace softfinger::sim
