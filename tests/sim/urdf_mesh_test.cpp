// Collision meshes in the URDF loader (sim/urdf/src/mesh_geometry.cpp, urdf_loader.cpp,
// urdf_check.cpp): the box of urdf/box.urdf as STL, OBJ and DAE loads to a hull of its size, its
// mass properties computed from the closed mesh are the analytic box's, the concave mug of
// urdf/meshes/mug.obj becomes convex parts that hold a ball and leave its cavity free, filenames
// resolve (relative, package://, absolute, file://), and every bad mesh is refused naming the
// file, the link and the mesh. Expected values come from the shapes' own formulas, not from the
// code under test. Bad files are written to a scratch folder by the tests themselves. And the
// meshed box as the object of the grasp scenarios (simulate --object FILE) slips where the
// primitive box does.
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_test_support.hpp"
#include "softfinger/sim/scenarios.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kUrdfDir = SOFTFINGER_URDF_DIR;
const std::string kDataDir = std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf";
const std::string kBoxStl = kUrdfDir + "/meshes/box.stl";

// The box of urdf/box.urdf (50 x 50 x 100 mm, 0.15 kg), which meshes/box.stl and box.obj are.
constexpr std::array<double, 3> kBoxHalf = {0.025, 0.025, 0.05};  // m
constexpr double kBoxMass = 0.15;                                 // kg

// A plain Bullet world.
struct World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  World() { world.setGravity(btVector3(0, 0, btScalar(-9.81))); }
  void step(int steps) {
    for (int i = 0; i < steps; ++i) world.stepSimulation(btScalar(1e-3), 0, btScalar(1e-3));
  }
};

// A scratch folder for the files a test writes, removed with it.
class Scratch {
 public:
  Scratch() {
    static std::atomic<int> count{0};
    dir_ = fs::temp_directory_path() /
           ("softfinger-mesh-test-" + std::to_string(::getpid()) + "-" + std::to_string(count++));
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  fs::path dir_;
};

// A URDF of one link 'body' whose one collision is `geometry` (with `origin` inside
// <collision>), with a 0.1 kg <inertial> unless `inertial` is false.
std::string one_link_urdf(const std::string& geometry, bool inertial = true,
                          const std::string& origin = "") {
  std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"mesh_test\">\n  <link name=\"body\">\n";
  if (inertial)
    text += "    <inertial><mass value=\"0.1\"/>"
            "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial>\n";
  text += "    <collision>" + origin + "<geometry>" + geometry + "</geometry></collision>\n";
  text += "  </link>\n</robot>\n";
  return text;
}
std::string mesh_element(const std::string& filename, const std::string& extra = "") {
  return "<mesh filename=\"" + filename + "\"" + extra + "/>";
}

// A Wavefront OBJ of the given vertices and (0-based) triangles.
std::string obj_text(const std::vector<std::array<double, 3>>& vertices,
                     const std::vector<std::array<int, 3>>& triangles) {
  std::ostringstream text;
  text.precision(9);
  for (const auto& v : vertices) text << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& t : triangles) text << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return text.str();
}

// The message of the std::invalid_argument that loading `path` throws; the world must stay empty.
std::string load_error(const std::string& path, const UrdfLoadOptions& options = {}) {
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

// The shape's outer extent along +-x, +-y, +-z in its own frame, margin included (a convex
// shape's support points): {low, high}.
std::array<btVector3, 2> support_box(const btConvexShape& shape) {
  btVector3 low, high;
  for (int i = 0; i < 3; ++i) {
    btVector3 axis(0, 0, 0);
    axis[i] = 1;
    high[i] = shape.localGetSupportingVertex(axis)[i];
    low[i] = shape.localGetSupportingVertex(-axis)[i];
  }
  return {low, high};
}

void expect_box_aabb(const btRigidBody& body, const btVector3& centre,
                     const std::array<double, 3>& half, const std::string& what) {
  btVector3 low, high;
  body.getAabb(low, high);
  for (int i = 0; i < 3; ++i) {
    // 1e-6 m: the hull's float vertices are within 1e-8 m; Bullet's margin sits inside the hull.
    EXPECT_NEAR(low[i], centre[i] - half[std::size_t(i)], 1e-6) << what << " axis " << i;
    EXPECT_NEAR(high[i], centre[i] + half[std::size_t(i)], 1e-6) << what << " axis " << i;
  }
}

// ---- the box as STL, OBJ and DAE ---------------------------------------------------------------

TEST(UrdfMesh, TheStlBoxIsOneHullOfTheBoxSizeWithTheBoxesInertia) {
  World w;
  const UrdfModel model = UrdfModel::load(kUrdfDir + "/box_mesh.urdf", w.world);
  const btRigidBody& body = model.body("box");
  ASSERT_EQ(body.getCollisionShape()->getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE);
  const auto& hull = static_cast<const btConvexHullShape&>(*body.getCollisionShape());
  EXPECT_EQ(hull.getNumPoints(), 8);
  // Bullet's margin (as btBoxShape's: a tenth of the smallest half extent) inside the hull.
  EXPECT_GT(hull.getMargin(), 0.0);
  EXPECT_LE(hull.getMargin(), 0.1 * 0.025 + 1e-9);
  expect_box_aabb(body, btVector3(0, 0, 0), kBoxHalf, "box_mesh.urdf");
  const auto [low, high] = support_box(hull);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(low[i], -kBoxHalf[std::size_t(i)], 1e-6);
    EXPECT_NEAR(high[i], kBoxHalf[std::size_t(i)], 1e-6);
  }
  // The <inertial> of the file, as box.urdf's.
  const LinkInertia inertia = model.link_inertia("box");
  EXPECT_FALSE(inertia.from_mesh);
  EXPECT_DOUBLE_EQ(inertia.mass, kBoxMass);
  EXPECT_DOUBLE_EQ(inertia.inertia[0][0], 1.5625e-4);
  EXPECT_DOUBLE_EQ(inertia.inertia[2][2], 6.25e-5);
  EXPECT_NEAR(1.0 / body.getInvMass(), kBoxMass, 1e-7);
}

TEST(UrdfMesh, TheObjBoxOfQuadsLoadsToTheSameHull) {
  World w;
  const UrdfModel model = UrdfModel::load(kDataDir + "/box_obj_mesh.urdf", w.world);
  const btRigidBody& body = model.body("box");
  ASSERT_EQ(body.getCollisionShape()->getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE);
  EXPECT_EQ(static_cast<const btConvexHullShape&>(*body.getCollisionShape()).getNumPoints(), 8);
  expect_box_aabb(body, btVector3(0, 0, 0), kBoxHalf, "box_obj_mesh.urdf");
}

TEST(UrdfMesh, TheDaeBoxInMillimetresKeepsItsUnitAndItsZAxis) {
  Scratch scratch;
  // Absolute path and file://: both taken as they are.
  const std::string dae = fs::absolute(kDataDir + "/meshes/box_mm.dae").string();
  for (const std::string& filename : {dae, "file://" + dae}) {
    World w;
    const std::string urdf = scratch.write("dae.urdf", one_link_urdf(mesh_element(filename)));
    const UrdfModel model = UrdfModel::load(urdf, w.world);
    expect_box_aabb(model.body("body"), btVector3(0, 0, 0), kBoxHalf, filename);
  }
}

TEST(UrdfMesh, ScaleMultipliesEachAxis) {
  Scratch scratch;
  World w;
  const std::string urdf = scratch.write(
      "scaled.urdf", one_link_urdf(mesh_element(kBoxStl, " scale=\"2 1 0.5\"")));
  const UrdfModel model = UrdfModel::load(urdf, w.world);
  expect_box_aabb(model.body("body"), btVector3(0, 0, 0), {0.05, 0.025, 0.025}, "scaled");
}

// ---- mass properties from the closed box mesh -------------------------------------------------

// The analytic box: assimp reads coordinates as float (ai_real), so the mesh is the box whose half
// sizes are the floats nearest the file's decimals; 1e-9 relative is then double rounding.
// Against the decimal sizes themselves the difference is float rounding, about 1e-7.
TEST(UrdfMesh, MassCentreAndInertiaOfTheClosedBoxMeshAreTheAnalyticBoxes) {
  const double a = double(0.025f), b = double(0.025f), c = double(0.05f);
  for (const double density : {600.0, 1000.0}) {
    World w;
    UrdfLoadOptions options;
    options.mesh_density = density;
    const UrdfModel model = UrdfModel::load(kDataDir + "/box_mesh_package.urdf", w.world, options);
    const LinkInertia inertia = model.link_inertia("box");
    EXPECT_TRUE(inertia.from_mesh);
    const double mass = density * 8 * a * b * c;
    EXPECT_NEAR(inertia.mass, mass, 1e-9 * mass) << density;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(inertia.centre_of_mass[std::size_t(i)], 0.0, 1e-15);
    const std::array<double, 3> principal = {mass * (b * b + c * c) / 3, mass * (a * a + c * c) / 3,
                                             mass * (a * a + b * b) / 3};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        EXPECT_NEAR(inertia.inertia[i][j], i == j ? principal[i] : 0.0, 1e-9 * principal[i])
            << density << " " << i << j;
    if (density == 600.0) {  // box.urdf's density: its numbers, to float rounding
      EXPECT_NEAR(inertia.mass, kBoxMass, 1e-6 * kBoxMass);
      EXPECT_NEAR(inertia.inertia[0][0], 1.5625e-4, 1e-6 * 1.5625e-4);
      EXPECT_NEAR(inertia.inertia[2][2], 6.25e-5, 1e-6 * 6.25e-5);
    }
    const btRigidBody& body = model.body("box");
    EXPECT_NEAR(1.0 / body.getInvMass(), mass, 1e-6 * mass);  // float in the body
    EXPECT_NEAR(1.0 / body.getInvInertiaDiagLocal().z(), principal[2], 1e-6 * principal[2]);
    expect_box_aabb(body, btVector3(0, 0, 0), kBoxHalf, "box_mesh_package.urdf");
  }
}

// The collision <origin> moves and turns the solid in the link frame: the box turned 90 degrees
// about x (its long axis z along y) and offset. The body frame is the centre of mass.
TEST(UrdfMesh, TheCollisionOriginMovesTheComputedCentreAndTurnsTheInertia) {
  Scratch scratch;
  World w;
  const std::string urdf = scratch.write(
      "offset.urdf", one_link_urdf(mesh_element(kBoxStl), /*inertial=*/false,
                                   "<origin xyz=\"0.1 0.2 0.3\" rpy=\"1.5707963267948966 0 0\"/>"));
  const UrdfModel model = UrdfModel::load(urdf, w.world);
  const LinkInertia inertia = model.link_inertia("body");
  const double a = double(0.025f), b = double(0.025f), c = double(0.05f);
  const double mass = 1000.0 * 8 * a * b * c;  // the default density
  EXPECT_NEAR(inertia.mass, mass, 1e-9 * mass);
  EXPECT_NEAR(inertia.centre_of_mass[0], 0.1, 1e-12);
  EXPECT_NEAR(inertia.centre_of_mass[1], 0.2, 1e-12);
  EXPECT_NEAR(inertia.centre_of_mass[2], 0.3, 1e-12);
  // Box axes (x, y, z) -> link (x, -z, y): the long axis's small moment is now about y.
  const std::array<double, 3> expected = {mass * (b * b + c * c) / 3, mass * (a * a + b * b) / 3,
                                          mass * (a * a + c * c) / 3};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      EXPECT_NEAR(inertia.inertia[i][j], i == j ? expected[i] : 0.0, 1e-9 * expected[i]) << i << j;
  expect_box_aabb(model.body("body"), btVector3(0.1f, 0.2f, 0.3f), {0.025, 0.05, 0.025}, "offset");
  EXPECT_NEAR(model.body("body").getCenterOfMassPosition().y(), 0.2, 1e-6);
}

// ---- where the files are ----------------------------------------------------------------------

TEST(UrdfMesh, RelativeAndPackagePathsResolveAgainstTheUrdfsFolderAndItsParents) {
  for (const std::string& file :
       {kUrdfDir + "/box_mesh.urdf",            // package://softfinger/meshes/box.stl, beside it
        kDataDir + "/box_mesh_package.urdf",    // package://softfinger/urdf/meshes/box.stl, 3 up
        kDataDir + "/box_obj_mesh.urdf"}) {     // ../../../urdf/meshes/box.obj
    World w;
    const UrdfModel model = UrdfModel::load(file, w.world);
    expect_box_aabb(model.body("box"), btVector3(0, 0, 0), kBoxHalf, file);
  }
  // One folder up, from a URDF in a folder of the scratch tree, and relative with "..".
  Scratch scratch;
  scratch.write("pkg/meshes/tetra.obj", obj_text({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}},
                                                {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}));
  for (const std::string filename : {"package://anything/meshes/tetra.obj", "../meshes/tetra.obj"}) {
    World w;
    const std::string urdf = scratch.write("pkg/urdf/tetra.urdf", one_link_urdf(mesh_element(filename)));
    const UrdfModel model = UrdfModel::load(urdf, w.world);
    // A tetrahedron's sharp corners are rounded by Bullet's margin, so its AABB is a little
    // smaller than the 10 mm of its vertices.
    btVector3 low, high;
    model.body("body").getAabb(low, high);
    EXPECT_LE(high.x() - low.x(), 0.01 + 1e-6) << filename;
    EXPECT_GE(high.x() - low.x(), 0.009) << filename;
  }
}

// ---- convex hulls have at most kMeshHullMaxVertices vertices -----------------------------------

TEST(UrdfMesh, AConvexMeshWithManyVerticesBecomesAHullOfAtMostTheCap) {
  // A UV sphere of radius 20 mm: 32 meridians, 16 rings, 482 vertices, closed and convex.
  const double r = 0.02;
  const int meridians = 32, rings = 16;
  std::vector<std::array<double, 3>> vertices = {{0, 0, r}, {0, 0, -r}};
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < meridians; ++j) {
      const double theta = std::numbers::pi * i / rings, phi = 2 * std::numbers::pi * j / meridians;
      vertices.push_back({r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                          r * std::cos(theta)});
    }
  const auto at = [&](int ring, int j) { return 2 + (ring - 1) * meridians + (j % meridians); };
  std::vector<std::array<int, 3>> triangles;
  for (int j = 0; j < meridians; ++j) {
    triangles.push_back({0, at(1, j), at(1, j + 1)});
    triangles.push_back({1, at(rings - 1, j + 1), at(rings - 1, j)});
    for (int i = 1; i + 1 < rings; ++i) {
      triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  Scratch scratch;
  scratch.write("sphere.obj", obj_text(vertices, triangles));
  World w;
  const UrdfModel model = UrdfModel::load(
      scratch.write("sphere.urdf", one_link_urdf(mesh_element("sphere.obj"), false)), w.world);
  const btCollisionShape& shape = *model.body("body").getCollisionShape();
  ASSERT_EQ(shape.getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE);
  const auto& hull = static_cast<const btConvexHullShape&>(shape);
  EXPECT_LE(hull.getNumPoints(), kMeshHullMaxVertices);
  EXPECT_GE(hull.getNumPoints(), 32);
  // The simplified hull lies inside the sphere and close to it in every direction (measured: at
  // least 0.946 r).
  for (int k = 0; k < 200; ++k) {
    const double z = -1 + 2 * (k + 0.5) / 200, phi = 2.39996 * k;  // a spiral over the sphere
    const btVector3 direction(btScalar(std::sqrt(1 - z * z) * std::cos(phi)),
                              btScalar(std::sqrt(1 - z * z) * std::sin(phi)), btScalar(z));
    const double reach = hull.localGetSupportingVertex(direction).dot(direction);
    EXPECT_LE(reach, r * (1 + 1e-5)) << k;
    EXPECT_GE(reach, 0.9 * r) << k;
  }
}

// ---- the concave mug --------------------------------------------------------------------------

// urdf/meshes/mug.obj (urdf/meshes/generate_meshes.py): 32 sides, outer radius 40 mm, inner
// 34 mm (circumradii), height 90 mm, floor 8 mm, frame at the centre of the underside.
constexpr int kMugSides = 32;
constexpr double kMugOuter = 0.040, kMugInner = 0.034, kMugHeight = 0.090, kMugFloor = 0.008;

// Area and polar second moment of the regular polygon of kMugSides sides, circumradius R.
double polygon_area(double R) {
  return kMugSides / 2.0 * R * R * std::sin(2 * std::numbers::pi / kMugSides);
}
double polygon_polar_moment(double R) {
  return polygon_area(R) * R * R * (2 + std::cos(2 * std::numbers::pi / kMugSides)) / 6;
}

TEST(UrdfMesh, TheMugBecomesSeveralConvexPartsWithItsOwnMassProperties) {
  World w;
  const UrdfModel model = UrdfModel::load(kDataDir + "/mug_mesh.urdf", w.world);
  const btRigidBody& body = model.body("mug");
  ASSERT_EQ(body.getCollisionShape()->getShapeType(), COMPOUND_SHAPE_PROXYTYPE);
  const auto& compound = static_cast<const btCompoundShape&>(*body.getCollisionShape());
  EXPECT_GE(compound.getNumChildShapes(), 4);  // measured: 13
  for (int i = 0; i < compound.getNumChildShapes(); ++i) {
    ASSERT_EQ(compound.getChildShape(i)->getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE) << i;
    EXPECT_LE(static_cast<const btConvexHullShape*>(compound.getChildShape(i))->getNumPoints(),
              kMeshHullMaxVertices);
  }
  // The solid: the outer prism less the cavity. The file's coordinates are rounded to 1 um
  // (1e-5 relative at these radii) and read as float: 1e-4 relative.
  const double outer = polygon_area(kMugOuter) * kMugHeight;
  const double cavity = polygon_area(kMugInner) * (kMugHeight - kMugFloor);
  const double volume = outer - cavity;
  const double centre_z = (outer * kMugHeight / 2 - cavity * (kMugFloor + kMugHeight) / 2) / volume;
  const double mass = 1000.0 * volume;
  // Izz: the polygons' polar moments; Ixx about the origin: half that (a regular polygon's second
  // moments are the same about every axis in its plane) plus the z^2 integral, then moved to the
  // centre of mass.
  const double izz = 1000.0 * (polygon_polar_moment(kMugOuter) * kMugHeight -
                               polygon_polar_moment(kMugInner) * (kMugHeight - kMugFloor));
  const auto z2 = [](double z0, double z1) { return (z1 * z1 * z1 - z0 * z0 * z0) / 3; };
  const double ixx_origin =
      izz / 2 + 1000.0 * (polygon_area(kMugOuter) * z2(0, kMugHeight) -
                          polygon_area(kMugInner) * z2(kMugFloor, kMugHeight));
  const double ixx = ixx_origin - mass * centre_z * centre_z;

  const LinkInertia inertia = model.link_inertia("mug");
  EXPECT_TRUE(inertia.from_mesh);
  EXPECT_NEAR(inertia.mass, mass, 1e-4 * mass);
  EXPECT_NEAR(inertia.centre_of_mass[0], 0.0, 1e-7);
  EXPECT_NEAR(inertia.centre_of_mass[1], 0.0, 1e-7);
  EXPECT_NEAR(inertia.centre_of_mass[2], centre_z, 1e-4 * centre_z);
  EXPECT_NEAR(inertia.inertia[2][2], izz, 1e-4 * izz);
  EXPECT_NEAR(inertia.inertia[0][0], ixx, 1e-4 * ixx);
  EXPECT_NEAR(inertia.inertia[1][1], ixx, 1e-4 * ixx);
  EXPECT_NEAR(inertia.inertia[0][1], 0.0, 1e-6 * ixx);
  EXPECT_NEAR(body.getCenterOfMassPosition().z(), centre_z, 1e-6);
}

// The convex parts of a body's shape, in the world frame, as the planes of their hulls
// (normal . x <= offset inside), computed with Bullet's btConvexHullComputer from each part's
// vertices, and their margins.
struct PartHull {
  std::vector<std::array<double, 4>> planes;  // nx, ny, nz, offset
  double margin = 0.0;
  // Signed distance-like depth of `p`: the largest plane distance less the margin (<= 0 inside;
  // exact inside and off the middle of a face, an underestimate of the distance near edges).
  double depth(const btVector3& p) const {
    double worst = -1e9;
    for (const auto& q : planes) worst = std::max(worst, q[0] * p.x() + q[1] * p.y() + q[2] * p.z() - q[3]);
    return worst - margin;
  }
};
std::vector<PartHull> part_hulls(const btRigidBody& body) {
  std::vector<std::pair<const btConvexHullShape*, btTransform>> parts;
  const btCollisionShape* shape = body.getCollisionShape();
  if (shape->getShapeType() == COMPOUND_SHAPE_PROXYTYPE) {
    const auto& compound = static_cast<const btCompoundShape&>(*shape);
    for (int i = 0; i < compound.getNumChildShapes(); ++i)
      parts.emplace_back(static_cast<const btConvexHullShape*>(compound.getChildShape(i)),
                         body.getWorldTransform() * compound.getChildTransform(i));
  } else {
    parts.emplace_back(static_cast<const btConvexHullShape*>(shape), body.getWorldTransform());
  }
  std::vector<PartHull> hulls;
  for (const auto& [hull_shape, transform] : parts) {
    std::vector<double> coordinates;
    for (int i = 0; i < hull_shape->getNumPoints(); ++i) {
      const btVector3 p = transform * hull_shape->getUnscaledPoints()[i];
      coordinates.insert(coordinates.end(), {double(p.x()), double(p.y()), double(p.z())});
    }
    btConvexHullComputer hull;
    hull.compute(coordinates.data(), 3 * sizeof(double), hull_shape->getNumPoints(), 0, 0);
    btVector3 centre(0, 0, 0);
    for (int i = 0; i < hull.vertices.size(); ++i) centre += hull.vertices[i] / btScalar(hull.vertices.size());
    PartHull part;
    part.margin = hull_shape->getMargin();
    for (int f = 0; f < hull.faces.size(); ++f) {
      const btConvexHullComputer::Edge* edge = &hull.edges[hull.faces[f]];
      const btVector3 a = hull.vertices[edge->getSourceVertex()];
      const btVector3 b = hull.vertices[edge->getTargetVertex()];
      const btVector3 c = hull.vertices[edge->getNextEdgeOfFace()->getTargetVertex()];
      btVector3 n = (b - a).cross(c - a).normalized();
      if (n.dot(centre - a) > 0) n = -n;
      part.planes.push_back({double(n.x()), double(n.y()), double(n.z()), double(n.dot(a))});
    }
    hulls.push_back(part);
  }
  return hulls;
}
double deepest(const std::vector<PartHull>& hulls, const btVector3& p) {
  double d = 1e9;
  for (const PartHull& h : hulls) d = std::min(d, h.depth(p));
  return d;
}

// The parts, by their hulls' geometry: every point of the wall and the floor is inside one (the
// middle of the 6 mm wall by 1 mm at least, where two parts meet), points 1 mm off the outside
// and below are outside all, and
// the cavity is free beyond 5 mm from its wall and floor (measured: parts reach 4.1 mm into it,
// the chord of a curved wall segment).
// By geometry rather than Bullet's contact queries: in Bullet's float build GJK takes simplex
// points closer than 1 cm for one (btVoronoiSimplexSolver's equal-vertex threshold, 1e-4 m^2),
// and a sphere against a hull with features finer than that (this 6 mm wall) is then misjudged
// by millimetres; the double build has no such threshold.
TEST(UrdfMesh, TheMugsPartsFillItsWallsAndFloorAndLeaveTheCavityFree) {
  World w;
  const UrdfModel model = UrdfModel::load(kDataDir + "/mug_mesh.urdf", w.world);
  const std::vector<PartHull> hulls = part_hulls(model.body("mug"));
  const double half_side = std::numbers::pi / kMugSides;
  // The polygons' apothems: the distance from the axis to the middle of a side.
  const double outer = kMugOuter * std::cos(half_side), inner = kMugInner * std::cos(half_side);
  const auto at = [](double radius, double angle, double z) {
    return btVector3(btScalar(radius * std::cos(angle)), btScalar(radius * std::sin(angle)),
                     btScalar(z));
  };
  for (int k = 0; k < 4 * kMugSides; ++k) {
    const double angle = half_side * (k + 0.5) / 2;
    for (double z = 0.003; z < kMugHeight - 0.002; z += 0.004) {
      const double middle = (outer + inner) / 2;
      EXPECT_LE(deepest(hulls, at(middle, angle, z)), -0.001) << "wall at angle " << angle << ", z " << z;
      EXPECT_GT(deepest(hulls, at(kMugOuter + 0.001, angle, z)), 0.0) << "outside at " << angle << ", " << z;
    }
    for (double radius = 0; radius < inner; radius += 0.004) {
      EXPECT_LE(deepest(hulls, at(radius, angle, kMugFloor / 2)), -0.001) << "floor at " << radius;
      EXPECT_GT(deepest(hulls, at(radius, angle, -0.001)), 0.0) << "below at " << radius;
    }
    for (double radius = 0; radius < inner - 0.005; radius += 0.002)
      for (double z = kMugFloor + 0.005; z < kMugHeight + 0.01; z += 0.002)
        EXPECT_GT(deepest(hulls, at(radius, angle, z)), 0.0) << "cavity at r " << radius << ", z " << z;
  }
}

TEST(UrdfMesh, ABallDroppedIntoTheMugRestsOnItsFloor) {
  World w;
  UrdfLoadOptions fixed;
  fixed.fixed_base = true;
  const UrdfModel mug = UrdfModel::load(kDataDir + "/mug_mesh.urdf", w.world, fixed);
  const double r = 0.01;
  btSphereShape sphere{btScalar(r)};
  btVector3 inertia;
  sphere.calculateLocalInertia(0.05f, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(0.05f, nullptr, &sphere, inertia);
  info.m_startWorldTransform.setOrigin(btVector3(0.005f, 0, 0.07f));
  btRigidBody ball(info);
  w.world.addRigidBody(&ball);
  w.step(500);  // fallen and landed
  // Then on the floor (rolling, without rolling friction) within Bullet's resting penetration
  // (under a millimetre), and inside the cup.
  for (int check = 0; check < 10; ++check) {
    w.step(100);
    const btVector3 p = ball.getCenterOfMassPosition();
    EXPECT_NEAR(p.z(), kMugFloor + r, 1e-3) << check;
    EXPECT_LT(std::hypot(p.x(), p.y()), kMugInner - r + 1e-3) << check;
    EXPECT_LT(std::abs(ball.getLinearVelocity().z()), 0.01) << check;
  }
  w.world.removeRigidBody(&ball);
}

TEST(UrdfMesh, TheMugStandsUprightOnTheGround) {
  World w;
  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btRigidBody ground(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, &plane));
  w.world.addRigidBody(&ground);
  UrdfLoadOptions options;
  options.base_pose.setOrigin(btVector3(0, 0, 0.002f));
  const UrdfModel mug = UrdfModel::load(kDataDir + "/mug_mesh.urdf", w.world, options);
  w.step(1000);
  const btTransform frame = mug.link_world_transform("mug");
  EXPECT_NEAR(frame.getOrigin().z(), 0.0, 1.5e-3);  // its underside on the ground
  EXPECT_GT((frame.getBasis() * btVector3(0, 0, 1)).z(), 0.9999);
  EXPECT_LT(mug.body("mug").getLinearVelocity().length(), 0.01);
  w.world.removeRigidBody(&ground);
}

// ---- an open (not closed) mesh ----------------------------------------------------------------

// The box without its top: 10 triangles, 4 open edges, convex (part of its hull's boundary).
std::string open_box_obj() {
  return obj_text({{-0.01, -0.01, -0.01}, {0.01, -0.01, -0.01}, {-0.01, 0.01, -0.01},
                   {0.01, 0.01, -0.01}, {-0.01, -0.01, 0.01}, {0.01, -0.01, 0.01},
                   {-0.01, 0.01, 0.01}, {0.01, 0.01, 0.01}},
                  {{0, 2, 3}, {0, 3, 1}, {0, 1, 5}, {0, 5, 4}, {2, 6, 7},
                   {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}});
}

TEST(UrdfMesh, AnOpenConvexMeshWithAnInertialIsItsHull) {
  Scratch scratch;
  scratch.write("open_box.obj", open_box_obj());
  World w;
  const UrdfModel model =
      UrdfModel::load(scratch.write("open.urdf", one_link_urdf(mesh_element("open_box.obj"))), w.world);
  ASSERT_EQ(model.body("body").getCollisionShape()->getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE);
  expect_box_aabb(model.body("body"), btVector3(0, 0, 0), {0.01, 0.01, 0.01}, "open box");
}

// ---- bad input: the message names the file, the link and the mesh -----------------------------

struct BadMesh {
  std::string name;
  std::string mesh_file;     // written to the scratch folder when not empty
  std::string mesh_text;
  std::string geometry;      // the <geometry> content
  bool inertial;
  std::string problem;       // in the message
};

class BadMeshTest : public ::testing::TestWithParam<BadMesh> {};

TEST_P(BadMeshTest, IsRefusedNamingFileLinkAndMesh) {
  const BadMesh& bad = GetParam();
  Scratch scratch;
  if (!bad.mesh_file.empty()) scratch.write(bad.mesh_file, bad.mesh_text);
  const std::string urdf = scratch.write("bad.urdf", one_link_urdf(bad.geometry, bad.inertial));
  const std::string message = load_error(urdf);
  const std::size_t quote = bad.geometry.find('"');
  const std::string filename =
      bad.geometry.substr(quote + 1, bad.geometry.find('"', quote + 1) - quote - 1);
  EXPECT_THAT(message, HasSubstr(urdf + ": link 'body': mesh '" + filename + "': ")) << message;
  EXPECT_THAT(message, HasSubstr(bad.problem)) << message;
}

// A closed, concave torus (R 50 mm, tube 20 mm) of 48 x 24 quads: 2304 triangles.
std::string torus_obj() {
  const int around = 48, tube = 24;
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 3>> triangles;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * std::numbers::pi * i / around, v = 2 * std::numbers::pi * j / tube;
      vertices.push_back({(0.05 + 0.02 * std::cos(v)) * std::cos(u),
                          (0.05 + 0.02 * std::cos(v)) * std::sin(u), 0.02 * std::sin(v)});
      const int a = i * tube + j, b = ((i + 1) % around) * tube + j;
      const int c = ((i + 1) % around) * tube + (j + 1) % tube, d = i * tube + (j + 1) % tube;
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  return obj_text(vertices, triangles);
}

// A step (an open, concave surface): floor, riser and tread, 6 triangles.
std::string step_obj() {
  return obj_text({{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.01, 0}, {0, 0.01, 0}, {0.01, 0, 0.01},
                   {0.01, 0.01, 0.01}, {0.02, 0, 0.01}, {0.02, 0.01, 0.01}},
                  {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}, {4, 6, 7}, {4, 7, 5}});
}

INSTANTIATE_TEST_SUITE_P(
    UrdfMesh, BadMeshTest,
    ::testing::Values(
        BadMesh{"missing", "", "", mesh_element("no_such.stl"), true, "file not found"},
        BadMesh{"missing_absolute", "", "", mesh_element("/no/such/folder/box.stl"), true,
                "file not found: '/no/such/folder/box.stl'"},
        BadMesh{"missing_package", "", "", mesh_element("package://pkg/meshes/none.stl"), true,
                "file not found (package://: looked for "},
        BadMesh{"package_without_path", "", "", mesh_element("package://pkg"), true,
                "package:// needs a package name and a path"},
        BadMesh{"other_scheme", "", "", mesh_element("http://example.org/box.stl"), true,
                "unsupported URI scheme 'http://'"},
        BadMesh{"folder", "folder.stl/keep", "", mesh_element("folder.stl"), true, "is not a file"},
        BadMesh{"unreadable_stl", "garbage.stl", "not a mesh, just some words", mesh_element("garbage.stl"),
                true, "cannot read"},
        BadMesh{"unreadable_dae", "broken.dae", "<COLLADA>broken", mesh_element("broken.dae"), true,
                "cannot read"},
        BadMesh{"empty_file", "empty.stl", "", mesh_element("empty.stl"), true, "cannot read"},
        BadMesh{"stl_without_facets", "none.stl", "solid none\nendsolid none\n",
                mesh_element("none.stl"), true, "has no triangles"},
        BadMesh{"obj_of_points_only", "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
                mesh_element("points.obj"), true, "has no triangles"},
        BadMesh{"obj_of_lines_only", "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n",
                mesh_element("lines.obj"), true, "has no triangles"},
        BadMesh{"nan_vertex", "nan.obj",
                "v nan 0 0\nv 0.01 0 0\nv 0 0.01 0\nv 0 0 0.01\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
                mesh_element("nan.obj"), true, "not a finite number"},
        BadMesh{"other_format", "box.ply", "ply\n", mesh_element("box.ply"), true,
                "format '.ply' is not supported (STL, OBJ or DAE)"},
        BadMesh{"flat", "square.obj",
                "v 0 0 0\nv 0.01 0 0\nv 0.01 0.01 0\nv 0 0.01 0\nf 1 2 3\nf 1 3 4\n",
                mesh_element("square.obj"), true, "is flat"},
        BadMesh{"open_without_inertial", "open_box.obj", open_box_obj(), mesh_element("open_box.obj"),
                false, "is not a closed surface (4 edges"},
        BadMesh{"open_and_concave", "step.obj", step_obj(), mesh_element("step.obj"), true,
                "is concave and not a closed surface"},
        BadMesh{"too_many_triangles_to_decompose", "torus.obj", torus_obj(),
                mesh_element("torus.obj"), true,
                "is concave and has 2304 triangles; convex decomposition takes at most 2000"}),
    [](const ::testing::TestParamInfo<BadMesh>& info) { return info.param.name; });

// Malformed <mesh> elements are refused by the structure check, with the file and the line.
struct BadElement {
  std::string name;
  std::string mesh;     // the <mesh> element
  std::string problem;
  bool names_mesh;      // the message names the mesh (it has a filename)
};

class BadMeshElementTest : public ::testing::TestWithParam<BadElement> {};

TEST_P(BadMeshElementTest, IsRefusedNamingFileLineLinkAndMesh) {
  const BadElement& bad = GetParam();
  Scratch scratch;
  const std::string urdf = scratch.write("element.urdf", one_link_urdf(bad.mesh));
  const std::string message = load_error(urdf);
  // The <collision> is on line 5 of one_link_urdf's text.
  EXPECT_THAT(message, HasSubstr(urdf + ":5: link 'body': ")) << message;
  if (bad.names_mesh) {
    EXPECT_THAT(message, HasSubstr("link 'body': mesh 'box.stl': ")) << message;
  }
  EXPECT_THAT(message, HasSubstr(bad.problem)) << message;
}

INSTANTIATE_TEST_SUITE_P(
    UrdfMesh, BadMeshElementTest,
    ::testing::Values(
        BadElement{"no_filename", "<mesh/>", "<mesh> needs a filename", false},
        BadElement{"empty_filename", "<mesh filename=\"\"/>", "<mesh> needs a filename", false},
        BadElement{"blank_filename", "<mesh filename=\"  \"/>", "<mesh> needs a filename", false},
        BadElement{"scale_nan", mesh_element("box.stl", " scale=\"nan 1 1\""), "not a finite number", true},
        BadElement{"scale_inf", mesh_element("box.stl", " scale=\"1 inf 1\""), "not a finite number", true},
        BadElement{"scale_zero", mesh_element("box.stl", " scale=\"1 1 0\""), "must be > 0", true},
        BadElement{"scale_negative", mesh_element("box.stl", " scale=\"-1 1 1\""), "must be > 0", true},
        BadElement{"scale_two_numbers", mesh_element("box.stl", " scale=\"1 1\""), "needs 3 numbers", true},
        BadElement{"scale_four_numbers", mesh_element("box.stl", " scale=\"1 1 1 1\""), "needs 3 numbers",
                   true},
        BadElement{"scale_word", mesh_element("box.stl", " scale=\"1 one 1\""), "not a finite number", true}),
    [](const ::testing::TestParamInfo<BadElement>& info) { return info.param.name; });

TEST(UrdfMesh, AMovingLinkWithAMeshAndAnotherCollisionNeedsAnInertial) {
  Scratch scratch;
  const std::string urdf = scratch.write(
      "two.urdf",
      "<?xml version=\"1.0\"?>\n<robot name=\"two\">\n  <link name=\"body\">\n"
      "    <collision><geometry>" + mesh_element(kBoxStl) + "</geometry></collision>\n"
      "    <collision><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>\n"
      "  </link>\n</robot>\n");
  const std::string message = load_error(urdf);
  EXPECT_THAT(message, HasSubstr(urdf + ": link 'body': a moving link needs <inertial>"));
  EXPECT_THAT(message, HasSubstr("only when the mesh is its one <collision>"));
}

TEST(UrdfMesh, ABadMeshOnALaterLinkLeavesTheWorldEmpty) {
  Scratch scratch;
  const std::string urdf = scratch.write(
      "chain.urdf",
      "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n"
      "  <link name=\"base\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>\n"
      "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child link=\"tip\"/></joint>\n"
      "  <link name=\"tip\"><collision><geometry>" + mesh_element("gone.obj") +
          "</geometry></collision></link>\n</robot>\n");
  UrdfLoadOptions fixed;
  fixed.fixed_base = true;
  EXPECT_THAT(load_error(urdf, fixed), HasSubstr(urdf + ": link 'tip': mesh 'gone.obj': file not found"));
}

TEST(UrdfMesh, TheDensityOptionMustBePositive) {
  for (const double density : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    UrdfLoadOptions options;
    options.mesh_density = density;
    EXPECT_THAT(load_error(kDataDir + "/box_mesh_package.urdf", options),
                HasSubstr("mesh_density option must be > 0"))
        << density;
  }
}

// ---- object files in the grasp scenarios (simulate --object FILE) ------------------------------
//
// The meshed box of urdf/box_mesh.urdf in the gripper against the primitive box of box.urdf run
// the same way, and against the oracle's prediction from the input files' own text (the object's
// <inertial> masses summed by tests/oracle, the gripper's mu), never from the loaded bodies.

const std::string kBoxMeshUrdf = kUrdfDir + "/box_mesh.urdf";
constexpr double kHoldGripForce = 5.0;  // N, hold and lift

ScenarioOptions with_object_file(Scenario kind, models::FingertipShape shape, const std::string& file) {
  ScenarioOptions o = test::scenario(kind, shape);
  o.object = ScenarioObject::from_file(file);
  return o;
}

class MeshedBoxScenario : public ::testing::TestWithParam<models::FingertipShape> {};

TEST_P(MeshedBoxScenario, SlipsOutAtThePrimitiveBoxsGripForce) {
  const ScenarioOptions primitive = test::scenario(Scenario::release, GetParam());
  const ScenarioOptions meshed = with_object_file(Scenario::release, GetParam(), kBoxMeshUrdf);
  const ScenarioResult p = run_scenario(primitive), m = run_scenario(meshed);
  ASSERT_TRUE(p.slipped && m.slipped) << "no onset found";
  EXPECT_EQ(m.object_urdf, kBoxMeshUrdf);
  const double oracle_onset = oracle::release_onset_grip_force(oracle::mass_from_urdf(kBoxMeshUrdf),
                                                               test::oracle_fingertip(meshed).mu);
  const double measured = test::onset_force(m);
  std::printf("release %s: meshed / primitive - 1 = %+.3e, meshed / oracle - 1 = %+.4f %%\n",
              models::to_string(GetParam()).data(), measured / test::onset_force(p) - 1.0,
              100.0 * (measured / oracle_onset - 1.0));
  // Measured: the meshed box's onset is the primitive box's to the last digit (Bullet's contacts
  // with the 12-triangle hull are the box's). Bounded at 1e-4, three steps of the slow ramp (3e-5
  // of the force each), the resolution of an onset.
  EXPECT_NEAR(measured / test::onset_force(p), 1.0, 1e-4);
  // Measured: -0.109 % for both shapes (the ramp's detection lag, as for the primitive box);
  // bounded at 0.33 %, three times that.
  EXPECT_NEAR(measured / oracle_onset, 1.0, 0.0033) << "measured " << measured << " N, oracle " << oracle_onset;
}

TEST_P(MeshedBoxScenario, IsHeldAsThePrimitiveBoxIs) {
  ScenarioOptions primitive = test::scenario(Scenario::hold, GetParam());
  primitive.grip_force = kHoldGripForce;
  ScenarioOptions meshed = with_object_file(Scenario::hold, GetParam(), kBoxMeshUrdf);
  meshed.grip_force = kHoldGripForce;
  const ScenarioResult p = run_scenario(primitive), m = run_scenario(meshed);
  EXPECT_FALSE(m.slipped);
  const double oracle_utilisation = oracle::hold_utilisation(oracle::mass_from_urdf(kBoxMeshUrdf),
                                                             test::oracle_fingertip(meshed).mu, kHoldGripForce);
  const double measured = test::hold_measurement(m).utilisation;
  const double primitive_measured = test::hold_measurement(p).utilisation;
  std::printf("hold %s: meshed / primitive - 1 = %+.3e, meshed / oracle - 1 = %+.3e\n",
              models::to_string(GetParam()).data(), measured / primitive_measured - 1.0,
              measured / oracle_utilisation - 1.0);
  // Measured: 5.9e-7 (hemicylinder) and 1.3e-7 (hemisphere) from the primitive box, 3.2e-7 and
  // 1.5e-7 from the oracle (4.4e-7 and 4.0e-7 at most with the plugin a few edits earlier);
  // bounded at about three times the largest: 1.8e-6 and 1.2e-6.
  EXPECT_NEAR(measured / primitive_measured, 1.0, 1.8e-6);
  EXPECT_NEAR(measured / oracle_utilisation, 1.0, 1.2e-6);
}

TEST_P(MeshedBoxScenario, IsLiftedOffTheTableAsThePrimitiveBoxIs) {
  ScenarioOptions primitive = test::scenario(Scenario::lift, GetParam());
  primitive.grip_force = kHoldGripForce;
  ScenarioOptions meshed = with_object_file(Scenario::lift, GetParam(), kBoxMeshUrdf);
  meshed.grip_force = kHoldGripForce;
  const ScenarioResult p = run_scenario(primitive), m = run_scenario(meshed);
  EXPECT_FALSE(m.slipped);
  const LiftMeasurement& lifted = test::outcome_of<LiftOutcome>(m).measured;
  const double oracle_utilisation = oracle::hold_utilisation(oracle::mass_from_urdf(kBoxMeshUrdf),
                                                             test::oracle_fingertip(meshed).mu, kHoldGripForce);
  const double measured = lifted.hold.utilisation;
  const double primitive_measured = test::hold_measurement(p).utilisation;
  std::printf("lift %s: meshed / primitive - 1 = %+.3e, meshed / oracle - 1 = %+.3e, lift %.9f m\n",
              models::to_string(GetParam()).data(), measured / primitive_measured - 1.0,
              measured / oracle_utilisation - 1.0, lifted.lift_m);
  // Measured: 1.0e-4 (hemisphere) and 4.7e-5 (hemicylinder) from the primitive box, 2.1e-4 and
  // 4.7e-6 from the oracle (the primitive box: 1.1e-4 and 4.3e-5); bounded at about three times
  // the larger: 3e-4 and 6.5e-4. The box rises with the gripper's 50 mm to within 1.3e-8 m;
  // bounded at 4e-8 m.
  EXPECT_NEAR(measured / primitive_measured, 1.0, 3e-4);
  EXPECT_NEAR(measured / oracle_utilisation, 1.0, 6.5e-4);
  EXPECT_NEAR(lifted.lift_m, 0.05, 4e-8);
}

INSTANTIATE_TEST_SUITE_P(BothShapes, MeshedBoxScenario, ::testing::ValuesIn(test::kShapes),
                         [](const auto& info) { return std::string(models::to_string(info.param)); });

// Mass from the mesh: tests/data/urdf/box_mesh_package.urdf has no <inertial>, so the box of
// meshes/box.stl weighs its volume at the loader's 1000 kg/m^3; and an object of two links (a body
// and a lid on a fixed joint, tests/data/urdf/box_two_links.urdf) weighs both. Each slips out at the
// oracle's grip force for that weight.
TEST(ObjectFileScenario, SlipsAtTheWeightOfItsMeshOrOfAllItsLinks) {
  const double mesh_mass = 8.0 * kBoxHalf[0] * kBoxHalf[1] * kBoxHalf[2] * 1000.0;  // 0.25 kg
  const std::string two_links = kDataDir + "/box_two_links.urdf";
  struct Case {
    std::string file;
    double mass;  // kg, the oracle's
    int links;
  };
  for (const Case& c : {Case{kDataDir + "/box_mesh_package.urdf", mesh_mass, 1},
                        Case{two_links, oracle::mass_from_urdf(two_links), 2}}) {
    const ScenarioOptions o = with_object_file(Scenario::release, models::FingertipShape::hemisphere, c.file);
    const ScenarioResult r = run_scenario(o);
    ASSERT_TRUE(r.slipped) << c.file;
    EXPECT_EQ(r.object_links, c.links) << c.file;
    // The loaded bodies' float masses: 1e-7 of rounding.
    EXPECT_NEAR(r.mass / c.mass, 1.0, 1e-6) << c.file;
    EXPECT_NEAR(r.grasped_width, 2.0 * kBoxHalf[1], 1e-6) << c.file;
    const double onset = oracle::release_onset_grip_force(c.mass, test::oracle_fingertip(o).mu);
    const double measured = test::onset_force(r);
    std::printf("release %s: measured / oracle - 1 = %+.4f %%\n", c.file.c_str(), 100.0 * (measured / onset - 1.0));
    // Measured: -0.111 % (mesh mass) and -0.112 % (two links); bounded at 0.34 %, three times that.
    EXPECT_NEAR(measured / onset, 1.0, 0.0034) << c.file;
  }
}

}  // namespace
}  // namespace softfinger::sim
