#pragma once
// URDF to Bullet: builds rigid bodies and constraints from a URDF file (urdfdom's model) and reads
// the softfinger extension elements of the same file (TinyXML2).
//
// What becomes what (SI units throughout: m, kg, kg m^2, rad, N, N m):
//   <link>       one btRigidBody. Its Bullet frame is the link's centre of mass with the principal
//                axes of <inertial>; <collision> boxes, cylinders (axis = z of the collision
//                frame), spheres and meshes (Collision meshes, below) become its shape (a
//                compound when there are several or they are off the centre of mass). The
//                cylinder of a hemicylinder fingertip becomes a capsule with a straight part of
//                the same radius and length (exact line contacts; see
//                round_hemicylinder_fingertips). A moving link needs an <inertial>, unless its
//                one <collision> is a closed mesh.
//   <joint>      fixed -> btFixedConstraint; revolute, continuous, prismatic ->
//                btGeneric6DofSpring2Constraint whose frame x axis is the joint axis, with the
//                <limit> lower/upper as limits (continuous: none). floating and planar are
//                rejected, and so is non-zero <dynamics> (not modelled, so not silently
//                dropped). <calibration> and <safety_controller> do not affect physics.
//   <mimic>      between two prismatic joints on the same kinematic parent: one more constraint
//                row, q = multiplier * q_leader + offset (sim/urdf/src/prismatic_coupling.hpp); the
//                gripper's fingers use it as a real gripper uses its rack and pinion. Other
//                mimics are rejected.
//   fixed base   with UrdfLoadOptions::fixed_base the root link is a kinematic body at base_pose;
//                links hanging from it through fixed or kinematic joints are kinematic too.
//
// Collision meshes, <mesh filename="..." scale="sx sy sz"/> (<visual> is not loaded):
//   files        STL, OBJ or DAE (by the extension; read with assimp): every triangle of the
//                file, with its node transforms (a DAE's <unit> too, but not its <up_axis>: the
//                mesh is in the collision frame as written), times `scale` (default 1 1 1).
//   filename     a relative path is relative to the URDF file's folder; "package://NAME/REST"
//                drops NAME (there is no ROS package path to look it up in) and takes REST in the
//                URDF file's folder, or else in its parent, grandparent or great-grandparent
//                folder, the first of these four where it exists (so both
//                package://softfinger/meshes/box.stl and package://softfinger/urdf/meshes/box.stl
//                work for a URDF in urdf/, in the source tree and installed); an absolute path and
//                "file://PATH" are taken as they are.
//   convex       one btConvexHullShape of the vertices, at most kMeshHullMaxVertices (Bullet's
//                HullLibrary keeps the farthest-out ones), with Bullet's collision margin inside
//                the hull (the shape's surface and AABB are the hull's, edges rounded by the
//                margin). A closed mesh is convex when its hull's volume is at most
//                kMeshConcavityThreshold above its own; a mesh that is not closed (no volume) when
//                every triangle lies in a supporting plane of its vertices.
//   concave      decomposed with Bullet's HACD (libbullet-extras-dev, a build dependency) into
//                a compound of hulls: HACD splits the surface into nearly convex patches
//                (concavity kMeshDecompositionConcavity of the mesh's size) and each patch with
//                the solid under it (the patch moved inwards by the thinnest wall under it)
//                becomes one hull. Approximate: urdf/meshes/mug.obj (6 mm wall) gives 13 parts
//                that fill its walls and floor and reach at most 4.1 mm into the cavity (the
//                chord of a curved wall segment; tests/sim/urdf_mesh_test.cpp). Only closed
//                meshes of at most kMeshDecompositionMaxTriangles triangles are decomposed.
//   precision    Bullet's float build (the default) takes GJK simplex points closer than 1 cm
//                for one (btVoronoiSimplexSolver's equal-vertex threshold, 1e-4 m^2, compiled
//                into Bullet): contacts with a hull whose features are finer than that, a
//                tessellated curve or a thin wall, can be misjudged by millimetres (measured: a
//                sphere against a 32-sided prism of 40 mm radius, errors up to 12 mm in more than
//                half of the placements near contact; none in the double build,
//                -DSOFTFINGER_DOUBLE=ON).
//   inertia      from <inertial> when there is one. A moving link without <inertial> whose one
//                <collision> is a mesh gets the mass, centre of mass and inertia of the solid the
//                mesh encloses (divergence theorem over signed tetrahedra) at
//                UrdfLoadOptions::mesh_density; the mesh must be closed (every edge shared by two
//                triangles of opposite orientation). UrdfModel::link_inertia reports them.
//   errors       "<file>: link '<name>': mesh '<filename>': <problem>": not found (with the paths
//                tried), unreadable, no triangles, a vertex that is not finite, a format other
//                than STL/OBJ/DAE, flat, concave and not closed, not closed where the inertia is
//                computed, too many triangles to decompose.
//
// Extension elements, children of <robot>; other URDF tools ignore them (check_urdf passes):
//   <softfinger:fingertip link="tip" shape="hemicylinder|hemisphere" radius="0.01"
//        length="0.02" axis="0 0 1"   (hemicylinder only; axis in the link frame)
//        mu="0.8" k="2"               (k may be "inf")
//        modulus="1e6" poisson="0.5"  (Hertz contact size)  or  c="0.004" gamma="0.2569" (fit)/>
//     Every parameter is required (no silent defaults); the link's single collision must be the
//     matching cylinder (same radius, length and axis) or sphere (same radius).
//   <softfinger:drive joint="name" mode="kinematic|effort|passive"/>
//     kinematic: the simulation sets the joint position (set_joint_position); the child link is
//                a kinematic body, so the parent must be kinematic too (fixed base).
//     effort:    a motor whose force (prismatic, N) or torque (revolute, N m) is a setpoint
//                (set_joint_effort), with <limit velocity> as its speed limit. While the joint
//                moves slower than half that limit (a finger pressing on an object) it applies
//                exactly the setpoint, at any iteration count and time step; moving freely it
//                runs at the limit, braking with at most the setpoint (sim/urdf/src/effort_drive.hpp).
//     passive:   the default; limits only.
//
// Errors: std::invalid_argument "<file>: <what> '<name>': <what is wrong>", for example
//   "urdf/bad.urdf: fingertip 'left_fingertip': missing attribute 'mu'".
#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <LinearMath/btTransform.h>

#include "softfinger/plugin/fingertip.hpp"

class btDiscreteDynamicsWorld;
class btRigidBody;
class btTypedConstraint;
namespace softfinger::plugin {
class SoftFingerSolver;
}

namespace softfinger::sim {

struct UrdfLoadOptions {
  // World pose of the root link's frame.
  btTransform base_pose = btTransform::getIdentity();
  // true: the root link is kinematic (bolted to the world, or moved by the simulation); needed by
  // kinematic drives. false: every link is dynamic (an object to grasp).
  bool fixed_base = false;
  // Replaces the <inertial> origin (centre of mass, m, in the link frame) of the named links and
  // keeps their inertia tensor about the centre of mass. How urdf/bar.urdf's offset is set. It
  // must lie within the link's collision geometry (bounding box).
  std::map<std::string, std::array<double, 3>> centre_of_mass;
  // Bullet friction coefficient of every body except fingertips, which get their mu. Bullet
  // multiplies the two bodies' coefficients, so 1 makes a fingertip contact use the fingertip's mu.
  double friction = 1.0;
  // false: links of this model never collide with each other. The model then takes one of 25
  // collision-filter bits of its world (its links' broadphase group; their mask has every other
  // bit), so a world holds up to 25 such models at once (load throws std::runtime_error beyond);
  // bodies of your own whose group or mask uses bits 6 to 30 take part in that filtering.
  bool self_collision = false;
  // Density (kg/m^3) of the solid inside a collision mesh, for a moving link that has no
  // <inertial> and one mesh <collision> (the header comment): 1000, water's (and roughly that of
  // plastics). Must be > 0.
  double mesh_density = 1000.0;
};

// A link's mass properties as the loader used them, in double precision (the body stores float
// in Bullet's default build): from <inertial> (with a centre_of_mass override), or computed from
// its collision mesh. All zero for a link with neither (a kinematic link without <inertial>).
struct LinkInertia {
  double mass = 0.0;                                 // kg
  std::array<double, 3> centre_of_mass = {0, 0, 0};  // m, link frame
  // kg m^2, about the centre of mass, along the link frame's axes (symmetric).
  std::array<std::array<double, 3>, 3> inertia = {};
  bool from_mesh = false;  // computed from the collision mesh at UrdfLoadOptions::mesh_density
};

// Collision meshes (see above). A convex hull has at most this many vertices: Bullet's GJK and
// contact generation visit every vertex of a hull per support query.
inline constexpr int kMeshHullMaxVertices = 64;
// A closed mesh is concave when the volume of its convex hull is more than this fraction above
// the volume it encloses (2 %: a tessellated convex surface, a slightly dented scan still counts
// as convex and becomes one hull).
inline constexpr double kMeshConcavityThreshold = 0.02;
// HACD's largest concavity of a convex part, as a fraction of the mesh's bounding-box diagonal.
inline constexpr double kMeshDecompositionConcavity = 0.02;
// Concave meshes with more triangles are refused: decomposition time grows with their square
// (0.2 s for 256 triangles, 2 s for 1500, 20 s for 5600, measured); simplify the collision mesh.
inline constexpr std::size_t kMeshDecompositionMaxTriangles = 2000;

enum class JointType { fixed, revolute, continuous, prismatic };
enum class JointDrive { passive, kinematic, effort };

// A fingertip body and its soft-finger description, ready for registration with the plugin.
struct LoadedFingertip {
  std::string link;
  btRigidBody* body = nullptr;
  // description.axis is in the body's (centre-of-mass) frame; description.name is the link name.
  plugin::FingertipDescription description;
};

// A model added to a Bullet world. Owns its shapes, bodies and constraints and removes them from
// the world when destroyed, so the world must outlive it. Movable, not copyable.
class UrdfModel {
 public:
  // Reads `path`, validates it and adds the model to `world`. Throws std::invalid_argument naming
  // the file and the link, joint or fingertip that is wrong; then nothing has been added. Not
  // thread-safe: urdfdom's messages are captured through console_bridge's global output handler.
  static UrdfModel load(const std::string& path, btDiscreteDynamicsWorld& world,
                        const UrdfLoadOptions& options = {});

  UrdfModel(UrdfModel&&) noexcept;
  UrdfModel& operator=(UrdfModel&&) noexcept;
  ~UrdfModel();

  const std::string& name() const;    // <robot name>
  const std::string& source() const;  // the file it came from

  std::vector<std::string> link_names() const;   // sorted
  std::vector<std::string> joint_names() const;  // sorted
  // Throw std::invalid_argument "<file>: unknown link '<name>'" (or joint) for a name not in it.
  btRigidBody& body(std::string_view link) const;
  btTransform link_world_transform(std::string_view link) const;  // the URDF link frame
  LinkInertia link_inertia(std::string_view link) const;
  JointType joint_type(std::string_view joint) const;
  JointDrive joint_drive(std::string_view joint) const;
  // {lower, upper} from <limit> (m or rad); continuous joints: {-inf, inf}.
  std::array<double, 2> joint_limits(std::string_view joint) const;
  double joint_effort_limit(std::string_view joint) const;  // <limit effort>, N or N m
  // The constraint of a joint with a dynamic child, nullptr for kinematic and fixed-to-kinematic
  // joints.
  btTypedConstraint* constraint(std::string_view joint) const;

  // Joint position (m or rad): set for kinematic joints, measured from the bodies otherwise.
  double joint_position(std::string_view joint) const;
  // Kinematic joints only; within the joint's limits. Moves the kinematic links at once; Bullet
  // derives their velocity from the jump at its next step, so ramp the value once per step for a
  // smooth motion (and step with one substep per call for exact velocities).
  void set_joint_position(std::string_view joint, double position);
  // Effort joints only; |effort| <= <limit effort>. 0 switches the motor off (joint free).
  void set_joint_effort(std::string_view joint, double effort);
  double joint_effort(std::string_view joint) const;
  // A <mimic> coupling (named by the joint that has the <mimic>) on or off; on after loading.
  // Off, the follower moves on its own (e.g. each finger presses on a fixed object with exactly
  // its own setpoint; with the coupling on, the two fingers on a fixed object share 2 x setpoint
  // in a split that statics cannot decide, as for a real coupled gripper).
  void set_mimic_enabled(std::string_view joint, bool enabled);
  bool mimic_enabled(std::string_view joint) const;
  bool has_mimic(std::string_view joint) const;

  const std::vector<LoadedFingertip>& fingertips() const;
  // The fingertip of a link; throws naming the link if it is not a fingertip.
  const LoadedFingertip& fingertip(std::string_view link) const;
  // Registers every fingertip of the model with the solver (the world's constraint solver).
  void register_fingertips(plugin::SoftFingerSolver& solver) const;

  struct Impl;

 private:
  explicit UrdfModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace softfinger::sim
