// The shared scene of the grasp scenarios (scenario_scene.hpp).
#include "scenario_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>

#include "softfinger/sim/cli_format.hpp"

namespace softfinger::sim::detail {
namespace {

// Grasping protocol (see the header). Times in s.
constexpr double kMaxClosingS = 3.0;   // fingers travel <= 45 mm at 50 mm/s: 0.9 s
constexpr double kStoppedFingerSpeed = 1e-4;  // m/s: a finger closing at 50 mm/s has not stopped
constexpr double kGripSettleS = 0.2;   // after both patches carry the grip force
constexpr double kGravityFadeS = 0.3;  // weight handed over smoothly (cosine ramp)
constexpr double kHoldSettleS = 0.1;   // after the weight is on
constexpr double kTableSettleS = 0.1;  // lift: object settles on the table before closing
// Table of the lift scenario: static slab under the object, Bullet's ordinary friction.
constexpr double kTableFriction = 0.5;
constexpr double kTableThickness = 0.02;  // m
constexpr double kTableHalfSize = 0.2;    // m
// Largest offset of the bar's centre of mass (bar.urdf: keep it inside the 300 mm bar).
constexpr double kMaxBarOffset = 0.14;
// Default offset of pivot and wrist-rotate. 20 mm: both default fingertips can hold the default bar
// horizontally within the gripper's 20 N (the hemisphere cannot at bar.urdf's own 50 mm).
constexpr double kDefaultOffset = 0.02;
// An object file reaching further than this into the open gripper's links is refused.
constexpr double kGripperClearance = 1e-4;  // m

std::string object_file(GraspObject object) { return std::string(to_string(object)) + ".urdf"; }

using Extent = std::pair<double, double>;  // [low, high] along a direction (m)

Extent merged(const std::optional<Extent>& a, const Extent& b) {
  return a ? Extent{std::min(a->first, b.first), std::max(a->second, b.second)} : b;
}

std::optional<Extent> shape_extent(const btCollisionShape& shape, const btTransform& pose,
                                   const btVector3& direction) {
  if (shape.isCompound()) {
    const auto& compound = static_cast<const btCompoundShape&>(shape);
    std::optional<Extent> out;
    for (int i = 0; i < compound.getNumChildShapes(); ++i)
      if (const auto part = shape_extent(*compound.getChildShape(i), pose * compound.getChildTransform(i), direction))
        out = merged(out, *part);
    return out;
  }
  if (shape.isConvex()) {
    const auto& convex = static_cast<const btConvexShape&>(shape);
    const btVector3 local = pose.getBasis().transpose() * direction;
    return Extent{double(direction.dot(pose * convex.localGetSupportingVertex(-local))),
                  double(direction.dot(pose * convex.localGetSupportingVertex(local)))};
  }
  if (shape.getShapeType() == EMPTY_SHAPE_PROXYTYPE) return std::nullopt;
  // A concave shape (the loader makes none): its bounding box, projected.
  btVector3 low, high;
  shape.getAabb(pose, low, high);
  const btVector3 centre = btScalar(0.5) * (low + high), half = btScalar(0.5) * (high - low);
  const double reach = double(half.dot(direction.absolute()));
  return Extent{double(centre.dot(direction)) - reach, double(centre.dot(direction)) + reach};
}

// The root link of a model loaded without a fixed base: every joint then has a constraint whose
// body B is the joint's child (urdf_loader.cpp), and the root is the one link that is no child.
std::string root_link(const UrdfModel& model) {
  std::set<const btRigidBody*> children;
  for (const std::string& joint : model.joint_names())
    if (const btTypedConstraint* constraint = model.constraint(joint))
      children.insert(&constraint->getRigidBodyB());
  for (const std::string& link : model.link_names())
    if (!children.contains(&model.body(link))) return link;
  throw std::logic_error(model.source() + ": no root link among the loaded links");
}

// Where the scenarios grip an object file: r.offset from its centre of mass along -x (0 unless
// pivot or wrist-rotate, or hold given --offset), at the centre of mass's height, in the middle of
// its extent across the grip; at least kGripEdgeMargin inside its collision geometry along x.
void place_object_file(ResolvedScenario& r, const ObjectGeometry& g) {
  const Scenario s = r.options.scenario;
  const bool off_centre = s == Scenario::pivot || s == Scenario::wrist_rotate;
  const std::string file = r.object.file().string();
  if (r.options.offset && !off_centre && s != Scenario::hold)
    throw std::invalid_argument("--offset: " + std::string(to_string(s)) +
                                " grips a URDF object at its centre of mass (hold, pivot and wrist-rotate take an "
                                "offset)");
  r.offset = r.options.offset.value_or(off_centre ? kDefaultOffset : 0.0);
  const double centre = double(g.centre_of_mass.x());
  const double smallest = centre - (double(g.high.x()) - kGripEdgeMargin);
  const double largest = centre - (double(g.low.x()) + kGripEdgeMargin);
  const std::string geometry = "its collision geometry spans x = " + exact_number(double(g.low.x())) + " to " +
                               exact_number(double(g.high.x())) + " m, its centre of mass is at x = " +
                               exact_number(centre) + " m";
  if (!(r.offset >= smallest && r.offset <= largest)) {
    if (!(smallest <= largest))
      throw std::invalid_argument("--object: " + file + ": too short along x to be gripped at least " +
                                  exact_number(kGripEdgeMargin) + " m inside its collision geometry (" + geometry +
                                  ")");
    if (!r.options.offset && !off_centre)
      throw std::invalid_argument("--object: " + file + ": its centre of mass, where " + std::string(to_string(s)) +
                                  " grips it, is not at least " + exact_number(kGripEdgeMargin) +
                                  " m inside its collision geometry along x (" + geometry + ")");
    throw std::invalid_argument("--offset: must be from " + exact_number(smallest) + " to " + exact_number(largest) +
                                " m for " + file + ", to grip it at least " + exact_number(kGripEdgeMargin) +
                                " m inside its collision geometry along x (" + geometry + "; got " +
                                exact_number(r.offset) + (r.options.offset ? "" : ", the default") + ")");
  }
  if (!(g.centre_of_mass.z() >= g.low.z() && g.centre_of_mass.z() <= g.high.z()))
    throw std::invalid_argument("--object: " + file + ": its centre of mass (z = " +
                                exact_number(double(g.centre_of_mass.z())) +
                                " m) is outside its collision geometry along z (" +
                                exact_number(double(g.low.z())) + " to " + exact_number(double(g.high.z())) +
                                " m): there is nothing to grip at its height");
  const btVector3 grip(btScalar(centre - r.offset), btScalar(0.5) * (g.low.y() + g.high.y()), g.centre_of_mass.z());
  r.object_in_grip = btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0) - grip);
}

// The command line's names of the perturbation's components that are not zero ("--grasp-shift-x,
// --grasp-angle"), for a message about the perturbed grasp as a whole.
std::string perturbation_options(const GraspPerturbation& p) {
  std::string names;
  const auto add = [&names](bool set, const char* name) {
    if (!set) return;
    if (!names.empty()) names += ", ";
    names += name;
  };
  add(p.shift_x != 0.0, "--grasp-shift-x");
  add(p.shift_z != 0.0, "--grasp-shift-z");
  add(p.angle_deg != 0.0, "--grasp-angle");
  return names;
}

// One component of a shift: the grip point, at `grip` on the object's axis without the shift,
// moves to grip - shift and must stay at least kGripEdgeMargin inside [low, high].
void require_grip_on_face(double shift, double grip, double low, double high, const char* option, char axis,
                          const std::string& object) {
  const double smallest = grip - (high - kGripEdgeMargin), largest = grip - (low + kGripEdgeMargin);
  if (shift >= smallest && shift <= largest) return;
  const std::string inside = "at least " + exact_number(kGripEdgeMargin) + " m inside its collision geometry along " +
                             axis + " (it spans " + axis + " = " + exact_number(low) + " to " + exact_number(high) +
                             " m, the grip point is at " + exact_number(grip) + " m; got " + exact_number(shift) + ")";
  if (!(smallest <= largest))
    throw std::invalid_argument(std::string(option) + ": " + object + " is too narrow along " + axis +
                                " for any shift: the grip point cannot move and stay " + inside);
  throw std::invalid_argument(std::string(option) + ": must be from " + exact_number(smallest) + " to " +
                              exact_number(largest) + " m for " + object + ", to keep the grip point " + inside);
}

// Checks the perturbation (ScenarioOptions::grasp) and applies it: the object moved by the shift
// along its own x and z, then turned about the grip axis (scenarios.hpp, Perturbed grasps); its
// centre of mass in the palm's x-z plane, from which every prediction takes its moment arm.
void perturb_grasp(ResolvedScenario& r, ObjectGeometries* measured) {
  const GraspPerturbation& p = r.options.grasp;
  const auto require_finite = [](double value, const char* option, const char* unit) {
    if (!std::isfinite(value))
      throw std::invalid_argument(std::string(option) + ": must be a finite number of " + unit + " (got " +
                                  exact_number(value) + ")");
  };
  require_finite(p.shift_x, "--grasp-shift-x", "metres");
  require_finite(p.shift_z, "--grasp-shift-z", "metres");
  require_finite(p.angle_deg, "--grasp-angle", "degrees");
  if (!(std::abs(p.angle_deg) <= kMaxGraspAngleDeg))
    throw std::invalid_argument("--grasp-angle: must be within +-" + exact_number(kMaxGraspAngleDeg) +
                                " degrees (got " + exact_number(p.angle_deg) + ")");
  r.centre_of_mass_x = r.offset;
  r.centre_of_mass_z = 0.0;
  if (!p.perturbed()) return;
  const Scenario s = r.options.scenario;
  const std::optional<GraspObject> builtin = r.object.builtin();
  if (builtin == GraspObject::cylinder && (p.shift_x != 0.0 || p.angle_deg != 0.0))
    throw std::invalid_argument(std::string(p.shift_x != 0.0 ? "--grasp-shift-x" : "--grasp-angle") +
                                ": the cylinder is round across the grip: only --grasp-shift-z (along its axis) "
                                "perturbs its grasp");
  if (s == Scenario::lift && p.angle_deg != 0.0)
    throw std::invalid_argument("--grasp-angle: lift grips the object where it stands on the table, unturned "
                                "(--grasp-shift-x and --grasp-shift-z move the grip)");
  // The object's extent in its own frame: an object file's as measured, a built-in's measured so.
  std::optional<ObjectGeometry> geometry = r.object_geometry;
  if (!geometry) {
    if (measured && measured->contains(r.object_urdf)) {
      geometry = measured->at(r.object_urdf);
    } else {
      geometry = measure_object_file(r.object_urdf, "--object");
      if (measured) measured->emplace(r.object_urdf, *geometry);
    }
  }
  const ObjectGeometry& g = *geometry;
  const btVector3 grip = r.object_in_grip.inverse() * btVector3(0, 0, 0);  // on the object, unshifted
  const std::string object = builtin ? "the " + std::string(to_string(*builtin)) : r.object.file().string();
  if (p.shift_x != 0.0)
    require_grip_on_face(p.shift_x, double(grip.x()), double(g.low.x()), double(g.high.x()), "--grasp-shift-x", 'x',
                         object);
  if (p.shift_z != 0.0)
    require_grip_on_face(p.shift_z, double(grip.z()), double(g.low.z()), double(g.high.z()), "--grasp-shift-z", 'z',
                         object);
  const double angle = p.angle_deg * std::numbers::pi / 180.0;
  const btTransform turn(btQuaternion(btVector3(0, 1, 0), btScalar(angle)));
  const btTransform shift(btQuaternion::getIdentity(), btVector3(btScalar(p.shift_x), 0, btScalar(p.shift_z)));
  r.object_in_grip = turn * shift * r.object_in_grip;
  // R_y(phi) (e + dx, dz), in double from the inputs (not from the float transform above).
  const double x = r.offset + p.shift_x, z = p.shift_z;
  r.centre_of_mass_x = x * std::cos(angle) + z * std::sin(angle);
  r.centre_of_mass_z = -x * std::sin(angle) + z * std::cos(angle);
}

// v without its component along the unit (or zero) vector axis.
btVector3 across(const btVector3& axis, const btVector3& v) { return v - axis * axis.dot(v); }

btVector3 point_velocity(const btRigidBody& body, const btVector3& point) {
  return body.getLinearVelocity() +
         body.getAngularVelocity().cross(point - body.getCenterOfMassPosition());
}

}  // namespace

std::optional<Extent> extent_along(const btCollisionObject& body, const btVector3& direction) {
  return shape_extent(*body.getCollisionShape(), body.getWorldTransform(), direction);
}

ObjectGeometry measure_object_file(const std::filesystem::path& file, std::string_view option) {
  const std::string named = std::string(option) + ": ";
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  std::optional<UrdfModel> model;  // removed from the world before the world goes
  try {
    model.emplace(UrdfModel::load(file.string(), world));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(named + e.what());
  }
  if (!model->fingertips().empty())
    throw std::invalid_argument(named + file.string() +
                                ": has softfinger:fingertip elements: a gripper, not an object to grasp (a "
                                "gripper goes to --urdf)");
  ObjectGeometry g;
  g.root_link = root_link(*model);
  const std::vector<std::string> links = model->link_names();
  g.links = int(links.size());
  double moment[3] = {0.0, 0.0, 0.0};
  std::optional<Extent> extents[3];
  for (const std::string& link : links) {
    const btRigidBody& body = model->body(link);
    const double mass = 1.0 / double(body.getInvMass());
    g.mass += mass;
    for (int i = 0; i < 3; ++i) {
      moment[i] += mass * double(body.getCenterOfMassPosition()[i]);
      btVector3 axis(0, 0, 0);
      axis[i] = 1;
      if (const auto extent = extent_along(body, axis)) extents[i] = merged(extents[i], *extent);
    }
  }
  if (!extents[0])
    throw std::invalid_argument(named + file.string() + ": no link has a <collision>: nothing to grasp");
  for (int i = 0; i < 3; ++i) {
    g.centre_of_mass[i] = btScalar(moment[i] / g.mass);
    g.low[i] = btScalar(extents[i]->first);
    g.high[i] = btScalar(extents[i]->second);
  }
  return g;
}

ResolvedScenario resolve(const ScenarioOptions& options, ObjectGeometries* measured) {
  ResolvedScenario r;
  r.options = options;
  const Scenario s = options.scenario;
  const bool needs_bar = s == Scenario::pivot || s == Scenario::wrist_rotate;
  r.object = options.object.value_or(needs_bar ? GraspObject::bar : GraspObject::box);
  const std::optional<GraspObject> builtin = r.object.builtin();
  if (builtin && needs_bar && *builtin != GraspObject::bar)
    throw std::invalid_argument("--object: " + std::string(to_string(s)) + " needs the bar (got " +
                                std::string(to_string(*builtin)) + ")");
  if (builtin && options.offset && *builtin != GraspObject::bar)
    throw std::invalid_argument("--offset: only the bar has a centre-of-mass offset (object is " +
                                std::string(to_string(*builtin)) + ")");
  if (options.grip_force) models::require_positive(*options.grip_force, "--grip-force");
  if (options.mu) models::require_friction_coefficient(*options.mu, "--mu");
  if (options.k) models::require_shape_factor(*options.k, "--k");
  if (options.mass) models::require_positive(*options.mass, "--mass");
  if (options.native_rolling_friction) {
    if (options.friction != plugin::ContactFriction::native)
      throw std::invalid_argument("--native-rolling-friction: only with --friction native");
    models::require_positive(*options.native_rolling_friction, "--native-rolling-friction");
  }
  if (options.wrist_angle_deg) {
    if (s != Scenario::wrist_rotate)
      throw std::invalid_argument("--wrist-angle: only wrist-rotate turns the wrist (the scenario is " +
                                  std::string(to_string(s)) + ")");
    if (!(*options.wrist_angle_deg >= 0.0 && *options.wrist_angle_deg <= 90.0))
      throw std::invalid_argument("--wrist-angle: must be from 0 to 90 degrees from hanging (got " +
                                  exact_number(*options.wrist_angle_deg) + ")");
  }
  models::require_positive(options.time_step, "dt");
  if (options.solver_iterations < 1)
    throw std::invalid_argument("solver_iterations: must be >= 1 (got " +
                                std::to_string(options.solver_iterations) + ")");
  if (builtin == GraspObject::bar) {
    r.offset = options.offset.value_or(kDefaultOffset);
    if (!std::isfinite(r.offset) || std::abs(r.offset) > kMaxBarOffset)
      throw std::invalid_argument("--offset: must be within +-" + exact_number(kMaxBarOffset) +
                                  " m, inside the bar (got " + exact_number(r.offset) + ")");
  }
  if (r.object.is_file()) {
    const std::filesystem::path& file = r.object.file();
    if (measured && measured->contains(file)) {
      r.object_geometry = measured->at(file);
    } else {
      r.object_geometry = measure_object_file(file, "--object");
      if (measured) measured->emplace(file, *r.object_geometry);
    }
    place_object_file(r, *r.object_geometry);
  }
  r.gripper_urdf = options.gripper_urdf.empty()
                       ? options.urdf_dir /
                             ("gripper_" + std::string(models::to_string(options.shape)) + ".urdf")
                       : options.gripper_urdf;
  r.object_urdf = builtin ? options.urdf_dir / object_file(*builtin) : r.object.file();
  perturb_grasp(r, measured);
  r.table = s == Scenario::lift;
  r.grip_force = options.grip_force.value_or(default_grip_force(s));
  // wrist-rotate starts with the bar hanging: pitch +90 degrees turns the gripper's x (the bar's
  // axis, centre of mass at +x) to -z. Turning back to 0 raises the bar to horizontal.
  r.pitch_start = s == Scenario::wrist_rotate ? 0.5 * std::numbers::pi : 0.0;
  return r;
}

ScenarioScene::ScenarioScene(const ResolvedScenario& scenario)
    : scenario_(scenario), dt_(scenario.options.time_step) {
  collision_configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_configuration_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<plugin::SoftFingerSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), collision_configuration_.get());
  solver_->attach(*world_);
  // One solver call for the whole world instead of one per island: Bullet looks for each island's
  // constraints by walking the whole sorted list, so a URDF of n links held by joints to a fixed
  // base (n islands, n constraints) cost n^2 a step (scenario_bench, a hold with 1,000 such
  // links: 7.4 s split into islands, 4.7 s as one).
  world_->getSimulationIslandManager()->setSplitIslands(false);
  solver_->set_joint_coupling(scenario_.options.joint_coupling);
  solver_->set_contact_friction(scenario_.options.friction);
  world_->setGravity(btVector3(0, 0, btScalar(-kGravity)));
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = scenario_.options.solver_iterations;
  info.m_splitImpulse = scenario_.options.split_impulse ? 1 : 0;
  const auto set_mode = [&info](int flag, bool on) {
    info.m_solverMode = on ? (info.m_solverMode | flag) : (info.m_solverMode & ~flag);
  };
  set_mode(SOLVER_USE_WARMSTARTING, scenario_.options.warm_starting);
  set_mode(SOLVER_RANDMIZE_ORDER, scenario_.options.randomize_order);
  // Bullet's own friction with one friction direction per point (Bullet's default) leaves the
  // other tangent frictionless, and a held object slides out along it; grasping setups turn the
  // second direction on (PyBullet does by default). The soft finger does not use Bullet's rows.
  if (scenario_.options.friction == plugin::ContactFriction::native)
    set_mode(SOLVER_USE_2_FRICTION_DIRECTIONS, true);

  UrdfLoadOptions gripper_options;
  gripper_options.fixed_base = true;
  gripper_options.base_pose = scenario_.wrist_start;
  gripper_model_.emplace(
      UrdfModel::load(scenario_.gripper_urdf.string(), *world_, gripper_options));
  handle_ = std::make_unique<GripperHandle>(*gripper_model_);
  record_patch_frame_in_palm();
  pitch_ = scenario_.pitch_start;
  handle_->set_wrist_angles(0.0, pitch_);

  // Both fingertips with the command's overrides; the loader's descriptions otherwise.
  for (int side = 0; side < 2; ++side) {
    const LoadedFingertip& tip =
        handle_->fingertip(side == 0 ? FingerSide::left : FingerSide::right);
    plugin::FingertipDescription description = tip.description;
    if (description.shape != scenario_.options.shape)
      throw std::invalid_argument(
          "--fingertip: " + std::string(models::to_string(scenario_.options.shape)) + ", but " +
          scenario_.gripper_urdf.string() + " has " +
          std::string(models::to_string(description.shape)) + " fingertips");
    if (scenario_.options.limit_surface) description.limit_surface = *scenario_.options.limit_surface;
    if (scenario_.options.mu) description.mu = *scenario_.options.mu;
    if (scenario_.options.k) description.k = *scenario_.options.k;
    solver_->register_fingertip(*tip.body, description);
    tips_[side] = tip.body;
    if (side == 0) fingertip_ = description;
  }

  // The object at the grip point (the palm frame's origin), in the palm's orientation.
  const btTransform grip_frame = gripper_model_->link_world_transform("palm");
  load_object(grip_frame);
  measure_object_in_grasp(grip_frame);
  const bool perturbed = scenario_.options.grasp.perturbed();
  if (perturbed && fingertip_.shape == models::FingertipShape::hemicylinder)
    contact_length_ = contact_length_on_face(grip_frame);
  if (scenario_.object.is_file() || perturbed) require_object_clear_of_gripper();
  if (scenario_.options.friction == plugin::ContactFriction::native) use_native_friction();

  // Relative motion until grasp() sets the real reference: the object in the left tip's frame now.
  grip_centre_in_object_ = object_body_->getWorldTransform().inverse() * grip_frame.getOrigin();
  reference_in_tip_ = tips_[0]->getWorldTransform().inverse() * object_body_->getWorldTransform();

  if (scenario_.table) {
    const btScalar half = btScalar(0.5 * kTableThickness);
    table_shape_ = std::make_unique<btBoxShape>(
        btVector3(btScalar(kTableHalfSize), btScalar(kTableHalfSize), half));
    const btVector3 top_centre(grip_frame.getOrigin().x(), grip_frame.getOrigin().y(),
                               btScalar(object_bottom_));
    // The object's lowest point includes its collision margin: the table top sits at the margin's
    // edge.
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, table_shape_.get(),
                                                  btVector3(0, 0, 0));
    info.m_startWorldTransform =
        btTransform(btQuaternion::getIdentity(), top_centre - btVector3(0, 0, half));
    info.m_friction = btScalar(kTableFriction);
    table_ = std::make_unique<btRigidBody>(info);
    world_->addRigidBody(table_.get());
  }
}

// The object's URDF at the grip frame: a built-in with its link frame at the grip point (the bar's
// centre of mass at the offset), an object file where resolve() placed it.
void ScenarioScene::load_object(const btTransform& grip_frame) {
  const std::optional<GraspObject> builtin = scenario_.object.builtin();
  UrdfLoadOptions object_options;
  object_options.base_pose = grip_frame * scenario_.object_in_grip;
  object_link_ = builtin ? std::string(to_string(*builtin)) : scenario_.object_geometry->root_link;
  if (builtin == GraspObject::bar) object_options.centre_of_mass[object_link_] = {scenario_.offset, 0.0, 0.0};
  try {
    object_model_.emplace(UrdfModel::load(scenario_.object_urdf.string(), *world_, object_options));
  } catch (const std::invalid_argument& e) {
    if (builtin) throw;
    throw std::invalid_argument("--object: " + std::string(e.what()));
  }
  object_body_ = &object_model_->body(object_link_);
  object_bodies_ = {object_body_};
  for (const std::string& link : object_model_->link_names())
    if (link != object_link_) object_bodies_.push_back(&object_model_->body(link));
  for (btRigidBody* body : object_bodies_) body->setActivationState(DISABLE_DEACTIVATION);
  if (scenario_.options.mass) set_object_mass(*scenario_.options.mass);
  mass_ = 0.0;
  for (const btRigidBody* body : object_bodies_) mass_ += 1.0 / double(body->getInvMass());
}

// Same shapes, another density: every link's mass and inertia scaled by the same factor.
void ScenarioScene::set_object_mass(double mass) {
  double urdf_mass = 0.0;
  for (const btRigidBody* body : object_bodies_) urdf_mass += 1.0 / double(body->getInvMass());
  for (btRigidBody* body : object_bodies_) {
    const double link_mass = 1.0 / double(body->getInvMass());
    const double scaled = mass * (link_mass / urdf_mass);
    body->setMassProps(btScalar(scaled), body->getLocalInertia() * btScalar(scaled / link_mass));
    body->updateInertiaTensor();
  }
}

// An object file that reaches into the open gripper (wider than its opening, or up into the palm)
// would be thrown out by the solver at the first step: refused instead. A query only: it leaves
// the world's pairs and manifolds as they were.
void ScenarioScene::require_object_clear_of_gripper() const {
  struct Deepest : btCollisionWorld::ContactResultCallback {
    double distance = 0.0;
    btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      distance = std::min(distance, double(point.getDistance()));
      return 0;
    }
  };
  // Named by the perturbation that put it there, if any; else by the object file.
  const GraspPerturbation& perturbation = scenario_.options.grasp;
  const std::string where =
      perturbation.perturbed()
          ? perturbation_options(perturbation) + ": " +
                (scenario_.object.is_file() ? "" : "the " + to_string(scenario_.object) + " (") +
                scenario_.object_urdf.string() + (scenario_.object.is_file() ? "" : ")") + " as perturbed"
          : "--object: " + scenario_.object_urdf.string();
  for (const std::string& link : gripper_model_->link_names()) {
    btRigidBody& part = gripper_model_->body(link);
    for (btRigidBody* body : object_bodies_) {
      Deepest deepest;
      world_->contactPairTest(body, &part, deepest);
      if (deepest.distance < -kGripperClearance)
        throw std::invalid_argument(where + " reaches into the open gripper's link '" + link + "' by " +
                                    exact_number(-deepest.distance) + " m where it is gripped (it is " +
                                    exact_number(grasped_width_) + " m across the grip axis)");
    }
  }
}

// Along the unit direction `d` of the world: the extent of every link of the object.
std::pair<double, double> ScenarioScene::object_extent(const btVector3& d) const {
  std::optional<std::pair<double, double>> out;
  for (const btRigidBody* body : object_bodies_)
    if (const auto extent = extent_along(*body, d)) out = merged(out, *extent);
  return out.value_or(std::pair{0.0, 0.0});
}

// The grasped width, the lift's table height and the hemicylinder's length in contact.
void ScenarioScene::measure_object_in_grasp(const btTransform& grip_frame) {
  const auto [near_side, far_side] = object_extent(grip_frame.getBasis() * grip_normal_in_palm_);
  grasped_width_ = far_side - near_side;
  const std::array<double, 3> a = plugin::unit_axis(fingertip_);
  const btVector3 axis = tips_[0]->getWorldTransform().getBasis() *
                         btVector3(btScalar(a[0]), btScalar(a[1]), btScalar(a[2]));
  const bool hemicylinder = fingertip_.shape == models::FingertipShape::hemicylinder;
  if (scenario_.object.builtin()) {
    btVector3 low, high;
    object_body_->getCollisionShape()->getAabb(object_body_->getWorldTransform(), low, high);
    object_bottom_ = double(low.z());
    // The length of the cylinder in contact: the object's extent along the fingertip axis (the
    // scenes keep objects aligned with the gripper), at most the fingertip's length.
    const btVector3 extent = high - low;
    const double along = std::abs(double(extent.x() * axis.x())) +
                         std::abs(double(extent.y() * axis.y())) +
                         std::abs(double(extent.z() * axis.z()));
    if (hemicylinder) contact_length_ = std::min(fingertip_.length, along);
    return;
  }
  object_bottom_ = object_extent(btVector3(0, 0, 1)).first;
  if (!hemicylinder) return;
  // The part of the cylinder's length within the object's extent along its axis (its middle is
  // the fingertip body's centre).
  const auto [low, high] = object_extent(axis);
  const double middle = double(axis.dot(tips_[0]->getCenterOfMassPosition()));
  const double half = 0.5 * fingertip_.length;
  contact_length_ = low <= middle - half && middle + half <= high
                        ? fingertip_.length
                        : std::max(0.0, std::min(middle + half, high) - std::max(middle - half, low));
}

// A perturbed grasp's hemicylinder contact length: the part of the fingertip's axis (through its
// centre, the fingertip's length long) within the object's extent along the object's own x and z,
// the face the fingertips close on; shorter where the shifted or turned contact runs past an edge.
// In the palm frame (the fingertip as loaded, the object where resolve() placed it), not from the
// fingertip's body, which follows a moved wrist (wrist-rotate's start) only as the world steps.
double ScenarioScene::contact_length_on_face(const btTransform& grip_frame) const {
  const btVector3 centre = grip_frame * tip_centre_in_palm_;
  const btVector3 axis = grip_frame.getBasis() * tip_axis_in_palm_;
  const btMatrix3x3 object_basis = grip_frame.getBasis() * scenario_.object_in_grip.getBasis();
  const double half = 0.5 * fingertip_.length;
  double from = -half, to = half;  // along the axis from the fingertip's centre (m)
  for (const int i : {0, 2}) {
    const btVector3 direction = object_basis.getColumn(i);
    const auto [low, high] = object_extent(direction);
    const double at = double(direction.dot(centre)), along = double(direction.dot(axis));
    if (std::abs(along) < 1e-9) {  // the axis runs along the edges of this extent
      if (at < low || at > high) return 0.0;
      continue;
    }
    const double a = (low - at) / along, b = (high - at) / along;
    from = std::max(from, std::min(a, b));
    to = std::min(to, std::max(a, b));
  }
  if (from == -half && to == half) return fingertip_.length;
  return std::max(0.0, to - from);
}

bool ScenarioScene::is_object(const btCollisionObject* body) const {
  return std::find(object_bodies_.begin(), object_bodies_.end(), body) != object_bodies_.end();
}

// Bullet's friction on the fingertips, as PinchScene sets it: the combined friction of two bodies
// is the product of theirs (the object has 1: UrdfLoadOptions::friction), the combined spinning
// friction spinning(tip) * friction(object) (btManifoldResult), and Bullet makes spinning rows
// only where the rolling friction is > 0, so that gets the same value unless the options say
// otherwise.
void ScenarioScene::use_native_friction() {
  const PatchCapacity capacity = patch_capacity(fingertip_, contact_length_, scenario_.grip_force);
  native_spinning_friction_ = capacity.moment_limit / scenario_.grip_force;  // lambda a mu
  native_rolling_friction_ =
      scenario_.options.native_rolling_friction.value_or(native_spinning_friction_);
  for (btRigidBody* tip : tips_) {
    tip->setFriction(btScalar(fingertip_.mu));
    tip->setSpinningFriction(btScalar(native_spinning_friction_));
    tip->setRollingFriction(btScalar(native_rolling_friction_));
  }
}

ScenarioScene::~ScenarioScene() {
  if (table_) world_->removeRigidBody(table_.get());
  // Models remove their bodies from the world; the solver must outlive them.
  handle_.reset();
  object_model_.reset();
  gripper_model_.reset();
  world_.reset();
  solver_.reset();
}

void ScenarioScene::set_wrist_pitch(double pitch) {
  pitch_ = pitch;
  handle_->set_wrist_angles(0.0, pitch);
}

void ScenarioScene::set_lift(double z) { handle_->set_lift(z); }

// The patch frame in the palm's, fixed since the fingers slide along the grip axis: the cylinder
// axis and the normal, for gravity_in_patch(). Read as loaded, while every link is where the URDF
// puts it (the wrist at 0; the fingertips follow a moved wrist only as the simulation steps).
void ScenarioScene::record_patch_frame_in_palm() {
  const btMatrix3x3 palm_basis = gripper_model_->link_world_transform("palm").getBasis();
  const LoadedFingertip& left = handle_->fingertip(FingerSide::left);
  const LoadedFingertip& right = handle_->fingertip(FingerSide::right);
  const std::array<double, 3> a = plugin::unit_axis(left.description);
  tip_axis_in_palm_ =
      palm_basis.transpose() * (left.body->getWorldTransform().getBasis() *
                                btVector3(btScalar(a[0]), btScalar(a[1]), btScalar(a[2])));
  const btTransform palm = gripper_model_->link_world_transform("palm");
  tip_centre_in_palm_ = palm.inverse() * left.body->getCenterOfMassPosition();
  const btVector3 between = right.body->getCenterOfMassPosition() - left.body->getCenterOfMassPosition();
  if (between.length2() > btScalar(0)) grip_normal_in_palm_ = palm_basis.transpose() * between.normalized();
}

double load_angle_from_axis(InPlaneDirection direction) {
  return std::atan2(std::abs(direction.across_axis), std::abs(direction.along_axis));
}

InPlaneDirection ScenarioScene::gravity_in_patch(double pitch) {
  // The palm is kinematic: it moves at once, and back before anything has stepped.
  const double now = pitch_;
  handle_->set_wrist_angles(0.0, pitch);
  const btMatrix3x3 palm_basis = gripper_model_->link_world_transform("palm").getBasis();
  handle_->set_wrist_angles(0.0, now);
  const btVector3 down = palm_basis.transpose() * btVector3(0, 0, -1);
  const btVector3 across = grip_normal_in_palm_.cross(tip_axis_in_palm_);
  return {double(down.dot(tip_axis_in_palm_)), double(down.dot(across))};
}

void ScenarioScene::step() {
  world_->stepSimulation(btScalar(dt_), 0, btScalar(dt_));
  ++steps_;
  for (const plugin::PatchReport& r : solver_->patch_reports())
    if (r.outside_model) {
      ++steps_outside_model_;
      break;
    }
  if (scenario_.options.record_trace) record_trace();
}

void ScenarioScene::grasp(double grip_force) {
  const long settle_steps = std::lround(kGripSettleS / dt_);
  if (scenario_.table) {
    for (long i = 0; i < std::lround(kTableSettleS / dt_); ++i) step();
  } else {
    for (btRigidBody* body : object_bodies_) {
      body->setLinearFactor(btVector3(0, 0, 0));
      body->setAngularFactor(btVector3(0, 0, 0));
      body->setGravity(btVector3(0, 0, 0));
    }
  }
  handle_->set_grip_force(grip_force);
  // Closed: both fingertips have a patch, or (the object held still: how the coupled fingers
  // share the push on an immovable object is undetermined, and all of it can go to one side
  // while the other fingertip touches without force and reports no patch) one has and the
  // fingers have stopped: the left finger is watched, the right follows it through the mimic.
  long closing = 0;
  double last_left = handle_->finger_position(FingerSide::left);
  const auto closed = [&] {
    const bool left = patch(FingerSide::left).has_value(), right = patch(FingerSide::right).has_value();
    const double now = handle_->finger_position(FingerSide::left);
    const bool stopped = std::abs(now - last_left) < kStoppedFingerSpeed * dt_;
    last_left = now;
    return (left && right) || ((left || right) && stopped);
  };
  while (!closed()) {
    if (++closing > std::lround(kMaxClosingS / dt_))
      throw std::runtime_error(scenario_.gripper_urdf.string() + ": grasp: the fingertips did not reach the " +
                               (scenario_.object.is_file() ? "object " + scenario_.object_urdf.string()
                                                           : to_string(scenario_.object) + " (" +
                                                                 scenario_.object_urdf.string() + ")") +
                               " within " + exact_number(kMaxClosingS) + " s");
    step();
  }
  for (long i = 0; i < settle_steps; ++i) step();
  if (!scenario_.table) {
    for (btRigidBody* body : object_bodies_) {
      body->setLinearFactor(btVector3(1, 1, 1));
      body->setAngularFactor(btVector3(1, 1, 1));
    }
    const long fade = std::lround(kGravityFadeS / dt_);
    for (long i = 1; i <= fade; ++i) {
      const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * double(i) / double(fade));
      for (btRigidBody* body : object_bodies_) body->setGravity(btVector3(0, 0, btScalar(-kGravity * s)));
      step();
    }
    for (long i = 0; i < std::lround(kHoldSettleS / dt_); ++i) step();
  }
  // Reference for the relative motion: the grip centre between the fingertips, in the object.
  const btVector3 centre =
      btScalar(0.5) * (tips_[0]->getCenterOfMassPosition() + tips_[1]->getCenterOfMassPosition());
  grip_centre_in_object_ = object_body_->getWorldTransform().inverse() * centre;
  reference_in_tip_ = tips_[0]->getWorldTransform().inverse() * object_body_->getWorldTransform();
}

btVector3 ScenarioScene::grip_axis() const {
  const btVector3 axis = tips_[1]->getCenterOfMassPosition() - tips_[0]->getCenterOfMassPosition();
  return axis.length2() > btScalar(0) ? axis.normalized() : btVector3(0, 0, 0);
}

RelativeMotion ScenarioScene::relative_motion() const {
  RelativeMotion m = relative_motion(FingerSide::left);
  const btTransform& object_pose = object_body_->getWorldTransform();
  const btTransform now_in_tip = tips_[0]->getWorldTransform().inverse() * object_pose;
  // The slide in the tip's frame without its component along the grip axis: that is the
  // fingertip's indentation changing with the grip force, not slip.
  const btVector3 moved =
      now_in_tip * grip_centre_in_object_ - reference_in_tip_ * grip_centre_in_object_;
  m.slide = double(
      across(tips_[0]->getWorldTransform().getBasis().transpose() * grip_axis(), moved).length());
  // Rotation angle 2 atan2(|v|, |w|) of the relative quaternion: accurate near 0, unlike
  // Bullet's float acos (resolution ~1e-3 rad there).
  const btQuaternion turn = now_in_tip.getRotation() * reference_in_tip_.getRotation().inverse();
  const double vector_part = std::sqrt(double(turn.x()) * turn.x() + double(turn.y()) * turn.y() +
                                       double(turn.z()) * turn.z());
  m.turn = 2.0 * std::atan2(vector_part, std::abs(double(turn.w())));
  return m;
}

RelativeMotion ScenarioScene::relative_motion(FingerSide side) const {
  const btRigidBody& tip = *tips_[side == FingerSide::left ? 0 : 1];
  const btVector3 point = object_body_->getWorldTransform() * grip_centre_in_object_;
  RelativeMotion m;
  m.speed = double(
      across(grip_axis(), point_velocity(*object_body_, point) - point_velocity(tip, point)).length());
  m.spin = double((object_body_->getAngularVelocity() - tip.getAngularVelocity()).length());
  return m;
}

btTransform ScenarioScene::object_link_pose() const {
  return object_model_->link_world_transform(object_link_);
}

std::optional<plugin::PatchReport> ScenarioScene::patch(FingerSide side) const {
  const btCollisionObject* tip = tips_[side == FingerSide::left ? 0 : 1];
  std::optional<plugin::PatchReport> found;
  for (const plugin::PatchReport& r : solver_->patch_reports()) {
    if (r.fingertip != tip || !is_object(r.object)) continue;
    if (!found || r.normal_force > found->normal_force) found = r;
  }
  return found;
}

PatchesAtStep ScenarioScene::patches() const {
  PatchesAtStep out;
  out.time = time();
  for (int side = 0; side < 2; ++side)
    if (const auto r = patch(side == 0 ? FingerSide::left : FingerSide::right)) out.sides[side] = scenario_patch(*r);
  return out;
}

double ScenarioScene::largest_utilisation() const {
  double u = 0.0;
  for (const plugin::PatchReport& r : solver_->patch_reports())
    if (is_object(r.object)) u = std::max(u, r.utilisation);
  return u;
}

bool ScenarioScene::moving_in_grasp() const {
  const RelativeMotion m = relative_motion();
  return m.speed > kSlipSpeed || m.spin > kSlipSpin;
}

void ScenarioScene::record_trace() {
  TraceSample s;
  s.time = time();
  s.grip_force = handle_->grip_force();
  s.wrist_angle = pitch_;
  const RelativeMotion m = relative_motion();
  s.slide = m.slide;
  s.spin = m.turn;
  for (int side = 0; side < 2; ++side) {
    if (const auto r = patch(side == 0 ? FingerSide::left : FingerSide::right)) {
      TracePatch& p = s.patches[side];
      p.normal_force = r->normal_force;
      p.tangential_force = double(r->friction_force.length());
      p.moment = r->friction_moment;
      p.utilisation = r->utilisation;
      p.slipping = r->regime == plugin::PatchRegime::slip;
      p.outside_model = r->outside_model;
      p.shape = r->shape;
      p.half_width = r->half_width;
      p.semi_minor = r->semi_minor;
      p.object_surface = r->object_surface;
      p.cut_by_edge = r->cut_by_edge;
      p.half_length = r->half_length;
      p.indentation = r->indentation;
      const btVector3 offset =
          r->centre - object_body_->getWorldTransform() * grip_centre_in_object_;
      for (int i = 0; i < 3; ++i) p.centre_offset[i] = double(offset[i]);
    }
  }
  trace_.push_back(s);
}

}  // namespace softfinger::sim::detail

namespace softfinger::sim::detail {

GraspSnapshot snapshot(const ScenarioScene& scene) {
  GraspSnapshot s;
  const auto left = scene.patch(FingerSide::left);
  const auto right = scene.patch(FingerSide::right);
  if (left && right) {
    s.normal_force = 0.5 * (left->normal_force + right->normal_force);
    s.utilisation = std::max(left->utilisation, right->utilisation);
    s.mean_utilisation = 0.5 * (left->utilisation + right->utilisation);
  }
  return s;
}

bool OnsetDetector::update(const ScenarioScene& scene, double value) {
  const RelativeMotion m = scene.relative_motion();
  if (m.speed > kSlipSpeed || m.spin > kSlipSpin) {
    if (!streak_start_) {
      streak_start_ = value;
      streak_time_ = scene.time();
      if (!patches_before_) {  // moving from the first step watched: no still step before it
        patches_before_ = scene.patches();
        patches_at_ = PatchesAt::onset;
      }
    }
  } else {
    streak_start_.reset();
    patches_before_ = scene.patches();
    patches_at_ = PatchesAt::before_onset;
  }
  if (streak_start_ && (m.slide > kGrossSlide || m.turn > kGrossTurn)) {
    onset_ = streak_start_;
    onset_time_ = streak_time_;
    return true;
  }
  return false;
}

void record_patches(const PatchesAtStep& patches, PatchesAt at, ScenarioResult& result) {
  for (int side = 0; side < 2; ++side) result.patches[side] = patches.sides[side];
  result.patches_at = at;
  result.patches_time_s = patches.time;
}

void record_patches(const OnsetDetector& detector, ScenarioResult& result) {
  if (detector.patches_before()) record_patches(*detector.patches_before(), detector.patches_at(), result);
}

GripForceRampMeasurement record_grip_force_onset(const Onset& onset, double start, double predicted,
                                                 double utilisation_before, ScenarioResult& result) {
  GripForceRampMeasurement measured;
  result.slipped = onset.value.has_value();
  if (onset.value && onset.patches_before) record_patches(*onset.patches_before, onset.patches_at, result);
  if (onset.value && *onset.value >= start) {
    // Slipping at the starting force already: the onset is above it, not measured.
    measured.slipped_at_start_grip_force_N = start;
  } else if (onset.value) {
    measured.onset = GripForceOnset{.grip_force_N = *onset.value,
                                    .patch_normal_force_N = onset.before.normal_force,
                                    .utilisation_before_onset = utilisation_before,
                                    .onset_time_s = onset.time};
    result.ratio = *onset.value / predicted;
  }
  return measured;
}

Onset ramp_grip_force_down(ScenarioScene& scene, double start, double floor) {
  Onset onset;
  GripperHandle& gripper = scene.gripper();
  OnsetDetector detector;
  double force = start;
  gripper.set_grip_force(force);
  GraspSnapshot previous = snapshot(scene);
  const double dt = scene.time_step();
  bool found = detector.update(scene, force);
  const bool approach_band = scene.onset_at_full_utilisation();
  while (!found && force > floor) {
    const double rate = grip_ramp_rate(previous.mean_utilisation, approach_band);
    force *= 1.0 - rate * dt;
    gripper.set_grip_force(force);
    scene.step();
    found = detector.update(scene, force);
    if (!detector.moving()) previous = snapshot(scene);
  }
  if (found) {
    onset.value = detector.onset();
    onset.time = detector.onset_time();
    onset.before = previous;
    onset.patches_before = detector.patches_before();
    onset.patches_at = detector.patches_at();
  }
  return onset;
}

}  // namespace softfinger::sim::detail
