#include "mesh_geometry.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <HACD/hacdHACD.h>
#include <LinearMath/btConvexHull.h>
#include <LinearMath/btConvexHullComputer.h>

namespace softfinger::sim::detail {
namespace {

Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Bounding box {low, high} of a point set (non-empty).
std::pair<Point, Point> bounds(const std::vector<Point>& points) {
  Point low = points.front(), high = points.front();
  for (const Point& p : points)
    for (int i = 0; i < 3; ++i) {
      low[i] = std::min(low[i], p[i]);
      high[i] = std::max(high[i], p[i]);
    }
  return {low, high};
}

double diagonal(const std::vector<Point>& points) {
  const auto [low, high] = bounds(points);
  const Point d = minus(high, low);
  return std::sqrt(dot(d, d));
}

std::string lower_case(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

// ---- reading ---------------------------------------------------------------------------------

TriangleMesh read_mesh(const std::string& path, const Point& scale) {
  namespace fs = std::filesystem;
  // Only the formats URDF meshes come in and this loader is tested with: assimp reads dozens
  // more, each with its own conventions for units and axes.
  const std::string extension = lower_case(fs::path(path).extension().string());
  if (extension != ".stl" && extension != ".obj" && extension != ".dae")
    throw std::invalid_argument("format '" + fs::path(path).extension().string() +
                                "' is not supported (STL, OBJ or DAE)");
  std::error_code error;
  if (!fs::exists(path, error)) throw std::invalid_argument("file not found: '" + path + "'");
  if (!fs::is_regular_file(path, error)) throw std::invalid_argument("'" + path + "' is not a file");
  if (!std::ifstream(path, std::ios::binary)) throw std::invalid_argument("cannot open '" + path + "'");

  Assimp::Importer importer;
  // assimp turns a Z_UP Collada file to Y up; a URDF mesh is in the link frame as written.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // PreTransformVertices: the node transforms of a DAE (and its <unit>) baked into the vertices.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    const std::string reason = importer.GetErrorString();
    // assimp's words for a file it read but found no triangles in (an STL with no facets, an
    // OBJ of points or lines: its post-processing then drops every mesh).
    const std::string words = lower_case(reason);
    if (words.find("no output meshes") != std::string::npos ||
        words.find("no meshes") != std::string::npos)
      throw std::invalid_argument("has no triangles ('" + path + "')");
    throw std::invalid_argument("cannot read '" + path + "': " +
                                (reason.empty() ? std::string("assimp gave no reason") : reason));
  }

  TriangleMesh mesh;
  // Welding by exact position: the same point written twice reads as the same float.
  std::map<std::array<float, 3>, std::uint32_t> index_of;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    std::vector<std::uint32_t> welded(part.mNumVertices);
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::invalid_argument("has a vertex that is not a finite number");
      const std::array<float, 3> key = {float(p.x), float(p.y), float(p.z)};
      const auto [it, added] = index_of.emplace(key, std::uint32_t(mesh.vertices.size()));
      if (added)
        mesh.vertices.push_back(
            {double(key[0]) * scale[0], double(key[1]) * scale[1], double(key[2]) * scale[2]});
      welded[v] = it->second;
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines; polygons were triangulated
      const std::array<std::uint32_t, 3> t = {welded[face.mIndices[0]], welded[face.mIndices[1]],
                                              welded[face.mIndices[2]]};
      // A triangle on two points has no area and, welded, would pair its own edges.
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty()) throw std::invalid_argument("has no triangles ('" + path + "')");
  return mesh;
}

// ---- closed surface, volume, mass properties -------------------------------------------------

std::size_t unmatched_edges(const TriangleMesh& mesh) {
  // Each undirected edge counts +1 for every use as (low, high) and -1 for every use as
  // (high, low): a closed, consistently oriented surface uses each edge as often either way.
  std::map<std::pair<std::uint32_t, std::uint32_t>, long> balance;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      if (a < b)
        ++balance[{a, b}];
      else
        --balance[{b, a}];
    }
  std::size_t unmatched = 0;
  for (const auto& [edge, count] : balance) unmatched += std::size_t(std::labs(count));
  return unmatched;
}

SolidProperties solid_properties(const TriangleMesh& mesh) {
  // Divergence theorem: the solid is the signed sum of the tetrahedra (r, a, b, c) over the
  // triangles, r a reference point (the box centre, so that the terms stay small and do not
  // cancel). Per tetrahedron with the vertices taken relative to r: volume det(a, b, c) / 6,
  // first moment volume (a + b + c) / 4, second moment
  //   integral x_i x_j = volume / 20 (a_i a_j + b_i b_j + c_i c_j + s_i s_j),  s = a + b + c.
  const auto [low, high] = bounds(mesh.vertices);
  const Point r = {(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, (low[2] + high[2]) / 2};
  double volume = 0.0;
  Point first{};
  std::array<std::array<double, 3>, 3> second{};
  for (const auto& t : mesh.triangles) {
    const Point a = minus(mesh.vertices[t[0]], r), b = minus(mesh.vertices[t[1]], r),
                c = minus(mesh.vertices[t[2]], r);
    const double v = dot(a, cross(b, c)) / 6.0;
    const Point s = {a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]};
    volume += v;
    for (int i = 0; i < 3; ++i) {
      first[std::size_t(i)] += v * s[std::size_t(i)] / 4.0;
      for (int j = 0; j < 3; ++j) {
        const std::size_t ui = std::size_t(i), uj = std::size_t(j);
        second[ui][uj] += v / 20.0 * (a[ui] * a[uj] + b[ui] * b[uj] + c[ui] * c[uj] + s[ui] * s[uj]);
      }
    }
  }
  // Inward-facing triangles give every integral the opposite sign.
  const double sign = volume < 0 ? -1.0 : 1.0;
  SolidProperties solid;
  solid.volume = sign * volume;
  const double d = diagonal(mesh.vertices);
  // Below this the "solid" is flat or its triangles cancel: there is no body to weigh.
  if (!(solid.volume > 1e-12 * d * d * d)) return solid;
  const Point offset = {sign * first[0] / solid.volume, sign * first[1] / solid.volume,
                        sign * first[2] / solid.volume};
  for (int i = 0; i < 3; ++i) solid.centre[std::size_t(i)] = r[std::size_t(i)] + offset[std::size_t(i)];
  // Second moments about the centre (parallel axis), then the inertia tensor tr(C) 1 - C.
  std::array<std::array<double, 3>, 3> central{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      central[i][j] = sign * second[i][j] - solid.volume * offset[i] * offset[j];
  const double trace = central[0][0] + central[1][1] + central[2][2];
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) solid.inertia[i][j] = (i == j ? trace : 0.0) - central[i][j];
  return solid;
}

double bounding_diagonal(const TriangleMesh& mesh) { return diagonal(mesh.vertices); }

double face_outwards(TriangleMesh& mesh) {
  const Point r = mesh.vertices.front();
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += dot(minus(mesh.vertices[t[0]], r),
                  cross(minus(mesh.vertices[t[1]], r), minus(mesh.vertices[t[2]], r))) / 6.0;
  if (volume < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return std::abs(volume);
}

// ---- hulls -----------------------------------------------------------------------------------

namespace {

// Volume of a hull computed by btConvexHullComputer: its faces fanned into tetrahedra.
double computed_hull_volume(const btConvexHullComputer& hull) {
  if (hull.vertices.size() < 4) return 0.0;
  const btVector3 r = hull.vertices[0];
  double volume = 0.0;
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* edge = first->getNextEdgeOfFace();
    const btVector3 a = hull.vertices[first->getSourceVertex()] - r;
    for (; edge->getTargetVertex() != first->getSourceVertex(); edge = edge->getNextEdgeOfFace()) {
      const btVector3 b = hull.vertices[edge->getSourceVertex()] - r;
      const btVector3 c = hull.vertices[edge->getTargetVertex()] - r;
      volume += double(a.dot(b.cross(c))) / 6.0;
    }
  }
  return std::abs(volume);
}

}  // namespace

double hull_volume(const std::vector<Point>& points) {
  btConvexHullComputer hull;
  hull.compute(points.front().data(), int(sizeof(Point)), int(points.size()), 0, 0);
  return computed_hull_volume(hull);
}

bool on_its_hull(const TriangleMesh& mesh, double tolerance) {
  for (const auto& t : mesh.triangles) {
    const Point& a = mesh.vertices[t[0]];
    Point n = cross(minus(mesh.vertices[t[1]], a), minus(mesh.vertices[t[2]], a));
    const double length = std::sqrt(dot(n, n));
    if (!(length > 0)) continue;  // no plane; its edges belong to other triangles too
    for (double& x : n) x /= length;
    double above = 0.0, below = 0.0;
    for (const Point& p : mesh.vertices) {
      const double h = dot(n, minus(p, a));
      above = std::max(above, h);
      below = std::min(below, h);
    }
    if (above > tolerance && below < -tolerance) return false;
  }
  return true;
}

// ---- decomposition ---------------------------------------------------------------------------

namespace {

// Distance along `direction` (unit) from `origin` to triangle (a, b, c), or a negative number if
// the ray misses it (Moller-Trumbore).
double ray_distance(const Point& origin, const Point& direction, const Point& a, const Point& b,
                    const Point& c) {
  const Point e1 = minus(b, a), e2 = minus(c, a);
  const Point p = cross(direction, e2);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-300) return -1.0;  // parallel
  const Point s = minus(origin, a);
  const double u = dot(s, p) / det;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Point q = cross(s, e1);
  const double v = dot(direction, q) / det;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  return dot(e2, q) / det;
}

}  // namespace

std::vector<std::vector<Point>> decompose(const TriangleMesh& mesh,
                                          const DecompositionParameters& parameters) {
  std::vector<long> cluster_of(mesh.triangles.size());
  std::size_t clusters = 0;
  {
    // HACD keeps a global cancel flag and scales its input in place: one at a time, on copies.
    static std::mutex hacd_mutex;
    const std::lock_guard<std::mutex> lock(hacd_mutex);
    std::vector<HACD::Vec3<HACD::Real>> points;
    points.reserve(mesh.vertices.size());
    for (const Point& p : mesh.vertices) points.emplace_back(p[0], p[1], p[2]);
    std::vector<HACD::Vec3<long>> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(long(t[0]), long(t[1]), long(t[2]));

    HACD::HACD hacd;
    hacd.SetPoints(points.data());
    hacd.SetNPoints(points.size());
    hacd.SetTriangles(triangles.data());
    hacd.SetNTriangles(triangles.size());
    // HACD works on the mesh scaled to a bounding-box diagonal of 2 * scale (its default 1000),
    // and its concavity is a distance in those units.
    const double scale = 1000.0;
    hacd.SetScaleFactor(scale);
    hacd.SetConcavity(parameters.concavity * 2.0 * scale);
    hacd.SetNClusters(1);  // as many as the concavity needs
    hacd.SetNVerticesPerCH(parameters.max_vertices);
    hacd.SetCompacityWeight(0.1);  // HACD's default: prefers round patches to long strips
    hacd.SetVolumeWeight(0.0);
    // The concavity of a patch is measured at its vertices, its triangles' centroids (face points)
    // and the points on the far side of the wall, found by a ray from each triangle inwards
    // (extra distance points): without those the whole outside of a cup is one convex patch.
    // Measured on urdf/meshes/mug.obj: with the face points HACD's patches take 7 % of the cavity
    // into their hulls instead of 23 %.
    hacd.SetAddExtraDistPoints(true);
    hacd.SetAddFacesPoints(true);
    hacd.SetAddNeighboursDistPoints(false);
    if (!hacd.Compute()) throw std::invalid_argument("convex decomposition (HACD) failed");
    clusters = hacd.GetNClusters();
    const long* partition = hacd.GetPartition();
    for (std::size_t t = 0; t < cluster_of.size(); ++t) cluster_of[t] = partition[t];
  }

  // HACD clusters the surface into nearly convex patches and its hulls are of the patches alone,
  // so that a cup's floor, a flat patch, would be a part without thickness. A part here is the
  // patch together with the patch moved into the solid, each triangle against its normal, by the
  // thinnest wall under the patch: the shortest distance from a triangle's centroid along that
  // ray to where it leaves the solid again. (The shortest, because a ray may run far through the
  // solid, along a floor, and the hull of that would span the cavity above it.)
  const double d = diagonal(mesh.vertices);
  std::vector<Point> normal(mesh.triangles.size());
  std::vector<double> depth(clusters, std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Point& a = mesh.vertices[tri[0]];
    const Point& b = mesh.vertices[tri[1]];
    const Point& c = mesh.vertices[tri[2]];
    const Point n = cross(minus(b, a), minus(c, a));
    const double length = std::sqrt(dot(n, n));
    if (!(length > 0) || cluster_of[t] < 0 || std::size_t(cluster_of[t]) >= clusters) continue;
    normal[t] = {n[0] / length, n[1] / length, n[2] / length};
    const Point inwards = {-normal[t][0], -normal[t][1], -normal[t][2]};
    const Point centroid = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                            (a[2] + b[2] + c[2]) / 3};
    for (std::size_t other = 0; other < mesh.triangles.size(); ++other) {
      if (other == t) continue;
      const auto& o = mesh.triangles[other];
      const double distance = ray_distance(centroid, inwards, mesh.vertices[o[0]],
                                           mesh.vertices[o[1]], mesh.vertices[o[2]]);
      double& thinnest = depth[std::size_t(cluster_of[t])];
      if (distance > 1e-9 * d && distance < thinnest) thinnest = distance;
    }
  }
  std::vector<std::vector<Point>> parts(clusters);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (cluster_of[t] < 0 || std::size_t(cluster_of[t]) >= clusters) continue;
    const std::size_t cluster = std::size_t(cluster_of[t]);
    std::vector<Point>& part = parts[cluster];
    const double thickness = std::isfinite(depth[cluster]) ? depth[cluster] : 0.0;
    for (const std::uint32_t v : mesh.triangles[t]) {
      const Point& p = mesh.vertices[v];
      part.push_back(p);
      part.push_back({p[0] - thickness * normal[t][0], p[1] - thickness * normal[t][1],
                      p[2] - thickness * normal[t][2]});
    }
  }
  std::erase_if(parts, [](const std::vector<Point>& part) { return part.empty(); });
  // A degenerate triangle gives HACD a normal of zero length to normalise; refuse rather than
  // build hulls of what that makes.
  for (const auto& part : parts)
    for (const Point& p : part)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw std::invalid_argument("convex decomposition (HACD) gave a point that is not finite");
  return parts;
}

// ---- Bullet shapes ---------------------------------------------------------------------------

namespace {

// The hull of `points` with at most `max_vertices` vertices: the hull's own vertices, or, if
// there are more, those Bullet's HullLibrary picks (greedily the farthest out).
std::vector<Point> capped_hull_vertices(const std::vector<Point>& points, int max_vertices) {
  btConvexHullComputer hull;
  hull.compute(points.front().data(), int(sizeof(Point)), int(points.size()), 0, 0);
  btAlignedObjectArray<btVector3> vertices = hull.vertices;
  if (vertices.size() > max_vertices) {
    HullDesc description;  // the default constructor is the one that sets every field
    description.mFlags = QF_TRIANGLES;
    description.mVcount = unsigned(vertices.size());
    description.mVertices = &vertices[0];
    description.mVertexStride = sizeof(btVector3);
    description.mMaxVertices = unsigned(max_vertices);
    HullLibrary library;
    HullResult reduced;
    const bool done = library.CreateConvexHull(description, reduced) == QE_OK &&
                      int(reduced.mNumOutputVertices) <= max_vertices &&
                      reduced.mNumOutputVertices >= 4;
    if (done) {
      vertices.resize(0);
      for (unsigned i = 0; i < reduced.mNumOutputVertices; ++i)
        vertices.push_back(reduced.m_OutputVertices[int(i)]);
    }
    library.ReleaseResult(reduced);
    if (!done)
      throw std::invalid_argument("could not reduce its hull to " + std::to_string(max_vertices) +
                                  " vertices");
  }
  std::vector<Point> out;
  out.reserve(std::size_t(vertices.size()));
  for (int i = 0; i < vertices.size(); ++i)
    out.push_back({double(vertices[i].x()), double(vertices[i].y()), double(vertices[i].z())});
  return out;
}

struct Plane {
  Point normal;   // unit, outwards
  double offset;  // normal . x <= offset inside
};

// The face planes of the hull of `vertices` (their own hull: every one is a vertex of it).
std::vector<Plane> hull_planes(const std::vector<Point>& vertices) {
  btConvexHullComputer hull;
  hull.compute(vertices.front().data(), int(sizeof(Point)), int(vertices.size()), 0, 0);
  Point centre{};
  for (int i = 0; i < hull.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) centre[std::size_t(k)] += double(hull.vertices[i][k]) / hull.vertices.size();
  std::vector<Plane> planes;
  for (int f = 0; f < hull.faces.size(); ++f) {
    // Newell's normal of the face's polygon, robust for nearly collinear corners.
    Point n{};
    std::vector<Point> corners;
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* edge = first;
    do {
      const btVector3& v = hull.vertices[edge->getTargetVertex()];
      corners.push_back({double(v.x()), double(v.y()), double(v.z())});
      edge = edge->getNextEdgeOfFace();
    } while (edge != first);
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Point& a = corners[i];
      const Point& b = corners[(i + 1) % corners.size()];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const double length = std::sqrt(dot(n, n));
    if (!(length > 0)) continue;
    for (double& x : n) x /= length;
    double offset = -std::numeric_limits<double>::infinity();
    for (const Point& c : corners) offset = std::max(offset, dot(n, c));
    if (dot(n, centre) > offset) {  // pointing inwards: turn round
      for (double& x : n) x = -x;
      offset = -std::numeric_limits<double>::infinity();
      for (const Point& c : corners) offset = std::max(offset, dot(n, c));
    }
    planes.push_back({n, offset});
  }
  return planes;
}

// The corners of the polytope {x : normal . x <= offset for every plane}: every point where three
// planes meet that lies inside the others within `tolerance` (cubic in the planes; a hull of at
// most 64 vertices has at most 124 faces). Corners closer than `merge` are one: where four faces
// nearly met, shrinking splits the corner in two a micrometre apart, and such a sliver face
// makes Bullet's penetration solver (EPA) report a point well inside the hull as outside.
std::vector<Point> polytope_corners(const std::vector<Plane>& planes, double tolerance,
                                    double merge) {
  std::vector<Point> corners;
  const std::size_t n = planes.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point ij = cross(planes[i].normal, planes[j].normal);
      for (std::size_t k = j + 1; k < n; ++k) {
        const double det = dot(planes[k].normal, ij);
        if (std::abs(det) < 1e-9) continue;  // two of them (nearly) parallel
        // Cramer: x = (d_i (n_j x n_k) + d_j (n_k x n_i) + d_k (n_i x n_j)) / det.
        const Point jk = cross(planes[j].normal, planes[k].normal);
        const Point ki = cross(planes[k].normal, planes[i].normal);
        Point x{};
        for (std::size_t c = 0; c < 3; ++c)
          x[c] = (planes[i].offset * jk[c] + planes[j].offset * ki[c] + planes[k].offset * ij[c]) / det;
        bool inside = true;
        for (const Plane& p : planes)
          if (dot(p.normal, x) > p.offset + tolerance) {
            inside = false;
            break;
          }
        if (!inside) continue;
        bool known = false;
        for (const Point& c : corners) {
          const Point d = minus(c, x);
          if (dot(d, d) <= merge * merge) {
            known = true;
            break;
          }
        }
        if (!known) corners.push_back(x);
      }
    }
  return corners;
}

}  // namespace

HullShape make_hull_shape(const std::vector<Point>& points, int max_vertices) {
  std::vector<Point> vertices = capped_hull_vertices(points, max_vertices);
  Point centroid{};
  for (const Point& v : vertices)
    for (std::size_t k = 0; k < 3; ++k) centroid[k] += v[k] / double(vertices.size());
  std::vector<Plane> planes = hull_planes(vertices);
  // A hull that does not hold its frame's origin (a wall segment of a cup whose frame is on the
  // cup's axis) gets a frame of its own at its centroid: Bullet's GJK and EPA start from the
  // shapes' origins. One that holds it (a box mesh centred on its frame) stays as it is, so that
  // it needs no compound around it.
  const bool holds_origin =
      planes.size() >= 4 &&
      std::all_of(planes.begin(), planes.end(), [](const Plane& p) { return p.offset > 0; });
  HullShape result;
  if (!holds_origin) {
    result.centre = centroid;
    for (Point& v : vertices) v = minus(v, centroid);
    for (Plane& p : planes) p.offset -= dot(p.normal, centroid);
    centroid = {0, 0, 0};
  }
  // Bullet's default margin, clamped to a tenth of the hull's inner radius (the distance from its
  // centroid to the nearest face) as btBoxShape clamps it to a tenth of its smallest half extent.
  // The hull is shrunk by the margin, each face moved inwards, so that the margin Bullet adds
  // back puts the surface on the hull's own faces. (btConvexHullComputer can shrink too, but in
  // its integer grid: 4 um off on a 50 mm box.)
  double margin = 0.0;
  if (planes.size() >= 4) {
    double inner = std::numeric_limits<double>::infinity();
    for (const Plane& p : planes) inner = std::min(inner, p.offset - dot(p.normal, centroid));
    margin = std::min(double(CONVEX_DISTANCE_MARGIN), 0.1 * inner);
  }
  if (margin > 0) {
    std::vector<Plane> shrunk = planes;
    for (Plane& p : shrunk) p.offset -= margin;
    const double size = diagonal(vertices);
    std::vector<Point> corners = polytope_corners(shrunk, 1e-10 * size, 1e-5 * size);
    if (corners.size() >= 4) {
      // Where more than three faces met, the shrunk hull can have more corners than the hull.
      vertices = int(corners.size()) > max_vertices ? capped_hull_vertices(corners, max_vertices)
                                                    : std::move(corners);
    } else {
      margin = 0.0;
    }
  }
  result.shape = std::make_unique<btConvexHullShape>();
  btConvexHullShape& shape = *result.shape;
  for (const Point& v : vertices)
    shape.addPoint(btVector3(btScalar(v[0]), btScalar(v[1]), btScalar(v[2])), false);
  // The cached AABB is computed with the margin at that moment and getAabb adds the margin again:
  // computed at zero margin, the AABB is the shrunk hull's plus the margin, the hull's own.
  shape.setMargin(0);
  shape.recalcLocalAabb();
  shape.setMargin(btScalar(margin));
  return result;
}

}  // namespace softfinger::sim::detail
