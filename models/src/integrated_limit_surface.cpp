#include "softfinger/models/integrated_limit_surface.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <limits>
#include <utility>

#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {
namespace {

constexpr double kQuarter = 0.5 * std::numbers::pi;

// Cubic Lagrange weights on the nodes -1, 0, 1, 2 at t, and their derivatives in t.
void lagrange(double t, double w[4], double d[4] = nullptr) {
  w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0;
  w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0;
  w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0;
  w[3] = (t + 1.0) * t * (t - 1.0) / 6.0;
  if (d == nullptr) return;
  d[0] = -(3.0 * t * t - 6.0 * t + 2.0) / 6.0;
  d[1] = (3.0 * t * t - 4.0 * t - 1.0) / 2.0;
  d[2] = -(3.0 * t * t - 2.0 * t - 2.0) / 2.0;
  d[3] = (3.0 * t * t - 1.0) / 6.0;
}

// The cell of a uniform grid of n nodes with spacing h that holds x in [0, (n-1) h], and the
// position t in it.
int cell(double x, double h, int n, double& t) {
  const double s = x / h;
  const int c = std::clamp(static_cast<int>(std::floor(s)), 0, n - 2);
  t = s - c;
  return c;
}

// Octant angles of a direction with non-negative components: azimuth of (x, y), elevation of z.
void octant_angles(const Eigen::Vector3d& a, double& azimuth, double& elevation) {
  azimuth = std::atan2(a.y(), a.x());
  elevation = std::atan2(a.z(), std::hypot(a.x(), a.y()));
}

// The table's elevation nodes are uniform in s in [0, 1] with elevation = pi/2 s (a + (1 - a) s):
// a times the uniform spacing at the equator, where the surface of a long patch bends sharply
// (the translations across its axis), 2 - a at the pole, where it is round.
constexpr double kEquatorSpacing = 0.4;  // a
// The largest distance (in units of the ellipse's radius) by which the integrated twists' tangent
// planes may meet outside the surface before another twist is integrated between them.
constexpr double kEnvelopeError = 8e-4;
// The disc's tangent planes, turned about its normal, at this many azimuths over [0, pi/2].
constexpr int kDiscAzimuths = 65;
double elevation_at(double s) { return kQuarter * s * (kEquatorSpacing + (1.0 - kEquatorSpacing) * s); }
// s for an elevation in [0, pi/2], and d(elevation)/ds there.
double elevation_parameter(double elevation, double& slope) {
  const double a = kEquatorSpacing, e = elevation / kQuarter;
  const double s = (-a + std::sqrt(a * a + 4.0 * (1.0 - a) * e)) / (2.0 * (1.0 - a));
  slope = kQuarter * (a + 2.0 * (1.0 - a) * s);
  return s;
}

// Gradients of a direction's octant azimuth and elevation with respect to the vector a
// (components >= 0, not on the pole).
void angle_gradients(const Eigen::Vector3d& a, Eigen::Vector3d& azimuth, Eigen::Vector3d& elevation) {
  const double rxy2 = a.x() * a.x() + a.y() * a.y(), rxy = std::sqrt(rxy2), r2 = a.squaredNorm();
  azimuth = {-a.y() / rxy2, a.x() / rxy2, 0.0};
  elevation = {-a.z() * a.x() / (rxy * r2), -a.z() * a.y() / (rxy * r2), rxy / r2};
}

Eigen::Vector3d direction(double azimuth, double elevation) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

}  // namespace

IntegratedLimitSurface::IntegratedLimitSurface(FingertipShape shape, double k, Grid grid)
    : shape_(shape), k_(k), grid_(grid) {
  require_shape_factor(k, "k");
  if (grid.twist_azimuths < 2 || grid.twist_elevations < 2 || grid.azimuths < 4 || grid.elevations < 4 ||
      grid.betas_per_decade < 2)
    throw std::invalid_argument(
        "grid: at least 2 twist azimuths and elevations, 4 table azimuths and elevations, 2 betas per decade");
  const bool rectangle = shape == FingertipShape::hemicylinder;
  int betas = 1;
  if (rectangle) {
    log_beta0_ = std::log(kBetaMin);
    const double decades = std::log10(kBetaMax / kBetaMin);
    betas = static_cast<int>(std::lround(decades * grid.betas_per_decade)) + 1;
    log_beta_step_ = (std::log(kBetaMax) - log_beta0_) / (betas - 1);
  }
  slices_.resize(betas);
  // The slices are independent: built on up to as many threads as the machine has cores.
  const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, betas);
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (int b = next++; b < betas; b = next++) {
      try {
        slices_[b] = build_slice(rectangle ? std::exp(log_beta0_ + b * log_beta_step_) : 1.0);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

IntegratedLimitSurface::Slice IntegratedLimitSurface::build_slice(double beta) const {
  const bool rectangle = shape_ == FingertipShape::hemicylinder;
  QuadratureOptions options;
  options.tolerance = grid_.tolerance;
  const int ta = grid_.twist_azimuths, te = grid_.twist_elevations;
  const int na = grid_.azimuths, ne = grid_.elevations;
  const LimitSurface surface = LimitSurface::for_shape(shape_, k_, beta, options);
  const double lambda = surface.pitch();
  // The tangent planes of the integrated surface at a grid of sliding twists in the octant. The
  // pole (pure spin) is one twist; the disc is symmetric about its normal, so one azimuth per
  // elevation is integrated and turned.
  std::vector<Eigen::Vector3d> normals;  // u, unit
  std::vector<double> supports;          // D(u)
  Slice slice;
  slice.points.resize(te * ta);
  for (int i = 0; i < te; ++i) {
    const double elevation = kQuarter * i / (te - 1);
    Eigen::Vector3d q0 = Eigen::Vector3d::Zero();
    for (int j = 0; j < (i == te - 1 ? 1 : ta); ++j) {
      const double azimuth = kQuarter * j / (ta - 1);
      const Eigen::Vector3d u = direction(azimuth, elevation);
      Eigen::Vector3d q;
      if (rectangle || j == 0) {
        const Wrench w = surface.wrench(Twist{u.x(), u.y(), u.z() / lambda});
        q = {w.fx, w.fy, w.mz / lambda};
        q0 = q;
      } else {
        q = {q0.x() * std::cos(azimuth), q0.x() * std::sin(azimuth), q0.z()};
      }
      normals.push_back(u);
      supports.push_back(u.dot(q));
      slice.points[i * ta + j] = q;
    }
    if (i == te - 1)
      for (int j = 1; j < ta; ++j) slice.points[i * ta + j] = slice.points[i * ta];
  }
  // Where the surface is flat, a small change of the twist moves the point far, and two planes
  // meet well outside the surface: by about c d / 8 for tangent points a chord c apart with
  // normals d radians apart (the sagitta of the arc). Each grid edge is halved with one more
  // integrated twist until that is below kEnvelopeError (at most 4 times).
  // The disc integrates one column of twists only: it affords a tighter envelope.
  const double envelope_error = rectangle ? kEnvelopeError : kEnvelopeError / 8.0;
  const auto wrench_of = [&](const Eigen::Vector3d& u) {
    const Wrench w = surface.wrench(Twist{u.x(), u.y(), u.z() / lambda});
    return Eigen::Vector3d(w.fx, w.fy, w.mz / lambda);
  };
  const auto refine = [&](auto&& self, const Eigen::Vector3d& ua, const Eigen::Vector3d& qa, const Eigen::Vector3d& ub,
                          const Eigen::Vector3d& qb, int depth) -> void {
    const double angle = std::acos(std::clamp(ua.dot(ub), -1.0, 1.0));
    if (depth >= 4 || (qa - qb).norm() * angle / 8.0 <= envelope_error) return;
    const Eigen::Vector3d um = (ua + ub).normalized();
    const Eigen::Vector3d qm = wrench_of(um);
    normals.push_back(um);
    supports.push_back(um.dot(qm));
    self(self, ua, qa, um, qm, depth + 1);
    self(self, um, qm, ub, qb, depth + 1);
  };
  const auto grid_twist = [&](int i, int j) { return direction(kQuarter * j / (ta - 1), kQuarter * i / (te - 1)); };
  for (int i = 0; i + 1 < te; ++i) {
    for (int j = 0; j < ta; ++j) {
      if (!rectangle && j > 0) break;  // the disc: along the elevation, then turned below
      refine(refine, grid_twist(i, j), slice.points[i * ta + j], grid_twist(i + 1, j), slice.points[(i + 1) * ta + j], 0);
      if (rectangle && j + 1 < ta)
        refine(refine, grid_twist(i, j), slice.points[i * ta + j], grid_twist(i, j + 1), slice.points[i * ta + j + 1], 0);
    }
  }
  if (!rectangle) {
    // The disc's planes turned about its normal, densely: turning costs no integration.
    const std::size_t column = normals.size();
    for (int j = 1; j < kDiscAzimuths; ++j) {
      const double turn = kQuarter * j / (kDiscAzimuths - 1);
      for (std::size_t n = 0; n < column; ++n) {
        const Eigen::Vector3d& u = normals[n];
        if (std::abs(u.y()) > 0.0 || u.x() < 0.0) continue;  // only the integrated column (azimuth 0)
        normals.push_back({u.x() * std::cos(turn), u.x() * std::sin(turn), u.z()});
        supports.push_back(supports[n]);
      }
    }
  }
  // r(omega) = min over the planes facing omega of D(u) / (u . omega).
  std::vector<double>& radii = slice.radii;
  radii.assign(ne * na, 0.0);
  for (int i = 0; i < ne; ++i) {
    for (int j = 0; j < na; ++j) {
      const Eigen::Vector3d omega = direction(kQuarter * j / (na - 1), elevation_at(double(i) / (ne - 1)));
      double r = std::numeric_limits<double>::infinity();
      for (std::size_t n = 0; n < normals.size(); ++n) {
        const double facing = normals[n].dot(omega);
        if (facing > 1e-12) r = std::min(r, supports[n] / facing);
      }
      radii[i * na + j] = r;
    }
  }
  return slice;
}

const IntegratedLimitSurface& IntegratedLimitSurface::shared(FingertipShape shape, double k) {
  static std::mutex mutex;
  static std::map<std::pair<int, double>, std::unique_ptr<IntegratedLimitSurface>> surfaces;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::pair<int, double> key{static_cast<int>(shape), k};
  auto it = surfaces.find(key);
  if (it == surfaces.end()) it = surfaces.emplace(key, std::make_unique<IntegratedLimitSurface>(shape, k)).first;
  return *it->second;
}

// P at twist angles from the 4 x 4 integrated twists around them (a uniform grid in azimuth and
// elevation); twists beyond the octant's faces and the pole are mirrored (each P_i changes sign
// with u_i; past the pole u_x and u_y both flip).
// The 4 x 4 twist nodes around the angles are folded into the octant once and blended over the
// (up to four) beta slices node by node, as octant_radius does: one set of angle weights for all
// slices.
Eigen::Vector3d IntegratedLimitSurface::blended_point(int first_slice, const double slice_weights[4],
                                                      double azimuth, double elevation, Eigen::Vector3d* d_azimuth,
                                                      Eigen::Vector3d* d_elevation) const {
  const int na = grid_.twist_azimuths, ne = grid_.twist_elevations;
  const double ha = kQuarter / (na - 1), he = kQuarter / (ne - 1);
  double ta, te, wa[4], we[4], da[4], de[4];
  const int ca = cell(azimuth, ha, na, ta), ce = cell(elevation, he, ne, te);
  lagrange(ta, wa, da);
  lagrange(te, we, de);
  Eigen::Vector3d value = Eigen::Vector3d::Zero(), by_azimuth = value, by_elevation = value;
  for (int e = 0; e < 4; ++e) {
    for (int a = 0; a < 4; ++a) {
      int i = ce - 1 + e, j = ca - 1 + a;
      Eigen::Vector3d sign(1.0, 1.0, 1.0);
      if (i < 0) {
        i = -i;
        sign.z() = -1.0;
      }
      if (i > ne - 1) {
        i = 2 * (ne - 1) - i;
        sign.x() = -sign.x();
        sign.y() = -sign.y();
      }
      if (j < 0) {
        j = -j;
        sign.y() = -sign.y();
      }
      if (j > na - 1) {
        j = 2 * (na - 1) - j;
        sign.x() = -sign.x();
      }
      Eigen::Vector3d node = Eigen::Vector3d::Zero();
      for (int b = 0; b < 4; ++b)
        if (slice_weights[b] != 0.0) node += slice_weights[b] * slices_[first_slice + b].points[i * na + j];
      node = sign.cwiseProduct(node);
      value += wa[a] * we[e] * node;
      by_azimuth += da[a] * we[e] * node;
      by_elevation += wa[a] * de[e] * node;
    }
  }
  if (d_azimuth) *d_azimuth = by_azimuth / ha;
  if (d_elevation) *d_elevation = by_elevation / he;
  return value;
}

Eigen::Vector3d IntegratedLimitSurface::point(const Eigen::Vector3d& twist, double log_beta,
                                              Eigen::Matrix3d* jacobian) const {
  Eigen::Vector3d a = twist.cwiseAbs();
  const double length = a.norm();
  if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("twist: must be finite and not zero");
  // At the pole the azimuth is arbitrary; a horizontal part of 1e-9 picks one (P is flat there).
  if (std::hypot(a.x(), a.y()) < 1e-9 * length) a.x() = a.y() = 1e-9 * length;
  double azimuth, elevation;
  octant_angles(a, azimuth, elevation);
  double w[4];
  const int first = beta_stencil(log_beta, w);
  Eigen::Vector3d by_azimuth, by_elevation;
  const Eigen::Vector3d value = blended_point(first, w, azimuth, elevation, &by_azimuth, &by_elevation);
  Eigen::Vector3d sign;
  for (int i = 0; i < 3; ++i) sign(i) = twist(i) < 0.0 ? -1.0 : 1.0;
  if (jacobian != nullptr) {
    // dP/du = dP/d(azimuth) grad(azimuth)^T + dP/d(elevation) grad(elevation)^T in the octant,
    // conjugated by the signs (u_octant = S u, P = S P_octant).
    Eigen::Vector3d grad_azimuth, grad_elevation;
    angle_gradients(a, grad_azimuth, grad_elevation);
    const Eigen::Matrix3d J = by_azimuth * grad_azimuth.transpose() + by_elevation * grad_elevation.transpose();
    *jacobian = sign.asDiagonal() * J * sign.asDiagonal();
  }
  return sign.cwiseProduct(value);
}

int IntegratedLimitSurface::beta_stencil(double log_beta, double weights[4]) const {
  const int n = static_cast<int>(slices_.size());
  if (n == 1) {
    weights[0] = 1.0;
    weights[1] = weights[2] = weights[3] = 0.0;
    return 0;
  }
  const double x = std::clamp((log_beta - log_beta0_) / log_beta_step_, 0.0, double(n - 1));
  const int c = std::clamp(static_cast<int>(std::floor(x)), 1, n - 3);
  lagrange(x - c, weights);
  return c - 1;
}

// The 4 x 4 radial nodes around the angles are folded into the octant once and blended over the
// (up to four) beta slices node by node: one set of weights for all slices.
double IntegratedLimitSurface::octant_radius(const Eigen::Vector3d& a, double log_beta, double* d_azimuth,
                                             double* d_elevation) const {
  double azimuth, elevation;
  octant_angles(a, azimuth, elevation);
  const int na = grid_.azimuths, ne = grid_.elevations;
  const double ha = kQuarter / (na - 1), hs = 1.0 / (ne - 1);
  double slope = 1.0;
  const double s = elevation_parameter(elevation, slope);
  double ta, te, wa[4], we[4], da[4], de[4];
  const int ca = cell(azimuth, ha, na, ta), ce = cell(s, hs, ne, te);
  const bool slopes = d_azimuth != nullptr || d_elevation != nullptr;
  lagrange(ta, wa, slopes ? da : nullptr);
  lagrange(te, we, slopes ? de : nullptr);
  double wb[4];
  const int first = beta_stencil(log_beta, wb);
  int used = 0;
  const double* slice[4];
  double weight[4];
  for (int b = 0; b < 4; ++b)
    if (wb[b] != 0.0) slice[used] = slices_[first + b].radii.data(), weight[used++] = wb[b];
  double value = 0.0, by_azimuth = 0.0, by_elevation = 0.0;
  for (int e = 0; e < 4; ++e) {
    int i = ce - 1 + e;
    if (i < 0) i = -i;
    if (i > ne - 1) i = 2 * (ne - 1) - i;
    for (int k = 0; k < 4; ++k) {
      int j = ca - 1 + k;
      if (j < 0) j = -j;
      if (j > na - 1) j = 2 * (na - 1) - j;
      double node = 0.0;
      for (int b = 0; b < used; ++b) node += weight[b] * slice[b][i * na + j];
      value += wa[k] * we[e] * node;
      if (slopes) {
        by_azimuth += da[k] * we[e] * node;
        by_elevation += wa[k] * de[e] * node;
      }
    }
  }
  if (d_azimuth) *d_azimuth = by_azimuth / ha;
  if (d_elevation) *d_elevation = by_elevation / (hs * slope);
  return value;
}

double IntegratedLimitSurface::radius(const Eigen::Vector3d& q, double log_beta) const {
  const double length = q.norm();
  if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("direction: must be finite and not zero");
  return octant_radius(q.cwiseAbs(), log_beta, nullptr, nullptr);
}

double IntegratedLimitSurface::level(const Eigen::Vector3d& q, double log_beta, Eigen::Vector3d* gradient) const {
  const double length = q.norm();
  if (!std::isfinite(length)) throw std::invalid_argument("q: must be finite");
  if (length == 0.0) {
    if (gradient) gradient->setZero();
    return 0.0;
  }
  Eigen::Vector3d a = q.cwiseAbs();
  // At the pole the azimuth is arbitrary; a horizontal part of 1e-9 picks one (r is flat there).
  if (std::hypot(a.x(), a.y()) < 1e-9 * length) a.x() = a.y() = 1e-9 * length;
  double r_azimuth = 0.0, r_elevation = 0.0;
  const double r = octant_radius(a, log_beta, &r_azimuth, &r_elevation);
  const double g = length / r;
  if (gradient != nullptr) {
    // g = |q| / r(azimuth, elevation): grad g = q / (|q| r) - g / r (r_az grad az + r_el grad el),
    // in the octant; each component then takes the sign of q's.
    Eigen::Vector3d grad_azimuth, grad_elevation;
    angle_gradients(a, grad_azimuth, grad_elevation);
    Eigen::Vector3d grad = a / (a.norm() * r) - (g / r) * (r_azimuth * grad_azimuth + r_elevation * grad_elevation);
    for (int i = 0; i < 3; ++i)
      if (q(i) < 0.0) grad(i) = -grad(i);
    *gradient = grad;
  }
  return g;
}

}  // namespace softfinger::models
