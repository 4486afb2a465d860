// URDF to Bullet (see softfinger/sim/urdf_loader.hpp for the mapping and the extension elements).
//
// Stages: read the file once; parse the softfinger:* elements (TinyXML2, urdf_extension.cpp) and
// the URDF proper (urdfdom, its console messages captured for our error); walk the tree from the
// root, checking each link and joint and deciding which links are kinematic; then create shapes,
// bodies and constraints and add them to the world.
#include "softfinger/sim/urdf_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "softfinger/plugin/soft_finger_solver.hpp"
#include "effort_drive.hpp"
#include "mesh_geometry.hpp"
#include "prismatic_coupling.hpp"
#include "urdf_check.hpp"
#include "urdfdom_reading.hpp"
#include "urdf_extension.hpp"

namespace softfinger::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// ---- reading ---------------------------------------------------------------------------------

std::string read_text_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::invalid_argument(path + ": cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// urdfdom reports problems through console_bridge rather than in its return value; this handler
// collects them while it parses so that they can go into our exception.
class ConsoleCapture final : public console_bridge::OutputHandler {
 public:
  struct Message {
    console_bridge::LogLevel level;
    std::string text;
  };

  ConsoleCapture() { console_bridge::useOutputHandler(this); }
  ~ConsoleCapture() override { console_bridge::restorePreviousOutputHandler(); }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    messages.push_back({level, text});
  }

  std::vector<Message> messages;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& text, const std::string& source) {
  std::vector<ConsoleCapture::Message> messages;
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  {
    ConsoleCapture capture;
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      exception_text = e.what();
    }
    messages = std::move(capture.messages);
  }
  if (!model) {
    std::string reason = exception_text;
    for (const auto& m : messages) {
      if (m.level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) continue;
      reason += (reason.empty() ? "" : "; ") + m.text;
    }
    throw std::invalid_argument(source + ": not a valid URDF: " +
                                (reason.empty() ? std::string("urdfdom gave no reason") : reason));
  }
  // Parsed: pass urdfdom's warnings on to whoever handles console output, as urdfdom would.
  for (const auto& m : messages)
    if (m.level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      console_bridge::log(source.c_str(), 0, m.level, "%s", m.text.c_str());
  return model;
}

// ---- conversions -----------------------------------------------------------------------------

btVector3 to_bt(const urdf::Vector3& v) {
  return btVector3(btScalar(v.x), btScalar(v.y), btScalar(v.z));
}

btTransform to_bt(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return btTransform(btQuaternion(btScalar(r.x), btScalar(r.y), btScalar(r.z), btScalar(r.w)),
                     to_bt(pose.position));
}

double norm(const urdf::Vector3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Rotation taking the x axis to `axis` (unit): the 6-dof constraint frame's x is the joint axis.
btMatrix3x3 x_to_axis(const btVector3& axis) {
  return btMatrix3x3(shortestArcQuat(btVector3(1, 0, 0), axis));
}

}  // namespace

// ---- the checked model -----------------------------------------------------------------------

// Internal records (a named namespace, not an anonymous one, because UrdfModel::Impl holds them).
namespace urdf_loading {

// A <collision> mesh, read and checked: its triangles (for the inertia) and its convex parts.
struct MeshCollision {
  detail::TriangleMesh mesh;  // collision frame, scaled; outward-facing when closed
  std::size_t unmatched_edges = 0;  // 0: closed
  // The vertices of each convex part, collision frame: one part (the mesh's own vertices) for a
  // convex mesh, HACD's parts for a concave one.
  std::vector<std::vector<detail::Point>> parts;
};

struct CollisionSpec {
  enum class Kind { box, cylinder, sphere, mesh } kind;
  btVector3 half_extents;  // box: half sizes; cylinder: (r, r, length / 2)
  double radius = 0.0;     // cylinder, sphere
  double length = 0.0;     // cylinder
  urdf::Pose origin;       // in the link frame
  // A hemicylinder fingertip's cylinder is simulated as a capsule of the same radius whose
  // straight part has the cylinder's length: Bullet's btCylinderShape tilts the contact normal
  // of a line contact and loses 2-9 % of the torque capacity (measured in the pinch scene); the
  // capsule's line contact is exact and its rounded ends lie beyond the fingertip's length.
  bool rounded_ends = false;
  std::string mesh_filename;                   // mesh: as written in the file, for messages
  std::shared_ptr<const MeshCollision> mesh;   // mesh
};

// One URDF link and its body.
struct LinkRecord {
  std::string name;
  int parent_joint = -1;  // index into joints, -1 for the root
  bool kinematic = false;
  bool has_inertial = false;
  double mass = 0.0;
  btTransform body_in_link = btTransform::getIdentity();  // centre of mass, principal axes
  btVector3 principal_inertia{0, 0, 0};
  LinkInertia inertia;  // the same in double precision, link frame (UrdfModel::link_inertia)
  std::vector<CollisionSpec> collisions;
  btTransform link_world = btTransform::getIdentity();  // kinematic links: kept up to date
  std::unique_ptr<btRigidBody> body;
};

// One URDF joint and its constraint.
struct JointRecord {
  std::string name;
  JointType type = JointType::fixed;
  JointDrive drive = JointDrive::passive;
  int parent_link = -1;
  int child_link = -1;
  btTransform origin = btTransform::getIdentity();  // joint frame in the parent link frame
  btVector3 axis{1, 0, 0};                          // unit, joint frame
  double lower = -kInfinity;
  double upper = kInfinity;
  double effort_limit = 0.0;
  double velocity_limit = 0.0;
  double position = 0.0;  // kinematic: the set value; others: the initial value
  double effort = 0.0;    // effort drives: the setpoint
  // <mimic>: this joint follows `mimic_of` as q = multiplier * q_leader + offset.
  std::string mimic_of;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
  btTransform frame_in_parent = btTransform::getIdentity();  // of the constraint, body frames
  btTransform frame_in_child = btTransform::getIdentity();
  std::unique_ptr<btTypedConstraint> constraint;
  std::unique_ptr<detail::PrismaticCoupling> coupling;  // a mimic's, owned by the follower
  std::unique_ptr<detail::EffortDrive> effort_drive;     // effort drives
  btGeneric6DofSpring2Constraint* six_dof = nullptr;    // revolute, continuous, prismatic
};

}  // namespace urdf_loading

using urdf_loading::CollisionSpec;
using urdf_loading::JointRecord;
using urdf_loading::LinkRecord;

// Models without self-collision keep their links apart by a collision-filter bit of their own
// in the broadphase (constant work per pair; a per-pair ignore list made every pair check walk a
// list as long as the model). Bullet lets a pair of proxies
// overlap only if each one's group meets the other's mask: a link's group is its model's bit
// alone and its mask everything but that bit (and, for a kinematic link, but the static bodies,
// as Bullet's own filter does), so the model's links never pair with each other and pair with
// everything else. Bits 6 to 30 (above Bullet's named filters), each taken by at most one model
// per world at a time.
namespace {
class CollisionGroupBits {
 public:
  static int take(const btCollisionWorld* world, const std::string& source) {
    const std::lock_guard<std::mutex> lock(mutex_);
    unsigned& used = used_[world];
    for (int bit = kFirstBit; bit <= kLastBit; ++bit)
      if ((used & (1u << bit)) == 0) {
        used |= 1u << bit;
        return 1 << bit;
      }
    throw std::runtime_error(source + ": more than " + std::to_string(kLastBit - kFirstBit + 1) +
                             " models without self-collision in one world (each needs a collision-filter bit)");
  }
  static void give_back(const btCollisionWorld* world, int group) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = used_.find(world);
    if (it == used_.end()) return;
    it->second &= ~static_cast<unsigned>(group);
    if (it->second == 0) used_.erase(it);
  }

 private:
  static constexpr int kFirstBit = 6, kLastBit = 30;
  static inline std::mutex mutex_;
  static inline std::map<const btCollisionWorld*, unsigned> used_;
};
}  // namespace

struct UrdfModel::Impl {
  btDiscreteDynamicsWorld* world = nullptr;
  std::string name;
  std::string source;
  btTransform base_pose = btTransform::getIdentity();
  // Declaration order is destruction order reversed: constraints go before the bodies they hold,
  // bodies before their shapes.
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<LinkRecord> links;  // parents before children, links[0] is the root
  std::vector<JointRecord> joints;
  std::map<std::string, int, std::less<>> link_index;
  std::map<std::string, int, std::less<>> joint_index;
  std::vector<LoadedFingertip> fingertips;
  int collision_group = 0;  // this model's collision-filter bit (0: self-collision on)

  ~Impl() {
    if (world == nullptr) return;
    for (auto& joint : joints) {
      if (joint.coupling) world->removeConstraint(joint.coupling.get());
      if (joint.effort_drive) world->removeConstraint(joint.effort_drive.get());
      if (joint.constraint) world->removeConstraint(joint.constraint.get());
    }
    for (auto& link : links)
      if (link.body) world->removeRigidBody(link.body.get());
    if (collision_group != 0) CollisionGroupBits::give_back(world, collision_group);
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::invalid_argument(source + ": " + problem);
  }
  [[noreturn]] void fail_link(const std::string& link, const std::string& problem) const {
    fail("link '" + link + "': " + problem);
  }
  [[noreturn]] void fail_joint(const std::string& joint, const std::string& problem) const {
    fail("joint '" + joint + "': " + problem);
  }
  [[noreturn]] void fail_mesh(const std::string& link, const std::string& filename,
                              const std::string& problem) const {
    fail_link(link, "mesh '" + filename + "': " + problem);
  }

  const LinkRecord& link(std::string_view link_name) const {
    const auto it = link_index.find(link_name);
    if (it == link_index.end()) fail("unknown link '" + std::string(link_name) + "'");
    return links[std::size_t(it->second)];
  }
  JointRecord& joint(std::string_view joint_name) {
    const auto it = joint_index.find(joint_name);
    if (it == joint_index.end()) fail("unknown joint '" + std::string(joint_name) + "'");
    return joints[std::size_t(it->second)];
  }
  const JointRecord& joint(std::string_view joint_name) const {
    return const_cast<Impl*>(this)->joint(joint_name);
  }

  void build(const urdf::ModelInterface& model, const detail::UrdfExtension& extension,
             const UrdfLoadOptions& options);
  void add_tree(const urdf::ModelInterface& model, const UrdfLoadOptions& options);
  void read_link(const urdf::Link& link, LinkRecord& record, const UrdfLoadOptions& options) const;
  std::shared_ptr<const urdf_loading::MeshCollision> read_mesh(const std::string& link,
                                                               const urdf::Mesh& mesh) const;
  void inertia_from_mesh(LinkRecord& link, double density) const;
  void read_joint(const urdf::Joint& joint, JointRecord& record) const;
  void apply_drives(const detail::UrdfExtension& extension, const UrdfLoadOptions& options);
  void update_link_poses(bool kinematic_only);
  void create_bodies(const UrdfLoadOptions& options);
  void check_centre_of_mass_inside(const LinkRecord& link, const btCollisionShape& shape) const;
  btCollisionShape* create_shape(const LinkRecord& link);
  void round_hemicylinder_fingertips(const detail::UrdfExtension& extension);
  void create_constraints();
  void check_mimic(const JointRecord& follower) const;
  void create_couplings();
  void create_fingertips(const detail::UrdfExtension& extension);
  void check_fingertip_geometry(const detail::FingertipElement& element,
                                const LinkRecord& link) const;
  void move_kinematic_bodies();
};

namespace {

btTransform joint_motion(const JointRecord& joint, double position) {
  switch (joint.type) {
    case JointType::fixed:
      return btTransform::getIdentity();
    case JointType::prismatic:
      return btTransform(btQuaternion::getIdentity(), joint.axis * btScalar(position));
    case JointType::revolute:
    case JointType::continuous:
      return btTransform(btQuaternion(joint.axis, btScalar(position)));
  }
  return btTransform::getIdentity();
}

std::string number_text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace

// ---- reading links and joints ----------------------------------------------------------------

void UrdfModel::Impl::read_link(const urdf::Link& link, LinkRecord& record,
                                const UrdfLoadOptions& options) const {
  record.name = link.name;
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) fail_link(link.name, "a <collision> without geometry");
    CollisionSpec spec{};
    spec.origin = collision->origin;
    const urdf::Geometry& g = *collision->geometry;
    if (g.type == urdf::Geometry::BOX) {
      const auto& box = static_cast<const urdf::Box&>(g);
      if (!(box.dim.x > 0 && box.dim.y > 0 && box.dim.z > 0) || !finite(box.dim))
        fail_link(link.name, "box size must be positive");
      spec.kind = CollisionSpec::Kind::box;
      spec.half_extents = to_bt(box.dim) * btScalar(0.5);
    } else if (g.type == urdf::Geometry::CYLINDER) {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(g);
      if (!(cylinder.radius > 0 && cylinder.length > 0) || !std::isfinite(cylinder.radius) ||
          !std::isfinite(cylinder.length))
        fail_link(link.name, "cylinder radius and length must be positive");
      spec.kind = CollisionSpec::Kind::cylinder;
      spec.radius = cylinder.radius;
      spec.length = cylinder.length;
      spec.half_extents = btVector3(btScalar(cylinder.radius), btScalar(cylinder.radius),
                                    btScalar(cylinder.length / 2));
    } else if (g.type == urdf::Geometry::SPHERE) {
      const auto& sphere = static_cast<const urdf::Sphere&>(g);
      if (!(sphere.radius > 0) || !std::isfinite(sphere.radius))
        fail_link(link.name, "sphere radius must be positive");
      spec.kind = CollisionSpec::Kind::sphere;
      spec.radius = sphere.radius;
    } else if (g.type == urdf::Geometry::MESH) {
      const auto& mesh = static_cast<const urdf::Mesh&>(g);
      spec.kind = CollisionSpec::Kind::mesh;
      spec.mesh_filename = mesh.filename;
      spec.mesh = read_mesh(link.name, mesh);
    } else {
      fail_link(link.name, "unknown collision geometry (box, cylinder, sphere, mesh)");
    }
    record.collisions.push_back(spec);
  }

  if (!link.inertial) return;
  const urdf::Inertial& inertial = *link.inertial;
  record.has_inertial = true;
  record.mass = inertial.mass;
  urdf::Pose com = inertial.origin;
  if (const auto it = options.centre_of_mass.find(link.name); it != options.centre_of_mass.end()) {
    com.position = urdf::Vector3(it->second[0], it->second[1], it->second[2]);
    if (!finite(com.position)) fail_link(link.name, "centre_of_mass override must be finite");
  }
  // Principal axes: old = rot * diag * rot^T (btMatrix3x3::diagonalize), so the body frame is the
  // inertial frame turned by rot.
  btMatrix3x3 tensor(btScalar(inertial.ixx), btScalar(inertial.ixy), btScalar(inertial.ixz),
                     btScalar(inertial.ixy), btScalar(inertial.iyy), btScalar(inertial.iyz),
                     btScalar(inertial.ixz), btScalar(inertial.iyz), btScalar(inertial.izz));
  btMatrix3x3 rot;
  tensor.diagonalize(rot, btScalar(1e-9), 32);
  record.principal_inertia = btVector3(tensor[0][0], tensor[1][1], tensor[2][2]);
  record.body_in_link = to_bt(com) * btTransform(rot);

  // The same in double precision, for link_inertia: the tensor R I R^T in the link's axes, R the
  // <inertial> origin's rotation (its columns the inertial frame's axes in the link frame).
  const double in_inertial_frame[3][3] = {{inertial.ixx, inertial.ixy, inertial.ixz},
                                          {inertial.ixy, inertial.iyy, inertial.iyz},
                                          {inertial.ixz, inertial.iyz, inertial.izz}};
  double axes[3][3];  // axes[k] = R e_k
  for (int k = 0; k < 3; ++k) {
    const urdf::Vector3 e(k == 0, k == 1, k == 2);
    const urdf::Vector3 column = com.rotation * e;
    axes[k][0] = column.x;
    axes[k][1] = column.y;
    axes[k][2] = column.z;
  }
  record.inertia.mass = inertial.mass;
  record.inertia.centre_of_mass = {com.position.x, com.position.y, com.position.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) sum += axes[k][i] * in_inertial_frame[k][l] * axes[l][j];
      record.inertia.inertia[std::size_t(i)][std::size_t(j)] = sum;
    }
}

namespace {

// Where the file of a <mesh filename> is (the rules are in urdf_loader.hpp). Throws
// std::invalid_argument with the problem alone.
std::string resolve_mesh_path(const std::string& filename, const std::string& urdf_path) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::path folder = fs::absolute(fs::path(urdf_path), error).parent_path();
  if (error) folder = fs::path(urdf_path).parent_path();
  const std::string package = "package://", file = "file://";
  if (filename.rfind(package, 0) == 0) {
    const std::string rest = filename.substr(package.size());
    const std::size_t slash = rest.find('/');
    if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size())
      throw std::invalid_argument("package:// needs a package name and a path after it");
    // No ROS package path to find NAME in: REST is looked for beside the URDF and in the folders
    // above it, nearest first, as a package's meshes/ usually sit beside or above its urdf/.
    const fs::path relative = fs::path(rest.substr(slash + 1));
    std::string tried;
    fs::path base = folder.lexically_normal();
    for (int up = 0; up <= 3; ++up) {
      const fs::path candidate = base / relative;
      if (fs::exists(candidate, error)) return candidate.string();
      tried += (tried.empty() ? "'" : ", '") + candidate.string() + "'";
      if (!base.has_relative_path()) break;  // at the root
      base = base.parent_path();
    }
    throw std::invalid_argument("file not found (package://: looked for " + tried + ")");
  }
  if (filename.rfind(file, 0) == 0) return filename.substr(file.size());
  if (const std::size_t scheme = filename.find("://"); scheme != std::string::npos)
    throw std::invalid_argument("unsupported URI scheme '" + filename.substr(0, scheme + 3) +
                                "' (package://, file:// or a path)");
  const fs::path path(filename);
  return path.is_absolute() ? filename : (folder / path).string();
}

}  // namespace

std::shared_ptr<const urdf_loading::MeshCollision> UrdfModel::Impl::read_mesh(
    const std::string& link, const urdf::Mesh& mesh) const {
  const std::string& filename = mesh.filename;
  if (filename.empty()) fail_link(link, "<mesh> needs a filename");
  const urdf::Vector3& s = mesh.scale;
  if (!(s.x > 0 && s.y > 0 && s.z > 0) || !finite(s))
    fail_mesh(link, filename, "scale must be positive and finite");
  auto result = std::make_shared<urdf_loading::MeshCollision>();
  try {
    const std::string path = resolve_mesh_path(filename, source);
    result->mesh = detail::read_mesh(path, {s.x, s.y, s.z});
  } catch (const std::invalid_argument& e) {
    fail_mesh(link, filename, e.what());
  }
  detail::TriangleMesh& m = result->mesh;
  result->unmatched_edges = detail::unmatched_edges(m);
  const double size = detail::bounding_diagonal(m);
  const double hull = detail::hull_volume(m.vertices);
  // A hull thinner than this (relative to the mesh's size cubed) is a flat or degenerate one.
  const double flat = 1e-9 * size * size * size;
  if (!(hull > flat))
    fail_mesh(link, filename, "is flat (its convex hull has no volume), not a solid");
  bool concave = false;
  if (result->unmatched_edges == 0) {
    const double volume = detail::face_outwards(m);
    if (!(volume > flat)) fail_mesh(link, filename, "encloses no volume");
    concave = hull > (1.0 + kMeshConcavityThreshold) * volume;
  } else {
    // Without a volume, convex means every triangle on the hull's boundary; the tolerance is
    // float rounding of the file's coordinates (assimp reads float) at the mesh's size.
    concave = !detail::on_its_hull(m, 1e-5 * size);
    if (concave)
      fail_mesh(link, filename,
                "is concave and not a closed surface (" + std::to_string(result->unmatched_edges) +
                    " edges are not shared by two triangles of opposite orientation): only a "
                    "closed mesh can be decomposed into convex parts");
  }
  if (!concave) {
    result->parts.push_back(m.vertices);
    return result;
  }
  if (m.triangles.size() > kMeshDecompositionMaxTriangles)
    fail_mesh(link, filename,
              "is concave and has " + std::to_string(m.triangles.size()) +
                  " triangles; convex decomposition takes at most " +
                  std::to_string(kMeshDecompositionMaxTriangles) +
                  " (simplify the collision mesh)");
  try {
    result->parts = detail::decompose(
        m, {kMeshDecompositionConcavity, std::size_t(kMeshHullMaxVertices)});
  } catch (const std::invalid_argument& e) {
    fail_mesh(link, filename, e.what());
  }
  if (result->parts.empty())
    fail_mesh(link, filename, "convex decomposition (HACD) gave no parts");
  return result;
}

// The mass properties of the solid inside a link's one collision mesh, at `density`, in the
// link frame; the body frame is its centre of mass and principal axes.
void UrdfModel::Impl::inertia_from_mesh(LinkRecord& link, double density) const {
  const CollisionSpec& c = link.collisions.front();
  const urdf_loading::MeshCollision& collision = *c.mesh;
  if (collision.unmatched_edges != 0)
    fail_mesh(link.name, c.mesh_filename,
              "is not a closed surface (" + std::to_string(collision.unmatched_edges) +
                  " edges are not shared by two triangles of opposite orientation), so it "
                  "encloses no solid to compute the inertia of; give the link an <inertial>");
  // Into the link frame, where the inertia is wanted.
  detail::TriangleMesh mesh = collision.mesh;
  for (detail::Point& p : mesh.vertices) {
    const urdf::Vector3 q =
        c.origin.rotation * urdf::Vector3(p[0], p[1], p[2]) + c.origin.position;
    p = {q.x, q.y, q.z};
  }
  const detail::SolidProperties solid = detail::solid_properties(mesh);
  if (!(solid.volume > 0)) fail_mesh(link.name, c.mesh_filename, "encloses no volume");
  link.has_inertial = true;
  link.mass = density * solid.volume;
  link.inertia.mass = link.mass;
  link.inertia.centre_of_mass = solid.centre;
  link.inertia.from_mesh = true;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) link.inertia.inertia[i][j] = density * solid.inertia[i][j];
  btMatrix3x3 tensor;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      tensor[i][j] = btScalar(link.inertia.inertia[std::size_t(i)][std::size_t(j)]);
  btMatrix3x3 rot;
  tensor.diagonalize(rot, btScalar(1e-9), 32);
  link.principal_inertia = btVector3(tensor[0][0], tensor[1][1], tensor[2][2]);
  const auto& centre = solid.centre;
  link.body_in_link = btTransform(
      rot, btVector3(btScalar(centre[0]), btScalar(centre[1]), btScalar(centre[2])));
}

void UrdfModel::Impl::read_joint(const urdf::Joint& joint, JointRecord& record) const {
  record.name = joint.name;
  switch (joint.type) {
    case urdf::Joint::FIXED:
      record.type = JointType::fixed;
      break;
    case urdf::Joint::REVOLUTE:
      record.type = JointType::revolute;
      break;
    case urdf::Joint::CONTINUOUS:
      record.type = JointType::continuous;
      break;
    case urdf::Joint::PRISMATIC:
      record.type = JointType::prismatic;
      break;
    case urdf::Joint::FLOATING:
      fail_joint(joint.name,
                 "type floating is not supported (fixed, revolute, continuous, prismatic)");
    case urdf::Joint::PLANAR:
      fail_joint(joint.name,
                 "type planar is not supported (fixed, revolute, continuous, prismatic)");
    default:
      fail_joint(joint.name, "unknown type (fixed, revolute, continuous, prismatic)");
  }
  if (joint.mimic) {
    record.mimic_of = joint.mimic->joint_name;
    record.mimic_multiplier = joint.mimic->multiplier;
    record.mimic_offset = joint.mimic->offset;
    if (!std::isfinite(record.mimic_multiplier) || !std::isfinite(record.mimic_offset))
      fail_joint(joint.name, "<mimic> multiplier and offset must be finite");
  }
  if (joint.dynamics && (joint.dynamics->damping != 0.0 || joint.dynamics->friction != 0.0))
    fail_joint(joint.name,
               "<dynamics> damping and friction are not supported (give 0 or leave out)");
  record.origin = to_bt(joint.parent_to_joint_origin_transform);
  if (record.type == JointType::fixed) return;

  const double axis_norm = norm(joint.axis);
  if (!(axis_norm > 0) || !std::isfinite(axis_norm))
    fail_joint(joint.name, "<axis> must be non-zero");
  record.axis = to_bt(joint.axis) / btScalar(axis_norm);
  if (joint.limits) {
    record.effort_limit = joint.limits->effort;
    record.velocity_limit = joint.limits->velocity;
    if (record.type != JointType::continuous) {
      record.lower = joint.limits->lower;
      record.upper = joint.limits->upper;
      if (!(record.lower <= record.upper))
        fail_joint(joint.name, "<limit> lower " + number_text(record.lower) + " is above upper " +
                                   number_text(record.upper));
    }
  } else if (record.type != JointType::continuous) {
    fail_joint(joint.name, "a revolute or prismatic joint needs <limit>");
  }
  record.position = std::clamp(0.0, record.lower, record.upper);
}

// Links in breadth-first order from the root, so that a parent always comes before its children.
void UrdfModel::Impl::add_tree(const urdf::ModelInterface& model, const UrdfLoadOptions& options) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) fail("no root link");
  std::vector<urdf::LinkConstSharedPtr> order{root};
  links.emplace_back();
  read_link(*root, links.back(), options);
  link_index[root->name] = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const auto& child_joint : order[i]->child_joints) {
      const urdf::LinkConstSharedPtr child = model.getLink(child_joint->child_link_name);
      if (!child)
        fail_joint(child_joint->name, "unknown child link '" + child_joint->child_link_name + "'");
      JointRecord joint;
      read_joint(*child_joint, joint);
      joint.parent_link = int(i);
      joint.child_link = int(order.size());
      joint_index[joint.name] = int(joints.size());
      joints.push_back(std::move(joint));

      links.emplace_back();
      read_link(*child, links.back(), options);
      links.back().parent_joint = int(joints.size() - 1);
      link_index[child->name] = int(order.size());
      order.push_back(child);
    }
  }
  for (const auto& [name, position] : options.centre_of_mass) {
    (void)position;
    const auto it = link_index.find(name);
    if (it == link_index.end()) fail("centre_of_mass override: unknown link '" + name + "'");
    if (!links[std::size_t(it->second)].has_inertial)
      fail_link(name, "centre_of_mass override on a link without <inertial>");
  }
}

// Drive modes from the extension, then which links are kinematic: the root with a fixed base,
// and every link reached from a kinematic link through a fixed or kinematic joint.
void UrdfModel::Impl::apply_drives(const detail::UrdfExtension& extension,
                                   const UrdfLoadOptions& options) {
  for (const auto& drive : extension.drives) {
    const auto it = joint_index.find(drive.joint);
    const std::string where =
        "drive '" + drive.joint + "' (line " + std::to_string(drive.line) + ")";
    if (it == joint_index.end()) fail(where + ": unknown joint '" + drive.joint + "'");
    JointRecord& joint = joints[std::size_t(it->second)];
    if (joint.type == JointType::fixed && drive.mode != JointDrive::passive)
      fail_joint(joint.name, "a fixed joint cannot be driven");
    if (drive.mode == JointDrive::effort && !(joint.effort_limit > 0 && joint.velocity_limit > 0))
      fail_joint(joint.name,
                 "an effort drive needs <limit effort> > 0 (the largest setpoint) and "
                 "velocity > 0 (the motor's speed)");
    joint.drive = drive.mode;
  }
  links[0].kinematic = options.fixed_base;
  for (const auto& joint : joints) {
    const bool parent_kinematic = links[std::size_t(joint.parent_link)].kinematic;
    if (joint.drive == JointDrive::kinematic && !parent_kinematic)
      fail_joint(joint.name,
                 options.fixed_base
                     ? "a kinematic drive needs a kinematic parent link (fixed base, "
                       "then fixed or kinematic joints only)"
                     : "a kinematic drive needs a fixed base (UrdfLoadOptions::fixed_base)");
    links[std::size_t(joint.child_link)].kinematic =
        parent_kinematic &&
        (joint.type == JointType::fixed || joint.drive == JointDrive::kinematic);
  }
  for (auto& link : links) {
    if (link.kinematic) {
      link.body_in_link.setIdentity();  // mass plays no part; the body frame is the link frame
      continue;
    }
    if (!link.has_inertial) {
      const bool one_mesh =
          link.collisions.size() == 1 && link.collisions.front().kind == CollisionSpec::Kind::mesh;
      if (!one_mesh) {
        const bool any_mesh = std::any_of(link.collisions.begin(), link.collisions.end(),
                                          [](const CollisionSpec& c) {
                                            return c.kind == CollisionSpec::Kind::mesh;
                                          });
        fail_link(link.name, any_mesh ? "a moving link needs <inertial> (computed from a mesh "
                                        "only when the mesh is its one <collision>)"
                                      : "a moving link needs <inertial>");
      }
      inertia_from_mesh(link, options.mesh_density);
    }
    if (!(link.mass > 0) || !std::isfinite(link.mass))
      fail_link(link.name, "mass must be positive (got " + number_text(link.mass) + ")");
    const btVector3& I = link.principal_inertia;
    // Principal moments of a rigid body are positive and obey the triangle inequality; the slack
    // is float rounding of the diagonalisation (Bullet float: ~1e-7 relative, kept 10x above).
    const btScalar slack = btScalar(1e-6) * (I.x() + I.y() + I.z());
    if (!(I.x() > 0 && I.y() > 0 && I.z() > 0) || I.x() + I.y() < I.z() - slack ||
        I.y() + I.z() < I.x() - slack || I.z() + I.x() < I.y() - slack)
      fail_link(link.name, "<inertia> is not a rigid body's (principal moments " +
                               number_text(I.x()) + ", " + number_text(I.y()) + ", " +
                               number_text(I.z()) + ")");
  }
}

// ---- building --------------------------------------------------------------------------------

void UrdfModel::Impl::update_link_poses(bool kinematic_only) {
  links[0].link_world = base_pose;
  for (const auto& joint : joints) {
    LinkRecord& child = links[std::size_t(joint.child_link)];
    if (kinematic_only && !child.kinematic) continue;
    child.link_world = links[std::size_t(joint.parent_link)].link_world * joint.origin *
                       joint_motion(joint, joint.position);
  }
}

btCollisionShape* UrdfModel::Impl::create_shape(const LinkRecord& link) {
  auto keep = [this](std::unique_ptr<btCollisionShape> shape) {
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  };
  if (link.collisions.empty()) return keep(std::make_unique<btEmptyShape>());

  std::vector<std::pair<btCollisionShape*, btTransform>> parts;
  for (const auto& c : link.collisions) {
    btCollisionShape* shape = nullptr;
    switch (c.kind) {
      case CollisionSpec::Kind::box:
        shape = keep(std::make_unique<btBoxShape>(c.half_extents));
        break;
      case CollisionSpec::Kind::cylinder:
        if (c.rounded_ends)  // URDF cylinders are along z
          shape = keep(std::make_unique<btCapsuleShapeZ>(btScalar(c.radius), btScalar(c.length)));
        else
          shape = keep(std::make_unique<btCylinderShapeZ>(c.half_extents));
        break;
      case CollisionSpec::Kind::sphere:
        shape = keep(std::make_unique<btSphereShape>(btScalar(c.radius)));
        break;
      case CollisionSpec::Kind::mesh:
        // Every convex part of the mesh a child of its own (one flat compound, not one nested
        // per mesh), each at its centre in the collision frame.
        for (const auto& points : c.mesh->parts) {
          detail::HullShape hull;
          try {
            hull = detail::make_hull_shape(points, kMeshHullMaxVertices);
          } catch (const std::invalid_argument& e) {
            fail_mesh(link.name, c.mesh_filename, e.what());
          }
          const btVector3 centre(btScalar(hull.centre[0]), btScalar(hull.centre[1]),
                                 btScalar(hull.centre[2]));
          parts.emplace_back(keep(std::move(hull.shape)),
                             link.body_in_link.inverse() * to_bt(c.origin) *
                                 btTransform(btQuaternion::getIdentity(), centre));
        }
        continue;
    }
    parts.emplace_back(shape, link.body_in_link.inverse() * to_bt(c.origin));
  }
  // One part at the body frame: use it directly (better contacts than through a compound).
  const btTransform& only = parts.front().second;
  const btScalar tiny = btScalar(1e-6);  // m and quaternion components; float-rounding level
  if (parts.size() == 1 && only.getOrigin().length() < tiny &&
      std::abs(std::abs(only.getRotation().w()) - 1) < tiny)
    return parts.front().first;
  auto compound = std::make_unique<btCompoundShape>();
  for (const auto& [shape, transform] : parts) compound->addChildShape(transform, shape);
  return keep(std::move(compound));
}

// An overridden centre of mass must lie within the link's collision geometry (its bounding box,
// margins included), or the "object" is no longer the solid the file describes.
void UrdfModel::Impl::check_centre_of_mass_inside(const LinkRecord& link,
                                                  const btCollisionShape& shape) const {
  btVector3 low, high;
  shape.getAabb(link.body_in_link, low, high);  // in the link frame
  const btVector3 com = link.body_in_link.getOrigin();
  for (int i = 0; i < 3; ++i)
    if (com[i] < low[i] || com[i] > high[i])
      fail_link(link.name, "centre_of_mass override (" + number_text(com.x()) + ", " +
                               number_text(com.y()) + ", " + number_text(com.z()) +
                               ") is outside the collision geometry");
}

void UrdfModel::Impl::round_hemicylinder_fingertips(const detail::UrdfExtension& extension) {
  for (const auto& element : extension.fingertips) {
    if (element.description.shape != models::FingertipShape::hemicylinder) continue;
    const auto it = link_index.find(element.link);
    if (it == link_index.end()) continue;  // reported by create_fingertips with its line
    for (auto& collision : links[std::size_t(it->second)].collisions)
      if (collision.kind == CollisionSpec::Kind::cylinder) collision.rounded_ends = true;
  }
}

void UrdfModel::Impl::create_bodies(const UrdfLoadOptions& options) {
  update_link_poses(false);
  for (auto& link : links) {
    btCollisionShape* shape = create_shape(link);
    if (options.centre_of_mass.count(link.name) != 0 && !link.collisions.empty())
      check_centre_of_mass_inside(link, *shape);
    const btScalar mass = link.kinematic ? btScalar(0) : btScalar(link.mass);
    btRigidBody::btRigidBodyConstructionInfo info(
        mass, nullptr, shape, link.kinematic ? btVector3(0, 0, 0) : link.principal_inertia);
    info.m_startWorldTransform = link.link_world * link.body_in_link;
    info.m_friction = btScalar(options.friction);
    link.body = std::make_unique<btRigidBody>(info);
    if (link.kinematic)
      link.body->setCollisionFlags(link.body->getCollisionFlags() |
                                   btCollisionObject::CF_KINEMATIC_OBJECT);
    // A grasp is a standing contact that Bullet would put to sleep, and a sleeping finger stops
    // pushing; kinematic bodies must never sleep either (Bullet's rule for moving them).
    link.body->setActivationState(DISABLE_DEACTIVATION);
  }
}

void UrdfModel::Impl::create_constraints() {
  for (auto& joint : joints) {
    LinkRecord& parent = links[std::size_t(joint.parent_link)];
    LinkRecord& child = links[std::size_t(joint.child_link)];
    if (child.kinematic) continue;  // moved by the simulation, nothing to solve
    // Constraint frame: the joint frame turned so that x is the joint axis. In the child link's
    // frame it is that rotation alone (URDF: child link frame = joint frame moved by the joint),
    // so both frames coincide at joint position 0 and differ by the motion along/about x.
    const btTransform axis_frame(joint.type == JointType::fixed ? btMatrix3x3::getIdentity()
                                                                : x_to_axis(joint.axis));
    const btTransform frame_in_parent = parent.body_in_link.inverse() * joint.origin * axis_frame;
    const btTransform frame_in_child = child.body_in_link.inverse() * axis_frame;
    joint.frame_in_parent = frame_in_parent;
    joint.frame_in_child = frame_in_child;
    if (joint.type == JointType::fixed) {
      joint.constraint = std::make_unique<btFixedConstraint>(*parent.body, *child.body,
                                                             frame_in_parent, frame_in_child);
    } else {
      auto six_dof = std::make_unique<btGeneric6DofSpring2Constraint>(
          *parent.body, *child.body, frame_in_parent, frame_in_child, RO_XYZ);
      // All six axes locked except x: translation (prismatic) or rotation (revolute) within the
      // limits; lower > upper means free (continuous). X is the first Euler angle, valid to +-pi.
      six_dof->setLinearLowerLimit(btVector3(0, 0, 0));
      six_dof->setLinearUpperLimit(btVector3(0, 0, 0));
      six_dof->setAngularLowerLimit(btVector3(0, 0, 0));
      six_dof->setAngularUpperLimit(btVector3(0, 0, 0));
      // Sign conventions of btGeneric6DofSpring2 (read from its sources, checked by the joint
      // tests): its linear position is B's offset along x in A's frame, +q; its angle is the
      // Euler angle of A relative to B, -q, so revolute limits go in negated and swapped.
      if (joint.type == JointType::prismatic) {
        six_dof->setLinearLowerLimit(btVector3(btScalar(joint.lower), 0, 0));
        six_dof->setLinearUpperLimit(btVector3(btScalar(joint.upper), 0, 0));
      } else if (joint.type == JointType::revolute) {
        six_dof->setAngularLowerLimit(btVector3(btScalar(-joint.upper), 0, 0));
        six_dof->setAngularUpperLimit(btVector3(btScalar(-joint.lower), 0, 0));
      } else {
        six_dof->setAngularLowerLimit(btVector3(1, 0, 0));
        six_dof->setAngularUpperLimit(btVector3(-1, 0, 0));
      }
      joint.six_dof = six_dof.get();
      joint.constraint = std::move(six_dof);
      if (joint.drive == JointDrive::effort)
        joint.effort_drive = std::make_unique<detail::EffortDrive>(
            *parent.body, *child.body, frame_in_parent, frame_in_child,
            joint.type == JointType::prismatic, joint.velocity_limit);
    }
  }
}

// What a <mimic> needs here (anything else is refused rather than ignored): two prismatic joints
// on the same kinematic parent, both with moving children.
void UrdfModel::Impl::check_mimic(const JointRecord& follower) const {
  const auto it = joint_index.find(follower.mimic_of);
  if (it == joint_index.end())
    fail_joint(follower.name, "<mimic> of unknown joint '" + follower.mimic_of + "'");
  const JointRecord& leader = joints[std::size_t(it->second)];
  if (&leader == &follower) fail_joint(follower.name, "<mimic> of itself");
  if (follower.type != JointType::prismatic || leader.type != JointType::prismatic)
    fail_joint(follower.name, "<mimic> is supported between prismatic joints only");
  if (follower.parent_link != leader.parent_link)
    fail_joint(follower.name,
               "<mimic> needs joint '" + leader.name + "' to have the same parent link");
  if (!links[std::size_t(follower.parent_link)].kinematic)
    fail_joint(follower.name, "<mimic> needs a kinematic parent link (fixed base)");
  if (follower.drive == JointDrive::kinematic || leader.drive == JointDrive::kinematic)
    fail_joint(follower.name, "<mimic> between kinematic joints: set both positions instead");
  if (!leader.mimic_of.empty()) fail_joint(follower.name, "<mimic> of a joint that mimics another");
}

void UrdfModel::Impl::create_couplings() {
  for (auto& follower : joints) {
    if (follower.mimic_of.empty()) continue;
    check_mimic(follower);
    const JointRecord& leader = joint(follower.mimic_of);
    const btRigidBody& parent = *links[std::size_t(follower.parent_link)].body;
    follower.coupling = std::make_unique<detail::PrismaticCoupling>(
        parent,
        detail::PrismaticCoupling::Slide{links[std::size_t(leader.child_link)].body.get(),
                                         leader.frame_in_parent, leader.frame_in_child},
        detail::PrismaticCoupling::Slide{links[std::size_t(follower.child_link)].body.get(),
                                         follower.frame_in_parent, follower.frame_in_child},
        follower.mimic_multiplier, follower.mimic_offset);
  }
}

void UrdfModel::Impl::check_fingertip_geometry(const detail::FingertipElement& element,
                                               const LinkRecord& link) const {
  const std::string where =
      "fingertip '" + element.link + "' (line " + std::to_string(element.line) + "): ";
  const plugin::FingertipDescription& d = element.description;
  const bool cylinder = d.shape == models::FingertipShape::hemicylinder;
  if (link.collisions.size() != 1)
    fail(where + "the link needs exactly one <collision>, a " + (cylinder ? "cylinder" : "sphere"));
  const CollisionSpec& c = link.collisions.front();
  // The URDF numbers are the same decimal text on both sides; 1e-9 relative allows for nothing
  // but a different spelling of the same value.
  auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
  };
  if (cylinder) {
    if (c.kind != CollisionSpec::Kind::cylinder)
      fail(where + "the link's collision is not a cylinder");
    if (!same(c.radius, d.radius))
      fail(where + "radius " + number_text(d.radius) + " differs from the collision cylinder's " +
           number_text(c.radius));
    if (!same(c.length, d.length))
      fail(where + "length " + number_text(d.length) + " differs from the collision cylinder's " +
           number_text(c.length));
    const urdf::Vector3 z = c.origin.rotation * urdf::Vector3(0, 0, 1);
    const auto& a = d.axis;
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double cross =
        std::hypot(a[1] * z.z - a[2] * z.y, a[2] * z.x - a[0] * z.z, a[0] * z.y - a[1] * z.x) / n;
    if (cross > 1e-9)  // both unit vectors from exact input; the tolerance is double rounding
      fail(where + "axis is not the collision cylinder's axis (z of its <origin>)");
  } else {
    if (c.kind != CollisionSpec::Kind::sphere) fail(where + "the link's collision is not a sphere");
    if (!same(c.radius, d.radius))
      fail(where + "radius " + number_text(d.radius) + " differs from the collision sphere's " +
           number_text(c.radius));
  }
}

void UrdfModel::Impl::create_fingertips(const detail::UrdfExtension& extension) {
  for (const auto& element : extension.fingertips) {
    const auto it = link_index.find(element.link);
    if (it == link_index.end())
      fail("fingertip '" + element.link + "' (line " + std::to_string(element.line) +
           "): unknown link '" + element.link + "'");
    LinkRecord& link = links[std::size_t(it->second)];
    check_fingertip_geometry(element, link);
    LoadedFingertip fingertip;
    fingertip.link = element.link;
    fingertip.body = link.body.get();
    fingertip.description = element.description;
    // The plugin wants the axis in the body frame: the link frame turned by the principal axes.
    const btVector3 axis_link(btScalar(element.description.axis[0]),
                              btScalar(element.description.axis[1]),
                              btScalar(element.description.axis[2]));
    const btVector3 axis_body = link.body_in_link.getBasis().transpose() * axis_link;
    fingertip.description.axis = {double(axis_body.x()), double(axis_body.y()),
                                  double(axis_body.z())};
    link.body->setFriction(btScalar(element.description.mu));
    fingertips.push_back(std::move(fingertip));
  }
}

void UrdfModel::Impl::build(const urdf::ModelInterface& model,
                            const detail::UrdfExtension& extension,
                            const UrdfLoadOptions& options) {
  if (!(options.friction >= 0) || !std::isfinite(options.friction))
    fail("friction option must be >= 0 (got " + number_text(options.friction) + ")");
  if (!(options.mesh_density > 0) || !std::isfinite(options.mesh_density))
    fail("mesh_density option must be > 0 (got " + number_text(options.mesh_density) + ")");
  name = model.getName();
  base_pose = options.base_pose;
  add_tree(model, options);
  apply_drives(extension, options);
  round_hemicylinder_fingertips(extension);
  create_bodies(options);
  create_constraints();
  create_couplings();
  create_fingertips(extension);
}

void UrdfModel::Impl::move_kinematic_bodies() {
  update_link_poses(true);
  for (auto& link : links)
    if (link.kinematic) link.body->setWorldTransform(link.link_world * link.body_in_link);
}

// ---- UrdfModel -------------------------------------------------------------------------------

UrdfModel UrdfModel::load(const std::string& path, btDiscreteDynamicsWorld& world,
                          const UrdfLoadOptions& options) {
  const std::string text = read_text_file(path);
  const detail::UrdfExtension extension = detail::read_urdf_extension(text, path);
  // Before urdfdom: what it would drop or misread is refused here, with the line (urdf_check.hpp).
  detail::check_urdf_structure(text, path);
  detail::require_urdfdom_reads_what_was_checked(text, path);
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(text, path);
  auto impl = std::make_unique<Impl>();
  impl->source = path;
  impl->build(*model, extension, options);
  // Only now, with everything checked, does the world see the model; a failed build has added
  // nothing that would need removing.
  impl->world = &world;
  if (options.self_collision) {
    for (auto& link : impl->links) world.addRigidBody(link.body.get());
  } else {
    impl->collision_group = CollisionGroupBits::take(&world, path);
    for (auto& link : impl->links) {
      const int everything_else = btBroadphaseProxy::AllFilter & ~impl->collision_group;
      world.addRigidBody(link.body.get(), impl->collision_group,
                         link.kinematic ? everything_else & ~btBroadphaseProxy::StaticFilter : everything_else);
    }
  }
  for (auto& joint : impl->joints) {
    if (joint.constraint) world.addConstraint(joint.constraint.get(), /*disableCollisions=*/true);
    if (joint.effort_drive) world.addConstraint(joint.effort_drive.get(), true);
    if (joint.coupling) world.addConstraint(joint.coupling.get(), /*disableCollisions=*/true);
  }
  return UrdfModel(std::move(impl));
}

UrdfModel::UrdfModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UrdfModel::UrdfModel(UrdfModel&&) noexcept = default;
UrdfModel& UrdfModel::operator=(UrdfModel&&) noexcept = default;
UrdfModel::~UrdfModel() = default;

const std::string& UrdfModel::name() const { return impl_->name; }
const std::string& UrdfModel::source() const { return impl_->source; }

std::vector<std::string> UrdfModel::link_names() const {
  std::vector<std::string> names;
  for (const auto& [name, index] : impl_->link_index) names.push_back(name);
  return names;
}

std::vector<std::string> UrdfModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& [name, index] : impl_->joint_index) names.push_back(name);
  return names;
}

btRigidBody& UrdfModel::body(std::string_view link) const { return *impl_->link(link).body; }

btTransform UrdfModel::link_world_transform(std::string_view link) const {
  const LinkRecord& record = impl_->link(link);
  return record.body->getWorldTransform() * record.body_in_link.inverse();
}

LinkInertia UrdfModel::link_inertia(std::string_view link) const {
  return impl_->link(link).inertia;
}

JointType UrdfModel::joint_type(std::string_view joint) const { return impl_->joint(joint).type; }
JointDrive UrdfModel::joint_drive(std::string_view joint) const {
  return impl_->joint(joint).drive;
}

std::array<double, 2> UrdfModel::joint_limits(std::string_view joint) const {
  const JointRecord& record = impl_->joint(joint);
  return {record.lower, record.upper};
}

double UrdfModel::joint_effort_limit(std::string_view joint) const {
  return impl_->joint(joint).effort_limit;
}

btTypedConstraint* UrdfModel::constraint(std::string_view joint) const {
  return impl_->joint(joint).constraint.get();
}

double UrdfModel::joint_position(std::string_view joint) const {
  const JointRecord& record = impl_->joint(joint);
  if (record.six_dof == nullptr) return record.position;  // kinematic or fixed
  record.six_dof->calculateTransforms();
  // See create_constraints for the signs.
  return record.type == JointType::prismatic ? double(record.six_dof->getRelativePivotPosition(0))
                                             : -double(record.six_dof->getAngle(0));
}

void UrdfModel::set_joint_position(std::string_view joint, double position) {
  JointRecord& record = impl_->joint(joint);
  if (record.drive != JointDrive::kinematic)
    impl_->fail_joint(record.name, "set_joint_position needs a kinematic drive");
  if (!(position >= record.lower && position <= record.upper) || std::isnan(position))
    impl_->fail_joint(record.name, "position " + number_text(position) +
                                       " is outside the limits [" + number_text(record.lower) +
                                       ", " + number_text(record.upper) + "]");
  if (record.type == JointType::continuous && !std::isfinite(position))
    impl_->fail_joint(record.name, "position must be finite");
  record.position = position;
  impl_->move_kinematic_bodies();
}

void UrdfModel::set_joint_effort(std::string_view joint, double effort) {
  JointRecord& record = impl_->joint(joint);
  if (record.drive != JointDrive::effort)
    impl_->fail_joint(record.name, "set_joint_effort needs an effort drive");
  if (!(std::abs(effort) <= record.effort_limit))
    impl_->fail_joint(record.name, "effort " + number_text(effort) + " is beyond <limit effort> " +
                                       number_text(record.effort_limit));
  if (!record.effort_drive) impl_->fail_joint(record.name, "the effort drive has no moving child");
  record.effort = effort;
  record.effort_drive->set_effort(effort);  // exact effort, speed-limited (effort_drive.hpp)
}

double UrdfModel::joint_effort(std::string_view joint) const { return impl_->joint(joint).effort; }

void UrdfModel::set_mimic_enabled(std::string_view joint, bool enabled) {
  JointRecord& record = impl_->joint(joint);
  if (!record.coupling) impl_->fail_joint(record.name, "has no <mimic>");
  record.coupling->setEnabled(enabled);
}

bool UrdfModel::has_mimic(std::string_view joint) const {
  return impl_->joint(joint).coupling != nullptr;
}

bool UrdfModel::mimic_enabled(std::string_view joint) const {
  const JointRecord& record = impl_->joint(joint);
  return record.coupling && record.coupling->isEnabled();
}

const std::vector<LoadedFingertip>& UrdfModel::fingertips() const { return impl_->fingertips; }

const LoadedFingertip& UrdfModel::fingertip(std::string_view link) const {
  for (const auto& f : impl_->fingertips)
    if (f.link == link) return f;
  impl_->link(link);  // throws for an unknown link
  impl_->fail_link(std::string(link), "is not a fingertip (no softfinger:fingertip element)");
}

}  // namespace softfinger::sim

namespace softfinger::sim {

void UrdfModel::register_fingertips(plugin::SoftFingerSolver& solver) const {
  for (const auto& f : impl_->fingertips) solver.register_fingertip(*f.body, f.description);
}

}  // namespace softfinger::sim
