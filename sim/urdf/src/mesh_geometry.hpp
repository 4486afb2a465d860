#pragma once
// Collision meshes for the URDF loader (internal to sim/): reading a mesh file (assimp), the
// closed-surface test, volume and mass properties by the divergence theorem, the convex hull and
// the concavity test, the convex decomposition (Bullet's HACD) and the Bullet hull shapes.
//
// Every function that can fail throws std::invalid_argument with only what is wrong ("has no
// triangles"); the loader puts "<file>: link '<name>': mesh '<filename>': " in front.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class btConvexHullShape;

namespace softfinger::sim::detail {

using Point = std::array<double, 3>;

struct TriangleMesh {
  std::vector<Point> vertices;  // distinct positions (welded), finite
  // Counter-clockwise seen from outside for a closed mesh; no triangle repeats a vertex.
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The triangles of every mesh in the file (STL, OBJ or DAE, by its extension), with the file's
// node transforms applied, multiplied by `scale` per axis. Points and lines are dropped; vertices
// at the same position are merged (STL repeats them per triangle, OBJ groups repeat them), so that
// edges can be matched. A DAE keeps its <unit> (assimp applies it) but not its <up_axis>: a URDF's
// meshes are in the link's frame as they are.
TriangleMesh read_mesh(const std::string& path, const Point& scale);

// Edges used by a triangle without a triangle using them the other way round: 0 for a closed,
// consistently oriented surface (what the volume integrals need).
std::size_t unmatched_edges(const TriangleMesh& mesh);

// Length of the diagonal of the vertices' bounding box, m.
double bounding_diagonal(const TriangleMesh& mesh);

// Turns the triangles of a closed mesh round if they face inwards (negative signed volume), as
// the ray casts of the decomposition need; returns the enclosed volume (>= 0).
double face_outwards(TriangleMesh& mesh);

// Mass properties of the solid a closed mesh bounds, at unit density (so mass = volume), in the
// mesh's frame; volume 0 if it encloses none. Either orientation.
struct SolidProperties {
  double volume = 0.0;                            // m^3
  Point centre{};                                 // m
  std::array<std::array<double, 3>, 3> inertia{}; // m^5 (kg m^2 per kg/m^3), about the centre
};
SolidProperties solid_properties(const TriangleMesh& mesh);

// Volume of the convex hull of the mesh's vertices (0 if they are flat).
double hull_volume(const std::vector<Point>& points);

// Whether every triangle lies in a supporting plane of the vertex set (all vertices on one side
// of it, within `tolerance` m): true exactly when the surface is part of its hull's boundary.
// For meshes that are not closed, whose volume is not defined.
bool on_its_hull(const TriangleMesh& mesh, double tolerance);

// Convex parts of a closed, outward-facing concave mesh: Bullet's HACD (hierarchical approximate
// convex decomposition) clusters its triangles into nearly convex patches, and a part is the
// points of a patch and of the patch moved into the solid by the thinnest wall under it (their
// hull is the part). Serialised: HACD keeps global state.
struct DecompositionParameters {
  double concavity = 0.0;        // HACD's largest concavity of a patch, in bounding-box diagonals
  std::size_t max_vertices = 0;  // HACD's vertices per patch hull
};
std::vector<std::vector<Point>> decompose(const TriangleMesh& mesh,
                                          const DecompositionParameters& parameters);

// A Bullet hull of `points` with at most `max_vertices` vertices and Bullet's collision margin
// inside it: its faces are moved inwards by the margin (clamped to a tenth of its inner radius,
// as btBoxShape clamps it to a tenth of its smallest half extent), so that with the margin added
// back the shape's surface is the hull's own, with edges rounded by the margin, and so is its
// cached AABB. Too many vertices: the hull of those Bullet's HullLibrary picks (greedily the
// farthest out), a hull inside the original.
// Place the shape at `centre` in the points' frame: the centroid of its vertices when the hull
// does not hold the frame's origin (Bullet's GJK starts from the shapes' origins), else 0.
struct HullShape {
  std::unique_ptr<btConvexHullShape> shape;
  Point centre{};
};
HullShape make_hull_shape(const std::vector<Point>& points, int max_vertices);

}  // namespace softfinger::sim::detail
