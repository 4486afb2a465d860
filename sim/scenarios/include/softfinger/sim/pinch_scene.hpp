#pragma once
// The canonical pinch scene: a free box squeezed along x between two fingertips, then
// loaded tangentially and about x (the patch normal) in the direction (alpha, theta) of the
// normalised limit-surface space,
//
//     force  = s * 2 mu N cos(theta) (sin(alpha) y + cos(alpha) z)   (on the box, on the grip axis:
//              the line through the patches' centres, off the box's centre over an edge or tilted)
//     torque = s * 2 m_z,max sin(theta)       (about x), m_z,max = lambda a mu N,
//
// with s the load fraction. On the ellipse (docs/model.md section 6) the model predicts slip at
// s = 1 for every direction; on the integrated surface (section 10) at its radius along the
// direction (PinchCapacity::predicted_load_fraction). No URDF: the bodies are built here.
//
// Geometry (SI). Box: edge 40 mm, centre at the origin, free in all six directions, gravity off.
// Fingertips at -x and +x, each pushed onto the box with a constant force N and free to move only
// along x (linear factor (1, 0, 0), angular factor 0). Hemisphere: a sphere of radius R.
// Hemicylinder: a capsule of radius R whose cylindrical part (length L, axis along world y) lies
// on the face: a line contact across the load direction z. Bullet reports one point with the
// face's normal for either shape; the plugin takes l = L/2 because the axis lies in the contact
// plane (soft_finger_solver.hpp). Measured alternatives: a polyhedral prism gives Bullet's
// clipping two to four points but normals tilted by ~0.5 degrees and a line that friction locks
// unevenly loaded (1 to 2 % of capacity lost); btCylinderShape touches at a rim point with a
// tilted normal (2 to 9 % lost at 5 and 20 N, immediate slip at 1 N). So the capsule it is.
// Curved objects (PinchSceneOptions::object): a sphere, or a cylinder (a capsule's side) whose
// axis lies in the contact plane, of radius object_radius, centred where the box is, the
// fingertips touching it at x = +-(object_radius + R); the patches are then the Hertz contacts of
// both curvatures (docs/model.md section 8) and the capacity below is theirs.
// Multibody (PinchSceneOptions::multibody): each fingertip is instead the one link of a fixed-base
// Featherstone multibody (btMultiBodyDynamicsWorld), on a prismatic joint along x through which
// it is pushed with N, solved by MultiBodySoftFingerSolver (native: Bullet's multibody solver with
// the same friction values on the link colliders). The box stays a rigid body.
// While the grip builds up (settle), the box's rotation is locked: the pinch is statically
// indeterminate and a tilt caught at first contact would be held by friction.
//
// Slip onset (the measurement). After the grip settles, s ramps quickly to `ramp_start` times the
// predicted onset and then slowly at `ramp_rate` per second (slip is watched for from s = 0). Slip is the first step at which the box moves relative to
// the fingertips faster than `slip_speed` (m/s, in the contact plane y-z) or `slip_spin` (rad/s,
// about x); the fingertips cannot move along y or z or turn, so the box's own velocity is the
// relative one. Below
// onset the box is held (no creep: tested), so the thresholds only have to exceed the solver's
// noise; their lag (the time the box needs to reach them once s > 1) is about
// sqrt(2 threshold / (ramp_rate * acceleration per unit s)), well under 0.5 % of s for the
// defaults and the scenes of the tests.
#include <memory>
#include <optional>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/multibody_soft_finger_solver.hpp"
#include "softfinger/plugin/soft_finger_solver.hpp"

namespace softfinger::sim {

enum class PinchFriction { soft, native };

// What the fingertips pinch. The box's faces are flat; the sphere and the cylinder (its side)
// give the patch its size from both curvatures (docs/model.md section 8). The polyhedra and the
// disc are flat where the fingertips touch them, and a hemicylinder longer than their face gets
// the part of its length over it (section 8, "Edges"):
//   hull    the box as a btConvexHullShape of its 8 corners (no margin): the same surface, read
//           as a polyhedron
//   disc    a cylinder of object_radius along the grip axis x, box_edge long (btCylinderShapeX):
//           the fingertips press on its caps
//   prism   a btConvexHullShape along x, box_edge long, whose section is the regular polygon of
//           object_sides corners at object_radius from its axis, the first at object_turn_deg
//           from world y towards z: the fingertips press on its polygons. Built as the URDF
//           loader builds hulls: the faces moved in by the 0.5 mm margin that Bullet adds back.
enum class PinchObject { box, sphere, cylinder, hull, disc, prism };

struct PinchSceneOptions {
  plugin::FingertipDescription fingertip;  // both fingertips; axis is set by the scene
  double grip_force = 5.0;      // N, per fingertip, > 0
  double box_mass = 0.1;        // kg, > 0
  double box_edge = 0.04;       // m
  // The box's extent along the hemicylinder's axis (world y; 0: box_edge) and its shift along
  // it: a box narrower than the fingertip, or one whose edge the fingertips overhang, touches
  // only part of their length (docs/model.md section 8, "Edges").
  double box_length_along_axis = 0.0;  // m, >= 0
  double box_shift_along_axis = 0.0;   // m, finite
  // The box's, the hull's, the disc's or the prism's shift along world z (across the
  // hemicylinder's axis, in the contact plane): the line crosses a disc or a polygon off its
  // centre. m, finite.
  double object_shift_across = 0.0;
  int object_sides = 6;          // the prism's corners, >= 3
  double object_turn_deg = 90.0; // the prism's first corner, degrees from world y towards z; finite
  PinchObject object = PinchObject::box;
  double object_radius = 0.02;  // m: the sphere's, the cylinder's, the disc's or the prism's (> 0)
  double object_length = 0.06;  // m: the cylinder's (> 0; a capsule's side, see pinch_scene.cpp)
  // The cylinder's axis in the contact plane (y-z), degrees from the hemicylinder's axis (world
  // y) towards world z: 0 parallel (a line contact), 90 crossed. Finite.
  double object_axis_deg = 90.0;
  // A hemicylinder's axis tilted out of the contact plane, degrees in [0, 60): each fingertip is
  // turned about world z so that its +y end dips towards the object (both the same way, a
  // mirror-symmetric pinch), and only the part of its length near that end touches
  // (docs/model.md section 6, "Tilted hemicylinders"). 0 for a hemisphere.
  double fingertip_tilt_deg = 0.0;
  double fingertip_mass = 0.05; // kg
  double load_angle_deg = 45.0; // theta, [0, 90]
  // alpha: direction of the tangential load in the contact plane, degrees from across the
  // hemicylinder's axis (world z) towards along it (world y); finite, any sign.
  double load_azimuth_deg = 0.0;
  PinchFriction friction = PinchFriction::soft;
  // The fingertips as multibody links (the scene's comment above); not with a tilted fingertip.
  bool multibody = false;
  double time_step = 1.0 / 1000.0;  // s
  int solver_iterations = 10;
};

// The model's prediction for the scene (what s = 1 means).
struct PinchCapacity {
  double c = 0.0, gamma = 0.0;  // a = c N^gamma (on a curved object, its patch's size law)
  models::PatchShape shape = models::PatchShape::disc;  // rectangle, disc or ellipse
  double half_width = 0.0;      // a at the grip force (m): the ellipse's major semi-axis
  double semi_minor = 0.0;      // b (m): the ellipse's; a for a disc, 0 for a rectangle
  double half_length = 0.0;     // l (a rectangle: L/2 lying level on the face), 0 for a disc or an ellipse
  double centre_along_axis = 0.0;  // the patches' centre along world y (m): off 0 over an edge or tilted
  double indentation = 0.0;     // a rectangle's at its deeper end (m; the line's sections, section 6)
  double beta = 1.0;            // l / a, 1 for a hemisphere
  double pitch = 0.0;           // lambda
  double force = 0.0;           // 2 mu N (N), the pair
  double torque = 0.0;          // 2 lambda a mu N (N m), the pair
  // The load fraction s at which the fingertip's limit surface predicts slip: 1 on the ellipse;
  // on the integrated surface its radius along the load direction, by integration
  // (models::LimitSurface::boundary_along, not the solver's table).
  double predicted_load_fraction = 1.0;
};
PinchCapacity pinch_capacity(const PinchSceneOptions& options);

// The Bullet world of the scene. Not copyable (Bullet objects point at each other).
class PinchScene {
 public:
  explicit PinchScene(const PinchSceneOptions& options);  // validates, throws invalid_argument
  ~PinchScene();
  PinchScene(const PinchScene&) = delete;
  PinchScene& operator=(const PinchScene&) = delete;

  // One step with the grip force and the load at fraction s.
  void step(double load_fraction);
  // The same with grip force N (N) instead of the scene's.
  void step(double load_fraction, double grip_force);
  // Steps with no load while the grip force rises smoothly to its value (first half) and is held.
  void settle(double seconds);

  const PinchSceneOptions& options() const { return options_; }
  const PinchCapacity& capacity() const { return capacity_; }
  btDiscreteDynamicsWorld& world() { return *world_; }
  btRigidBody& box() { return *box_; }
  // The rigid fingertip; throws std::logic_error in a multibody scene (see fingertip_object).
  btRigidBody& fingertip(int side);
  // The fingertip's collision object (its link collider in a multibody scene) and its centre.
  const btCollisionObject& fingertip_object(int side) const;
  btVector3 fingertip_position(int side) const;
  // nullptr for PinchFriction::native, or in a multibody scene.
  plugin::SoftFingerSolver* soft_solver() { return soft_solver_; }
  // nullptr for PinchFriction::native, or in a rigid-body scene.
  plugin::MultiBodySoftFingerSolver* multibody_solver() { return multibody_solver_; }
  // The last step's patch reports of whichever soft solver the scene has; nullptr for native.
  const std::vector<plugin::PatchReport>* patch_reports() const;
  long steps() const { return steps_; }

  // Box motion relative to its pose at `reference`: slide in the y-z plane (m) and rotation angle (rad).
  struct Pose {
    btVector3 position;
    btQuaternion orientation;
  };
  Pose box_pose() const;
  static double slide_between(const Pose& from, const Pose& to);
  static double spin_between(const Pose& from, const Pose& to);

 private:
  PinchSceneOptions options_;
  PinchCapacity capacity_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btConstraintSolver> solver_;
  plugin::SoftFingerSolver* soft_solver_ = nullptr;
  plugin::MultiBodySoftFingerSolver* multibody_solver_ = nullptr;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states_;
  std::unique_ptr<btRigidBody> box_;
  std::unique_ptr<btRigidBody> fingertips_[2];
  std::unique_ptr<btMultiBody> fingers_[2];                     // multibody scene
  std::unique_ptr<btMultiBodyLinkCollider> finger_colliders_[2];  // their links' colliders
  long steps_ = 0;
  btVector3 load_arm_local_{0, 0, 0};  // where the tangential force acts on the box (step), box frame
  void add_rigid_fingertips(const plugin::FingertipDescription& tip, btCollisionShape& shape);
  void add_multibody_fingertips(const plugin::FingertipDescription& tip, btCollisionShape& shape);
  void set_friction_enabled(bool enabled);
};

// The measurement protocol of `softfinger pinch`.
struct PinchProtocol {
  double settle_s = 0.2;        // grip only
  double ramp_start = 0.9;      // end of the fast ramp, as a fraction of the predicted onset
  double fast_ramp_s = 0.2;     // duration of the fast ramp 0 -> ramp_start (of the prediction)
  double ramp_rate = 0.05;      // 1/s, slow ramp after ramp_start
  double max_load_fraction = 1.5;  // give up (no slip) above this
  double slip_speed = 1e-4;     // m/s
  double slip_spin = 1e-3;      // rad/s
  double sliding_s = 0.05;      // after onset: load held, box slides, normality measured
  bool measure_creep = true;
  double creep_load_fraction = 0.9;  // of the predicted slip load fraction
  double creep_duration_s = 1.0;
};

struct PinchCreep {
  double load_fraction = 0.0;
  double duration_s = 0.0;
  double slide_m = 0.0;
  double spin_rad = 0.0;
};

struct PinchResult {
  PinchSceneOptions scene;
  PinchCapacity capacity;
  std::optional<double> slip_load_fraction;  // empty: no slip up to max_load_fraction
  PinchCreep creep;                          // zeros if not measured
  std::optional<double> normality_angle_deg; // empty without slip
  long steps = 0;
};

PinchResult run_pinch(const PinchSceneOptions& scene, const PinchProtocol& protocol = {});

}  // namespace softfinger::sim
