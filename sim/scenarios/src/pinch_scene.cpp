#include "softfinger/sim/pinch_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/line_contact.hpp"
#include "softfinger/models/soft_finger_law.hpp"

namespace softfinger::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Collision margin of every shape: small against the 10 mm fingertip (Bullet's 40 mm default
// would swallow it) and large enough for stable convex-convex contact.
constexpr btScalar kMargin = btScalar(0.0005);

void validate(const PinchSceneOptions& o) {
  plugin::validate(o.fingertip);
  models::require_positive(o.grip_force, "grip_force");
  models::require_positive(o.box_mass, "mass");
  models::require_positive(o.box_edge, "box_edge");
  models::require_non_negative(o.box_length_along_axis, "box_length_along_axis");
  if (!std::isfinite(o.box_shift_along_axis))
    throw std::invalid_argument("box_shift_along_axis: must be finite (got " + std::to_string(o.box_shift_along_axis) +
                                ")");
  models::require_positive(o.object_radius, "object_radius");
  models::require_positive(o.object_length, "object_length");
  if (!std::isfinite(o.object_axis_deg))
    throw std::invalid_argument("object_axis_deg: must be a finite number of degrees (got " +
                                std::to_string(o.object_axis_deg) + ")");
  models::require_positive(o.fingertip_mass, "fingertip_mass");
  if (!(o.fingertip_tilt_deg >= 0.0 && o.fingertip_tilt_deg < 60.0))
    throw std::invalid_argument("fingertip_tilt_deg: must be in [0, 60) degrees (got " +
                                std::to_string(o.fingertip_tilt_deg) + ")");
  if (o.fingertip_tilt_deg > 0.0 && o.fingertip.shape != models::FingertipShape::hemicylinder)
    throw std::invalid_argument("fingertip_tilt_deg: only a hemicylinder has an axis to tilt");
  if (o.fingertip_tilt_deg > 0.0 && o.object != PinchObject::box && o.object != PinchObject::hull)
    throw std::invalid_argument("fingertip_tilt_deg: only on the box's flat face");
  if (!std::isfinite(o.object_shift_across))
    throw std::invalid_argument("object_shift_across: must be finite (got " + std::to_string(o.object_shift_across) +
                                ")");
  if (o.object_sides < 3)
    throw std::invalid_argument("object_sides: must be >= 3 (got " + std::to_string(o.object_sides) + ")");
  if (!std::isfinite(o.object_turn_deg))
    throw std::invalid_argument("object_turn_deg: must be a finite number of degrees (got " +
                                std::to_string(o.object_turn_deg) + ")");
  models::require_positive(o.time_step, "dt");
  if (!std::isfinite(o.load_azimuth_deg))
    throw std::invalid_argument("load_azimuth_deg: must be a finite number of degrees (got " +
                                std::to_string(o.load_azimuth_deg) + ")");
  if (!(o.load_angle_deg >= 0.0 && o.load_angle_deg <= 90.0))
    throw std::invalid_argument("load_angle_deg: must be in [0, 90] (got " +
                                std::to_string(o.load_angle_deg) + ")");
  if (o.multibody && o.fingertip_tilt_deg > 0.0)
    throw std::invalid_argument("fingertip_tilt_deg: not with multibody fingertips (their joint is along the grip)");
  if (o.solver_iterations < 1)
    throw std::invalid_argument("solver_iterations: must be >= 1 (got " +
                                std::to_string(o.solver_iterations) + ")");
}

plugin::FingertipDescription scene_fingertip(const PinchSceneOptions& o) {
  plugin::FingertipDescription f = o.fingertip;
  f.axis = {0.0, 1.0, 0.0};
  return f;
}

// The box, the hull, the disc and the prism: flat where the fingertips touch them, box_edge thick.
bool flat_object(const PinchSceneOptions& o) { return o.object != PinchObject::sphere && o.object != PinchObject::cylinder; }

// The object's half extent along the grip axis x: where the fingertips touch it.
double object_half_extent(const PinchSceneOptions& o) { return flat_object(o) ? 0.5 * o.box_edge : o.object_radius; }

// The prism's corner k in the y-z plane, about its axis.
std::array<double, 2> prism_corner(const PinchSceneOptions& o, int k) {
  const double angle = o.object_turn_deg * kDegree + 2.0 * std::numbers::pi * k / o.object_sides;
  return {o.object_radius * std::cos(angle), o.object_radius * std::sin(angle)};
}

double box_length_along_axis(const PinchSceneOptions& o) {
  return o.box_length_along_axis > 0.0 ? o.box_length_along_axis : o.box_edge;
}

// The part of the hemicylinder (centred at y = 0, along y) over the box's face: {from, to} in y.
struct Span {
  double from, to;
};
// On the box and the hull, their extent along y; on the disc, its chord at z = 0; on the prism,
// the line z = 0 clipped to each side of its polygon (counter-clockwise in y-z).
Span span_over_box(const PinchSceneOptions& o) {
  const double tip = 0.5 * o.fingertip.length, y = o.box_shift_along_axis, z = o.object_shift_across;
  switch (o.object) {
    case PinchObject::disc: {
      if (!(std::abs(z) < o.object_radius)) return {0.0, 0.0};
      const double half = std::sqrt(o.object_radius * o.object_radius - z * z);
      return {std::max(-tip, y - half), std::min(tip, y + half)};
    }
    case PinchObject::prism: {
      Span span{-tip, tip};
      for (int k = 0; k < o.object_sides; ++k) {
        const std::array<double, 2> p = prism_corner(o, k), q = prism_corner(o, k + 1);
        // Outward normal (dz, -dy) of the side p -> q; the line's points (s, 0) inside it.
        const double ny = q[1] - p[1], nz = -(q[0] - p[0]);
        const double limit = ny * (p[0] + y) + nz * (p[1] + z);  // ny s + nz 0 <= limit
        if (std::abs(ny) < 1e-15) {
          if (limit < 0.0) return {0.0, 0.0};
        } else if (ny > 0.0) {
          span.to = std::min(span.to, limit / ny);
        } else {
          span.from = std::max(span.from, limit / ny);
        }
      }
      return span;
    }
    default: {
      if (!(std::abs(z) <= 0.5 * o.box_edge)) return {0.0, 0.0};
      const double half = 0.5 * box_length_along_axis(o);
      return {std::max(-tip, y - half), std::min(tip, y + half)};
    }
  }
}
double length_over_box(const PinchSceneOptions& o) {
  const Span span = span_over_box(o);
  return span.to - span.from;
}

// A tilted hemicylinder on the box (docs/model.md section 6, "Tilted hemicylinders"): the part of
// its length in contact at the grip force, from its lowest line over the face (at axial s, y =
// s cos(tilt) - R sin(tilt), its +y end the deeper).
struct TiltedPart {
  double contact_length = 0.0;  // axial (m)
  double half_length = 0.0;     // l on the face (m)
  double centre = 0.0;          // along y (m)
  double indentation = 0.0;     // m
};
TiltedPart tilted_part(const models::SoftFingerLaw& law, const PinchSceneOptions& o) {
  const double tilt = o.fingertip_tilt_deg * kDegree, R = o.fingertip.radius, L = o.fingertip.length;
  const double shift = -R * std::sin(tilt);
  const double half_box = 0.5 * box_length_along_axis(o);
  const double from = std::max(-0.5 * L, (o.box_shift_along_axis - half_box - shift) / std::cos(tilt));
  const double to = std::min(0.5 * L, (o.box_shift_along_axis + half_box - shift) / std::cos(tilt));
  if (!(from < to))
    throw std::invalid_argument("box_shift_along_axis: the fingertips miss the box (shift " +
                                std::to_string(o.box_shift_along_axis) + " m)");
  const models::LineIndentation part =
      models::tilted_line_contact(models::flat_line_law(law), o.grip_force, std::sin(tilt), from, to);
  return {part.length(), 0.5 * part.length() * std::cos(tilt), 0.5 * (part.from + part.to) * std::cos(tilt) + shift,
          part.deepest};
}

// The patch's shape and size law on the scene's object (rigid): the fingertip's own on the box,
// over the part of its length that lies on the face.
models::PatchSize object_patch(const models::SoftFingerLaw& law, const PinchSceneOptions& o) {
  models::ObjectSurface surface;
  switch (o.object) {
    case PinchObject::box:
    case PinchObject::hull:
    case PinchObject::disc:
    case PinchObject::prism:
      if (!law.rectangular()) return law.flat_patch();
      if (!(length_over_box(o) > 0.0) && o.object != PinchObject::box)
        throw std::invalid_argument("object_shift_across: the fingertips miss the object's face (shifts " +
                                    std::to_string(o.box_shift_along_axis) + " m along the axis, " +
                                    std::to_string(o.object_shift_across) + " m across)");
      if (!(length_over_box(o) > 0.0))
        throw std::invalid_argument("box_shift_along_axis: the fingertips miss the box (shift " +
                                    std::to_string(o.box_shift_along_axis) + " m)");
      return law.flat_patch_over(length_over_box(o));
    case PinchObject::sphere: surface.radii = models::sphere_surface(o.object_radius); break;
    case PinchObject::cylinder:
      surface.radii = models::cylinder_surface(o.object_radius);
      surface.crossing_angle = o.object_axis_deg * kDegree;
      break;
  }
  return law.patch_on(surface, o.grip_force);
}

}  // namespace

PinchCapacity pinch_capacity(const PinchSceneOptions& o) {
  const plugin::FingertipDescription f = scene_fingertip(o);
  // lambda by integration, not the solver's table: the pinch tests check the table too.
  const models::SoftFingerLaw law(f, models::PitchSource::integration);
  models::PatchSize size = object_patch(law, o);
  const bool cylinder = size.shape == models::PatchShape::rectangle;
  const double length = flat_object(o) ? std::min(f.length, length_over_box(o)) : f.length;
  PinchCapacity cap;
  double half_length = 0.5 * length;
  if (cylinder && flat_object(o)) {
    const Span span = span_over_box(o);
    cap.centre_along_axis = 0.5 * (span.from + span.to);
  }
  if (o.fingertip_tilt_deg > 0.0) {
    const TiltedPart part = tilted_part(law, o);
    size.log_c = models::log_c_over(models::flat_line_law(law), part.contact_length);
    half_length = part.half_length;
    cap.centre_along_axis = part.centre;
    cap.indentation = part.indentation;
  } else if (cylinder) {
    const models::PatchLimits level = law.patch(o.grip_force, half_length, size);
    cap.indentation = level.half_width * level.half_width / (2.0 * f.radius);  // the chord's
  }
  const models::PatchLimits patch = law.patch(o.grip_force, cylinder ? half_length : 0.0, size);
  cap.c = std::exp(size.log_c);
  cap.gamma = size.gamma;
  if (size == law.flat_patch()) cap.c = law.contact_size().c;  // exactly, as before curved objects
  cap.shape = size.shape;
  cap.half_width = patch.half_width;
  cap.semi_minor = patch.semi_minor;
  cap.half_length = cylinder ? patch.half_length : 0.0;
  cap.beta = patch.beta;
  cap.pitch = patch.pitch;
  cap.force = 2.0 * patch.force_limit();
  cap.torque = 2.0 * patch.moment_limit();
  // The integrated surfaces are the rectangle's and the disc's, each for its own fingertip; other
  // patches are held by the ellipse (as in the solver).
  if (f.limit_surface == models::LimitSurfaceKind::integrated && size.shape == law.flat_patch().shape) {
    // Each patch carries half the load: in the surface's coordinates (x along the cylinder axis,
    // world y; y across it, world z; the moment over lambda) the direction below at s = 1.
    const double theta = o.load_angle_deg * kDegree, alpha = o.load_azimuth_deg * kDegree;
    const models::LimitSurface surface = models::LimitSurface::for_shape(f.shape, f.k, cylinder ? cap.beta : 1.0);
    const double lambda = surface.pitch();
    const models::Wrench w = surface.boundary_along(
        {std::cos(theta) * std::sin(alpha), std::cos(theta) * std::cos(alpha), std::sin(theta) * lambda});
    cap.predicted_load_fraction = std::sqrt(w.fx * w.fx + w.fy * w.fy + (w.mz / lambda) * (w.mz / lambda));
  }
  return cap;
}

PinchScene::PinchScene(const PinchSceneOptions& options) : options_(options) {
  validate(options_);
  capacity_ = pinch_capacity(options_);
  const plugin::FingertipDescription tip = scene_fingertip(options_);

  collision_configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_configuration_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  if (options_.multibody) {
    std::unique_ptr<btMultiBodyConstraintSolver> solver;
    if (options_.friction == PinchFriction::soft) {
      auto soft = std::make_unique<plugin::MultiBodySoftFingerSolver>();
      multibody_solver_ = soft.get();
      solver = std::move(soft);
    } else {
      solver = std::make_unique<btMultiBodyConstraintSolver>();
    }
    auto world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver.get(),
                                                            collision_configuration_.get());
    if (multibody_solver_ != nullptr) multibody_solver_->attach(*world);
    solver_ = std::move(solver);
    world_ = std::move(world);
  } else {
    if (options_.friction == PinchFriction::soft) {
      auto solver = std::make_unique<plugin::SoftFingerSolver>();
      soft_solver_ = solver.get();
      solver_ = std::move(solver);
    } else {
      solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    }
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                       collision_configuration_.get());
    if (soft_solver_ != nullptr) soft_solver_->attach(*world_);
  }
  world_->setGravity(btVector3(0, 0, 0));
  world_->getSolverInfo().m_numIterations = options_.solver_iterations;

  const btScalar half = btScalar(object_half_extent(options_));
  std::unique_ptr<btCollisionShape> box_shape;
  btQuaternion object_orientation = btQuaternion::getIdentity();
  switch (options_.object) {
    case PinchObject::box:
      box_shape = std::make_unique<btBoxShape>(btVector3(half, btScalar(0.5 * box_length_along_axis(options_)), half));
      break;
    case PinchObject::sphere: box_shape = std::make_unique<btSphereShape>(half); break;
    case PinchObject::cylinder:
      // A capsule, whose side is the cylinder (its caps are far from the fingertips): Bullet's
      // contact with a btCylinderShape of this size is off by more than the patch (measured: a
      // sphere 0.5 mm into its side reported 1.2 mm away, the normal tilted by 3 degrees), with a
      // capsule it is exact. The axis is the capsule's local y, turned about x by the axis angle.
      box_shape = std::make_unique<btCapsuleShape>(half, btScalar(options_.object_length));
      object_orientation = btQuaternion(btVector3(1, 0, 0), btScalar(options_.object_axis_deg * kDegree));
      break;
    case PinchObject::hull: {
      // The box's 8 corners as btBoxShape::getVertex gives them (its extents with the margin),
      // with no margin: the box's own surface.
      const btBoxShape box(btVector3(half, btScalar(0.5 * box_length_along_axis(options_)), half));
      auto hull = std::make_unique<btConvexHullShape>();
      for (int i = 0; i < 8; ++i) {
        btVector3 corner;
        box.getVertex(i, corner);
        hull->addPoint(corner, false);
      }
      box_shape = std::move(hull);
      break;
    }
    case PinchObject::disc:
      box_shape = std::make_unique<btCylinderShapeX>(btVector3(half, btScalar(options_.object_radius),
                                                               btScalar(options_.object_radius)));
      break;
    case PinchObject::prism: {
      // As the URDF loader builds its hulls: every face moved in by the margin, which Bullet adds
      // back all round (with no margin, Bullet's one point of a capsule on a polygon lies up to
      // 0.5 mm beside the line, measured, and the two fingertips' normal forces make a couple
      // that friction has to hold).
      auto hull = std::make_unique<btConvexHullShape>();
      const double inward = double(kMargin) / std::cos(std::numbers::pi / options_.object_sides);
      const double scale = 1.0 - inward / options_.object_radius;
      for (int k = 0; k < options_.object_sides; ++k) {
        const std::array<double, 2> corner = prism_corner(options_, k);
        for (const btScalar x : {-half + kMargin, half - kMargin})
          hull->addPoint(btVector3(x, btScalar(scale * corner[0]), btScalar(scale * corner[1])), false);
      }
      box_shape = std::move(hull);
      break;
    }
  }
  if (box_shape->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE) {
    // The cached AABB is taken at the margin of the moment, and getAabb adds the margin to it.
    auto& hull = static_cast<btConvexHullShape&>(*box_shape);
    hull.setMargin(0);
    hull.recalcLocalAabb();
    if (options_.object == PinchObject::prism) hull.setMargin(kMargin);
  } else if (flat_object(options_)) {
    box_shape->setMargin(kMargin);  // a sphere's and a capsule's is their radius
  }
  btVector3 box_inertia;
  box_shape->calculateLocalInertia(btScalar(options_.box_mass), box_inertia);
  const btScalar shift = flat_object(options_) ? btScalar(options_.box_shift_along_axis) : btScalar(0);
  const btScalar across = flat_object(options_) ? btScalar(options_.object_shift_across) : btScalar(0);
  motion_states_.push_back(
      std::make_unique<btDefaultMotionState>(btTransform(object_orientation, btVector3(0, shift, across))));
  box_ = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(
      btScalar(options_.box_mass), motion_states_.back().get(), box_shape.get(), box_inertia));
  box_->setActivationState(DISABLE_DEACTIVATION);
  box_->setDamping(0, 0);
  shapes_.push_back(std::move(box_shape));
  world_->addRigidBody(box_.get());

  const btScalar R = btScalar(tip.radius);
  std::unique_ptr<btCollisionShape> tip_shape;
  if (tip.shape == models::FingertipShape::hemicylinder) {
    // A capsule: its cylindrical part of radius R and length L (axis y) touches the face along a
    // line; Bullet reports one point with the face's own normal, the plugin takes l = L/2 from
    // the description (the axis lies in the contact plane). The rounded ends never touch here.
    tip_shape = std::make_unique<btCapsuleShape>(R, btScalar(tip.length));
  } else {
    tip_shape = std::make_unique<btSphereShape>(R);
  }
  if (options_.multibody)
    add_multibody_fingertips(tip, *tip_shape);
  else
    add_rigid_fingertips(tip, *tip_shape);
  box_->setFriction(1);
  shapes_.push_back(std::move(tip_shape));
  // The grip axis's point on the box (step): from its centre of mass to (0, the patches' centre
  // along y, 0), in the box's frame.
  const btVector3 to_axis = btVector3(0, btScalar(capacity_.centre_along_axis), 0) - box_->getCenterOfMassPosition();
  load_arm_local_ = box_->getWorldTransform().getBasis().transpose() * btVector3(0, to_axis.y(), to_axis.z());
}

void PinchScene::add_rigid_fingertips(const plugin::FingertipDescription& tip, btCollisionShape& shape) {
  const btScalar R = btScalar(tip.radius);
  const btScalar half = btScalar(object_half_extent(options_));
  btVector3 tip_inertia;
  shape.calculateLocalInertia(btScalar(options_.fingertip_mass), tip_inertia);
  const double tilt = options_.fingertip_tilt_deg * kDegree;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    // Touching the face: tilted, at the rounded +y end, whose centre comes (L/2) sin(tilt) nearer.
    const btScalar x = btScalar(sign * (half + R + 0.5 * tip.length * std::sin(tilt)));
    const btQuaternion turn(btVector3(0, 0, 1), btScalar(sign * tilt));  // +y end towards the object
    motion_states_.push_back(std::make_unique<btDefaultMotionState>(btTransform(turn, btVector3(x, 0, 0))));
    auto body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(
        btScalar(options_.fingertip_mass), motion_states_.back().get(), &shape, tip_inertia));
    body->setLinearFactor(btVector3(1, 0, 0));
    body->setAngularFactor(btVector3(0, 0, 0));
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setDamping(0, 0);
    world_->addRigidBody(body.get());  // a fingertip is registered once it is in the world
    if (soft_solver_ != nullptr) {
      soft_solver_->register_fingertip(*body, tip);
    } else {
      // Bullet's own friction: combined friction = product, combined spinning friction =
      // spinning(tip) * friction(box) (btManifoldResult), so the box gets 1 and the tip mu and
      // lambda a mu. Bullet creates spinning rows only with rolling friction > 0; we give the
      // rolling friction the same value.
      const btScalar torsion = btScalar(capacity_.pitch * capacity_.half_width * tip.mu);
      body->setFriction(btScalar(tip.mu));
      body->setSpinningFriction(torsion);
      body->setRollingFriction(torsion);
    }
    fingertips_[side] = std::move(body);
  }
}

// Each fingertip the link of a fixed-base multibody: a prismatic joint along x from a base at the
// fingertip's start, the link with the fingertip's mass and its shape's inertia, pushed through
// the joint. Multibody damping is off (Bullet's default is 0.04), as the rigid fingertips' is.
void PinchScene::add_multibody_fingertips(const plugin::FingertipDescription& tip, btCollisionShape& shape) {
  const btScalar R = btScalar(tip.radius);
  const btScalar half = btScalar(object_half_extent(options_));
  btVector3 inertia;
  shape.calculateLocalInertia(btScalar(options_.fingertip_mass), inertia);
  const btVector3 none(0, 0, 0);
  for (int side = 0; side < 2; ++side) {
    const btScalar x = btScalar(side == 0 ? -1.0 : 1.0) * (half + R);
    auto finger = std::make_unique<btMultiBody>(1, btScalar(1), btVector3(1, 1, 1), true, false);
    finger->setBasePos(btVector3(x, 0, 0));
    finger->setupPrismatic(0, btScalar(options_.fingertip_mass), inertia, -1, btQuaternion::getIdentity(),
                           btVector3(1, 0, 0), none, none, true);
    finger->finalizeMultiDof();
    finger->setLinearDamping(0);
    finger->setAngularDamping(0);
    finger->setHasSelfCollision(false);
    auto collider = std::make_unique<btMultiBodyLinkCollider>(finger.get(), 0);
    collider->setCollisionShape(&shape);
    collider->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, 0, 0)));
    collider->setActivationState(DISABLE_DEACTIVATION);
    finger->getLink(0).m_collider = collider.get();
    auto& world = static_cast<btMultiBodyDynamicsWorld&>(*world_);
    world.addMultiBody(finger.get());
    world.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (multibody_solver_ != nullptr) {
      multibody_solver_->register_fingertip(*collider, tip);
    } else {  // Bullet's own friction, as for the rigid fingertips
      const btScalar torsion = btScalar(capacity_.pitch * capacity_.half_width * tip.mu);
      collider->setFriction(btScalar(tip.mu));
      collider->setSpinningFriction(torsion);
      collider->setRollingFriction(torsion);
    }
    fingers_[side] = std::move(finger);
    finger_colliders_[side] = std::move(collider);
  }
}

PinchScene::~PinchScene() {
  for (auto& tip : fingertips_)
    if (tip) world_->removeRigidBody(tip.get());
  for (int side = 0; side < 2; ++side) {
    if (finger_colliders_[side]) world_->removeCollisionObject(finger_colliders_[side].get());
    if (fingers_[side]) static_cast<btMultiBodyDynamicsWorld&>(*world_).removeMultiBody(fingers_[side].get());
  }
  world_->removeRigidBody(box_.get());
  // The world refers to the solver: world_ goes first, then solver_ (then the bodies).
  world_.reset();
  solver_.reset();
}

void PinchScene::step(double s) { step(s, options_.grip_force); }

void PinchScene::step(double s, double N) {
  if (options_.multibody) {
    fingers_[0]->addJointTorque(0, btScalar(N));  // along the joint axis, +x
    fingers_[1]->addJointTorque(0, btScalar(-N));
  } else {
    fingertips_[0]->applyCentralForce(btVector3(btScalar(N), 0, 0));
    fingertips_[1]->applyCentralForce(btVector3(btScalar(-N), 0, 0));
  }
  const double theta = options_.load_angle_deg * kDegree, alpha = options_.load_azimuth_deg * kDegree;
  const double force = s * capacity_.force * std::cos(theta);
  // The tangential force acts at the box's point that lay on the grip axis (the line through the
  // patches' centres) when the scene was built, so that the load about the patches is the force
  // and the torque alone: over an edge or tilted the patches lie off the box's centre, and the
  // force at the centre would add its moment about the grip axis. A material point, so that the
  // box sliding along y does not move it; on the centre (the other scenes) it is the centre.
  box_->applyForce(btVector3(0, btScalar(force * std::sin(alpha)), btScalar(force * std::cos(alpha))),
                   box_->getWorldTransform().getBasis() * load_arm_local_);
  box_->applyTorque(btVector3(btScalar(s * capacity_.torque * std::sin(theta)), 0, 0));
  const btScalar dt = btScalar(options_.time_step);
  world_->stepSimulation(dt, 0, dt);
  ++steps_;
}

void PinchScene::settle(double seconds) {
  // The grip rises smoothly over the first half with the box's rotation locked, then is held
  // with the box free. A pinch is statically indeterminate: gripping a free box at once lets the
  // first, one-sided contact points tilt it, and friction then locks that tilt in (internal
  // friction that costs capacity). Locking the rotation while the grip builds up keeps the box
  // square to the fingertips, as a hand placing it would.
  const long n = std::lround(seconds / options_.time_step);
  const long rise = n / 2;
  box_->setAngularFactor(btVector3(0, 0, 0));
  for (long i = 0; i < n; ++i) {
    if (i == rise) box_->setAngularFactor(btVector3(1, 1, 1));
    const double ramp = i < rise ? 0.5 - 0.5 * std::cos(std::numbers::pi * double(i + 1) / double(rise)) : 1.0;
    step(0.0, ramp * options_.grip_force);
  }
}

void PinchScene::set_friction_enabled(bool enabled) {
  plugin::FingertipDescription tip = scene_fingertip(options_);
  if (!enabled) tip.mu = 0.0;
  for (int side = 0; side < 2; ++side) {
    if (soft_solver_ != nullptr)
      soft_solver_->register_fingertip(*fingertips_[side], tip);  // replaces the description
    else if (multibody_solver_ != nullptr)
      multibody_solver_->register_fingertip(*finger_colliders_[side], tip);
    else if (options_.multibody)
      finger_colliders_[side]->setFriction(btScalar(tip.mu));
    else
      fingertips_[side]->setFriction(btScalar(tip.mu));
  }
}

btRigidBody& PinchScene::fingertip(int side) {
  if (options_.multibody) throw std::logic_error("PinchScene::fingertip: the fingertips are multibody links here");
  return *fingertips_[side];
}

const btCollisionObject& PinchScene::fingertip_object(int side) const {
  if (options_.multibody) return *finger_colliders_[side];
  return *fingertips_[side];
}

btVector3 PinchScene::fingertip_position(int side) const { return fingertip_object(side).getWorldTransform().getOrigin(); }

const std::vector<plugin::PatchReport>* PinchScene::patch_reports() const {
  if (soft_solver_ != nullptr) return &soft_solver_->patch_reports();
  if (multibody_solver_ != nullptr) return &multibody_solver_->patch_reports();
  return nullptr;
}

PinchScene::Pose PinchScene::box_pose() const {
  return {box_->getWorldTransform().getOrigin(), box_->getWorldTransform().getRotation()};
}

double PinchScene::slide_between(const Pose& from, const Pose& to) {
  return std::hypot(double(to.position.y() - from.position.y()), double(to.position.z() - from.position.z()));
}

double PinchScene::spin_between(const Pose& from, const Pose& to) {
  const btQuaternion relative = to.orientation * from.orientation.inverse();
  return std::abs(double(relative.getAngleShortestPath()));
}

namespace {

// Angle between the box's slip twist (v, rho omega) and the outward normal of the limit surface
// at the friction (or, with Bullet's friction, the load) direction, in degrees ("Sliding
// direction"). Coordinates of the surface: along the cylinder axis (world y), across it (world z),
// the moment about the normal (world x), forces over their limit and the moment over its limit;
// the twist in their dual, rho = m_z,max / f_max = lambda a. The ellipse's normal is the
// direction itself; the integrated surface's comes from integration (the sliding twist whose
// wrench points along the friction, LimitSurface::boundary_along), not from the solver's table.
double normality_angle(PinchScene& scene) {
  const PinchCapacity& cap = scene.capacity();
  const PinchSceneOptions& o = scene.options();
  // The box's velocity where it slides on the fingertips: on the grip axis, midway between them
  // (the patches' centres lie on it, either side). Not its centre of mass: sliding carries the
  // centre off the axis, and the spin then adds omega x (axis - centre) to the centre's velocity
  // (along the cylinder axis for a spin about the grip axis and a slide across it).
  const btVector3 axis_point = (scene.fingertip_position(0) + scene.fingertip_position(1)) * btScalar(0.5);
  const btVector3 v = scene.box().getVelocityInLocalPoint(axis_point - scene.box().getCenterOfMassPosition());
  const double wx = scene.box().getAngularVelocity().x();
  double q[3] = {0.0, 0.0, 0.0}, rho = cap.pitch * cap.half_width;
  if (const std::vector<plugin::PatchReport>* reports = scene.patch_reports()) {
    double force_limit = 0.0, moment_limit = 0.0, friction_y = 0.0, friction_z = 0.0, friction_x = 0.0;
    for (const plugin::PatchReport& r : *reports) {
      if (r.object != &scene.box()) continue;
      force_limit += r.force_limit;
      moment_limit += r.moment_limit;
      friction_y += r.friction_force.y();
      friction_z += r.friction_force.z();
      friction_x += r.friction_moment * r.normal.x();
    }
    if (force_limit > 0.0 && moment_limit > 0.0) {
      // Friction opposes the slip: compare the twist with the normal at minus the friction.
      q[0] = -friction_y / force_limit;
      q[1] = -friction_z / force_limit;
      q[2] = -friction_x / moment_limit;
      rho = moment_limit / force_limit;  // lambda a of the patches themselves
    }
  } else {
    const double theta = o.load_angle_deg * kDegree, alpha = o.load_azimuth_deg * kDegree;
    q[0] = std::cos(theta) * std::sin(alpha);
    q[1] = std::cos(theta) * std::cos(alpha);
    q[2] = std::sin(theta);
  }
  double n[3] = {q[0], q[1], q[2]};
  if (o.fingertip.limit_surface == models::LimitSurfaceKind::integrated &&
      q[0] * q[0] + q[1] * q[1] + q[2] * q[2] > 0.0) {
    const bool cylinder = o.fingertip.shape == models::FingertipShape::hemicylinder;
    const models::LimitSurface surface = models::LimitSurface::for_shape(o.fingertip.shape, o.fingertip.k,
                                                                         cylinder ? cap.beta : 1.0);
    const double lambda = surface.pitch();
    models::Twist normal;
    surface.boundary_along({q[0], q[1], q[2] * lambda}, &normal);
    n[0] = normal.vx;
    n[1] = normal.vy;
    n[2] = normal.omega;
  }
  const double t[3] = {double(v.y()), double(v.z()), rho * wx};
  const double dot = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
  const double norms = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(norms > 0.0)) return 180.0;
  return std::acos(std::clamp(dot / norms, -1.0, 1.0)) / kDegree;
}

bool slipping(PinchScene& scene, const PinchProtocol& p) {
  const btVector3& v = scene.box().getLinearVelocity();
  return std::hypot(double(v.y()), double(v.z())) > p.slip_speed ||
         std::abs(double(scene.box().getAngularVelocity().x())) > p.slip_spin;
}

}  // namespace

PinchResult run_pinch(const PinchSceneOptions& options, const PinchProtocol& p) {
  PinchResult result;
  result.scene = options;
  {
    PinchScene scene(options);
    result.capacity = scene.capacity();
    const double dt = options.time_step;
    scene.settle(p.settle_s);
    // Fast ramp to ramp_start of the predicted onset, then slow: slip is watched for all along
    // (Bullet's own friction lets go well below s = 1). Of the prediction, not of s = 1: the
    // integrated surface's onset is as low as s = 0.87, and a fast ramp to 0.9 crossed it by
    // 0.5 % of the load a step.
    const long fast_steps = std::lround(p.fast_ramp_s / dt);
    const double fast_end = p.ramp_start * result.capacity.predicted_load_fraction;
    double s = 0.0;
    for (long i = 1; i <= fast_steps && !result.slip_load_fraction; ++i) {
      s = fast_end * double(i) / double(fast_steps);
      scene.step(s);
      if (slipping(scene, p)) result.slip_load_fraction = s;
    }
    while (!result.slip_load_fraction && s <= p.max_load_fraction) {
      s += p.ramp_rate * dt;
      scene.step(s);
      if (slipping(scene, p)) result.slip_load_fraction = s;
    }
    if (result.slip_load_fraction) {
      const long sliding_steps = std::lround(p.sliding_s / dt);
      for (long i = 0; i < sliding_steps; ++i) scene.step(s);
      result.normality_angle_deg = normality_angle(scene);
    }
    result.steps += scene.steps();
  }
  if (p.measure_creep) {
    PinchScene scene(options);
    const double dt = options.time_step;
    scene.settle(p.settle_s);
    // Creep is measured below the predicted onset: creep_load_fraction of it (on the ellipse
    // s = creep_load_fraction).
    const double load = p.creep_load_fraction * scene.capacity().predicted_load_fraction;
    const long fast_steps = std::lround(p.fast_ramp_s / dt);
    for (long i = 1; i <= fast_steps; ++i) scene.step(load * double(i) / double(fast_steps));
    const PinchScene::Pose start = scene.box_pose();
    const long hold_steps = std::lround(p.creep_duration_s / dt);
    for (long i = 0; i < hold_steps; ++i) scene.step(load);
    const PinchScene::Pose end = scene.box_pose();
    result.creep = {load, p.creep_duration_s, PinchScene::slide_between(start, end),
                    PinchScene::spin_between(start, end)};
    result.steps += scene.steps();
  }
  return result;
}

}  // namespace softfinger::sim
