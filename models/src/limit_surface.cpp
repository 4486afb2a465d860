#include "softfinger/models/limit_surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "boundary_curve.hpp"
#include "elliptic.hpp"
#include "softfinger/models/pressure_profile.hpp"
#include "tanh_sinh.hpp"

namespace softfinger::models {

namespace {

using detail::integrate_tanh_sinh;
constexpr double kPi = std::numbers::pi;

// Beyond this distance of the COR (in units of the patch's larger half-extent) the closed-form
// inner integrals cancel badly (their terms grow as d^2 while m_z falls as 1/d), and the 2-D
// twist-form integrand is analytic across the patch: switch to it there.
constexpr double kFarFieldRadius = 4.0;
// Far field: Gauss-Legendre along x of the rectangle and the trapezoidal rule in angle for the
// disc. With the COR at least kFarFieldRadius half-extents away the nearest singularity of the
// integrand is at Bernstein-ellipse parameter >= 3.8 (rectangle) or Im(phi) >= 1.39 (disc), so
// these fixed rules are exact to ~1e-25 and ~1e-29: the tolerance is met by the adaptive outer
// rule alone.
constexpr int kGaussPoints = 24;
constexpr int kAnglePoints = 48;

struct GaussLegendre {
  std::array<double, kGaussPoints> x{};
  std::array<double, kGaussPoints> w{};
  GaussLegendre() {
    // Newton on P_n from the Chebyshev guess: the textbook construction, to machine precision.
    const int n = kGaussPoints;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double derivative = 0.0;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1.0;
        double p1 = z;
        for (int j = 2; j <= n; ++j) {
          const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        derivative = n * (z * p1 - p0) / (z * z - 1.0);
        const double step = p1 / derivative;
        z -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * derivative * derivative);
    }
  }
};

const GaussLegendre& gauss_legendre() {
  static const GaussLegendre rule;
  return rule;
}

struct AngleTable {
  std::array<double, kAnglePoints> c{};
  std::array<double, kAnglePoints> s{};
  AngleTable() {
    for (int i = 0; i < kAnglePoints; ++i) {
      c[i] = std::cos(2.0 * kPi * i / kAnglePoints);
      s[i] = std::sin(2.0 * kPi * i / kAnglePoints);
    }
  }
};

const AngleTable& angle_table() {
  static const AngleTable table;
  return table;
}

// A node of the outer 1-D rule on [lo, hi]: the coordinate and the exact distances to the ends.
struct OuterNode {
  double s;      // coordinate (y/a for the rectangle, r/a for the disc)
  double edge;   // 1 - |s|, exact next to the patch edge
  double to_cor; // s - s_cor, exact next to the COR's coordinate
};

OuterNode outer_node(double lo, double hi, double s_cor, double s, double from_lo, double to_hi) {
  // Intervals are split at 0, so one that ends at +1 (or starts at -1) lies on that side of 0.
  OuterNode node{s, 1.0 - std::abs(s), s - s_cor};
  if (hi == 1.0) node.edge = to_hi;
  if (lo == -1.0) node.edge = from_lo;
  if (lo == 0.0) node.s = from_lo;
  if (hi == 0.0) node.s = -to_hi;
  if (lo == s_cor) node.to_cor = from_lo;
  if (hi == s_cor) node.to_cor = -to_hi;
  return node;
}

// Split [lo, hi] at the interior points given (those strictly inside only), sorted.
template <std::size_t N>
int split_points(double lo, double hi, std::array<double, N> candidates,
                 std::array<double, N + 2>& out) {
  int count = 0;
  out[count++] = lo;
  std::sort(candidates.begin(), candidates.end());
  for (double c : candidates)
    if (c > lo && c < hi && c != out[count - 1]) out[count++] = c;
  out[count++] = hi;
  return count;
}

// Integrates over [ends[0], ends[count-1]] split at the inner ends, adding into total. The
// longest piece goes first and its magnitude is the error scale for the rest: accuracy is
// relative to the whole integral, not to a sliver next to a COR that sits near a split point.
template <int Dim, class MakeIntegrand, std::size_t N>
void integrate_pieces(const std::array<double, N>& ends, int count, MakeIntegrand&& make,
                      const QuadratureOptions& options, double (&total)[Dim]) {
  std::array<int, N> order{};
  auto length = [&](int piece) { return ends[piece + 1] - ends[piece]; };
  for (int i = 0; i + 1 < count; ++i) {  // insertion sort, longest first: at most 4 pieces
    int j = i;
    for (; j > 0 && length(order[j - 1]) < length(i); --j) order[j] = order[j - 1];
    order[j] = i;
  }
  double floor = 0.0;
  for (int n = 0; n + 1 < count; ++n) {
    const int i = order[n];
    double part[Dim];
    double magnitude;
    integrate_tanh_sinh<Dim>(make(ends[i], ends[i + 1]), ends[i], ends[i + 1], options.tolerance,
                             options.max_level, part, magnitude, floor);
    floor = std::max(floor, magnitude);
    for (int j = 0; j < Dim; ++j) total[j] += part[j];
  }
}

// ---- Rectangle, near field: COR at (cx, cy) turning with omega = +1 ---------------------------
// For fixed y (docs/model.md section 4), with u = x - cx over [-beta - cx, beta - cx],
// b = |y - cy|, S(u) = sqrt(u^2 + b^2):
//   f_x inner = -(y - cy) [asinh(u / b)]
//   f_y inner = [S]                       = -4 beta cx / (S(u1) + S(u2))   (no cancellation)
//   m_z inner = [u S / 2 + b^2 asinh(u / b) / 2] + cx [S] + cy (y - cy) [asinh(u / b)]
Wrench rectangle_near_field(double k, double beta, double coefficient, double cx, double cy,
                            const QuadratureOptions& options) {
  const double u1 = -beta - cx;
  const double u2 = beta - cx;
  auto integrand = [&](double lo, double hi) {
    return [=](double y, double from_lo, double to_hi, double (&out)[3]) {
      const OuterNode node = outer_node(lo, hi, cy, y, from_lo, to_hi);
      const double weight = pressure_shape_near_edge(k, node.s, node.edge);
      const double yc = node.to_cor;
      const double b = std::abs(yc);
      const double s1 = std::hypot(u1, b);
      const double s2 = std::hypot(u2, b);
      const double delta_asinh = b > 0.0 ? std::asinh(u2 / b) - std::asinh(u1 / b) : 0.0;
      const double delta_s = -4.0 * beta * cx / (s1 + s2);
      const double fx = -yc * delta_asinh;
      const double mz = 0.5 * (u2 * s2 - u1 * s1) + 0.5 * b * b * delta_asinh + cx * delta_s +
                        cy * yc * delta_asinh;
      out[0] = weight * fx;
      out[1] = weight * delta_s;
      out[2] = weight * mz;
    };
  };
  double total[3] = {};
  const bool symmetric = cy == 0.0;  // even in y: integrate [0, 1] and double, f_x vanishes
  std::array<double, 5> ends{};
  const int count = symmetric ? split_points<3>(0.0, 1.0, {0.0, 0.0, 0.0}, ends)
                              : split_points<3>(-1.0, 1.0, {0.0, cy, cy}, ends);
  integrate_pieces<3>(ends, count, integrand, options, total);
  const double scale = coefficient / (2.0 * kPi * beta) * (symmetric ? 2.0 : 1.0);
  return {symmetric ? 0.0 : scale * total[0], scale * total[1], scale * total[2]};
}

// ---- Rectangle, far field and translation: the 2-D twist form (Eqs. 7-9) --------------------
Wrench rectangle_far_field(double k, double beta, double coefficient, const Twist& twist,
                           const QuadratureOptions& options) {
  const GaussLegendre& gauss = gauss_legendre();
  // The profile is even in y: the strips at y and -y share one weight, so one integral over
  // [0, 1] takes both (half the profile's evaluations, which cost four transcendental calls for
  // a general k).
  // Over the fixed interval [0, 1] the quadrature visits the same nodes in the same order in
  // every far-field integral, so the profile's values are kept (per thread, per k) by visit.
  thread_local double cached_k = std::numeric_limits<double>::quiet_NaN();
  thread_local std::vector<double> cached_weights;
  if (!(cached_k == k)) {
    cached_k = k;
    cached_weights.clear();
  }
  std::size_t visit = 0;
  auto integrand = [&](double y, double from_lo, double to_hi, double (&out)[3]) {
    const OuterNode node = outer_node(0.0, 1.0, 0.0, y, from_lo, to_hi);
    if (visit == cached_weights.size()) cached_weights.push_back(pressure_shape_near_edge(k, node.s, node.edge));
    const double weight = cached_weights[visit++];
    double fx = 0.0, fy = 0.0, mz = 0.0;
    for (const double strip : {node.s, -node.s}) {
      for (int i = 0; i < kGaussPoints; ++i) {
        const double x = beta * gauss.x[i];
        const double vx = twist.vx - twist.omega * strip;
        const double vy = twist.vy + twist.omega * x;
        // The far field keeps the COR off the patch: |v| is bounded away from 0 and from
        // overflow there, and sqrt is several times cheaper than hypot.
        const double inv_speed = 1.0 / std::sqrt(vx * vx + vy * vy);
        const double w = gauss.w[i] * beta * inv_speed;
        fx += w * vx;
        fy += w * vy;
        mz += w * (x * vy - strip * vx);
      }
    }
    out[0] = weight * fx;
    out[1] = weight * fy;
    out[2] = weight * mz;
  };
  double total[3];
  double magnitude;
  integrate_tanh_sinh<3>(integrand, 0.0, 1.0, options.tolerance, options.max_level, total, magnitude);
  const double scale = coefficient / (2.0 * kPi * beta);
  return {scale * total[0], scale * total[1], scale * total[2]};
}

// ---- Disc, near field: COR at (d, 0), d >= 0, turning with omega = +1 -----------------------
// For fixed r the angular integrals are complete elliptic integrals (docs/model.md section 4):
// with rho^2 = r^2 + d^2 - 2 r d cos(phi), m = 4 r d / (r + d)^2, k' = |r - d| / (r + d),
//   int rho dphi = 4 (r + d) E(m),   int dphi / rho = 4 K(m) / (r + d),
//   int (r cos(phi) - d) / rho dphi = (2 / d) [(r - d) K - (r + d) E]      (f_y)
//   int (r^2 - r d cos(phi)) / rho dphi = 2 [(r - d) K + (r + d) E]         (m_z)
Wrench disc_near_field(double k, double coefficient, double d, const QuadratureOptions& options) {
  auto integrand = [&](double lo, double hi) {
    return [=](double r, double from_lo, double to_hi, double (&out)[2]) {
      const OuterNode node = outer_node(lo, hi, d, r, from_lo, to_hi);
      const double weight = pressure_shape_near_edge(k, node.s, node.edge) * node.s;
      const double radius = node.s;
      if (d == 0.0) {  // pure rotation: f = 0, m_z integrand 2 pi r
        out[0] = 0.0;
        out[1] = weight * 2.0 * kPi * radius;
        return;
      }
      const double r_minus_d = node.to_cor;
      const double r_plus_d = radius + d;
      const double m = 4.0 * radius * d / (r_plus_d * r_plus_d);
      const auto [K, E, K_minus_E] =
          detail::complete_elliptic(m, std::abs(r_minus_d) / r_plus_d);
      // (r - d) K - (r + d) E = r (K - E) - d (K + E): with K - E taken without cancellation
      // the division by d stays accurate as the COR approaches the centre.
      out[0] = weight * (2.0 * radius * K_minus_E / d - 2.0 * (K + E));
      out[1] = weight * 2.0 * (r_minus_d * K + r_plus_d * E);
    };
  };
  double total[2] = {};
  std::array<double, 3> ends{};
  const int count = split_points<1>(0.0, 1.0, {d}, ends);
  integrate_pieces<2>(ends, count, integrand, options, total);
  const double scale = coefficient / kPi;
  return {0.0, scale * total[0], scale * total[1]};
}

// ---- Disc, far field and translation: 2-D twist form in polar coordinates --------------------
Wrench disc_far_field(double k, double coefficient, const Twist& twist,
                      const QuadratureOptions& options) {
  const AngleTable& angles = angle_table();
  auto integrand = [&](double r, double from_lo, double to_hi, double (&out)[3]) {
    const OuterNode node = outer_node(0.0, 1.0, -1.0, r, from_lo, to_hi);
    const double weight = pressure_shape_near_edge(k, node.s, node.edge) * node.s;
    const double radius = node.s;
    double fx = 0.0, fy = 0.0, mz = 0.0;
    for (int i = 0; i < kAnglePoints; ++i) {
      const double x = radius * angles.c[i];
      const double y = radius * angles.s[i];
      const double vx = twist.vx - twist.omega * y;
      const double vy = twist.vy + twist.omega * x;
      const double inv_speed = 1.0 / std::sqrt(vx * vx + vy * vy);  // as in the rectangle's far field
      fx += vx * inv_speed;
      fy += vy * inv_speed;
      mz += (x * vy - y * vx) * inv_speed;
    }
    const double dphi = 2.0 * kPi / kAnglePoints;
    out[0] = weight * dphi * fx;
    out[1] = weight * dphi * fy;
    out[2] = weight * dphi * mz;
  };
  double total[3];
  double magnitude;
  integrate_tanh_sinh<3>(integrand, 0.0, 1.0, options.tolerance, options.max_level, total,
                         magnitude);
  const double scale = coefficient / kPi;
  return {scale * total[0], scale * total[1], scale * total[2]};
}

void require_options(const QuadratureOptions& options) {
  if (!(options.tolerance > 0.0 && options.tolerance <= 1e-3)) {
    std::ostringstream message;
    message << "tolerance: must be in (0, 1e-3] (got " << options.tolerance << ")";
    throw std::invalid_argument(message.str());
  }
  if (options.max_level < 3 || options.max_level > detail::TanhSinhRule::kMaxLevel)
    throw std::invalid_argument("max_level: must be in [3, " +
                                std::to_string(detail::TanhSinhRule::kMaxLevel) + "]");
}

Wrench negated(Wrench w) { return {-w.fx, -w.fy, -w.mz}; }

}  // namespace

LimitSurface::LimitSurface(FingertipShape shape, double k, double beta,
                           QuadratureOptions options)
    : shape_(shape), k_(k), beta_(beta), coefficient_(models::pressure_coefficient(shape, k)),
      options_(options) {}

LimitSurface LimitSurface::rectangle(double k, double beta, QuadratureOptions options) {
  require_shape_factor(k);
  require_aspect_ratio(beta);
  require_options(options);
  return LimitSurface(FingertipShape::hemicylinder, k, beta, options);
}

LimitSurface LimitSurface::disc(double k, QuadratureOptions options) {
  require_shape_factor(k);
  require_options(options);
  return LimitSurface(FingertipShape::hemisphere, k, 1.0, options);
}

LimitSurface LimitSurface::for_shape(FingertipShape shape, double k, double beta,
                                     QuadratureOptions options) {
  return shape == FingertipShape::hemicylinder ? rectangle(k, beta, options) : disc(k, options);
}

Wrench LimitSurface::wrench_at_cor(double cx, double cy) const {
  if (!std::isfinite(cx) || !std::isfinite(cy))
    throw std::invalid_argument("cor: COR coordinates must be finite (use wrench() for a twist)");
  const double extent = std::max(beta_, 1.0);
  const bool near = std::hypot(cx, cy) <= kFarFieldRadius * extent;
  if (shape_ == FingertipShape::hemicylinder) {
    if (near) return rectangle_near_field(k_, beta_, coefficient_, cx, cy, options_);
    return rectangle_far_field(k_, beta_, coefficient_, Twist{cy, -cx, 1.0}, options_);
  }
  if (!near) return disc_far_field(k_, coefficient_, Twist{cy, -cx, 1.0}, options_);
  // The disc is symmetric: solve with the COR on +x, then turn the force back by its angle.
  const double d = std::hypot(cx, cy);
  const Wrench on_axis = disc_near_field(k_, coefficient_, d, options_);
  if (d == 0.0) return on_axis;
  const double c = cx / d;
  const double s = cy / d;
  return {c * on_axis.fx - s * on_axis.fy, s * on_axis.fx + c * on_axis.fy, on_axis.mz};
}

Wrench LimitSurface::wrench(const Twist& twist) const {
  if (!std::isfinite(twist.vx) || !std::isfinite(twist.vy) || !std::isfinite(twist.omega))
    throw std::invalid_argument("twist: components must be finite");
  if (twist.vx == 0.0 && twist.vy == 0.0 && twist.omega == 0.0)
    throw std::invalid_argument("twist: must not be zero (no sliding, no friction direction)");
  const double speed = std::hypot(twist.vx, twist.vy);
  const double extent = std::max(beta_, 1.0);
  // COR c = (-vy, vx) / omega; far when |c| > kFarFieldRadius extents (or no spin at all).
  if (std::abs(twist.omega) * kFarFieldRadius * extent < speed) {
    return shape_ == FingertipShape::hemicylinder
               ? rectangle_far_field(k_, beta_, coefficient_, twist, options_)
               : disc_far_field(k_, coefficient_, twist, options_);
  }
  const Wrench w = wrench_at_cor(-twist.vy / twist.omega, twist.vx / twist.omega);
  return twist.omega > 0.0 ? w : negated(w);
}

using detail::axis_force;
using detail::axis_twist;

CurvePoint LimitSurface::point(CorAxis axis, double d) const {
  if (std::isnan(d)) throw std::invalid_argument("cor: COR distance must not be NaN");
  if (shape_ == FingertipShape::hemisphere) axis = CorAxis::x;
  const Wrench w = wrench(axis_twist(axis, d));
  return {d, axis_force(axis, w), w.mz};
}

Wrench LimitSurface::boundary_along(const Wrench& d, Twist* twist) const {
  const double norm = std::sqrt(d.fx * d.fx + d.fy * d.fy + d.mz * d.mz);
  if (!(norm > 0.0) || !std::isfinite(norm)) throw std::invalid_argument("direction: must be finite and not zero");
  // In coordinates with the moment divided by lambda the ellipse is the unit sphere and its
  // normal is the direction itself: the start. The residual is the wrench's direction off the
  // target, in a basis (e1, e2) of the plane normal to it.
  const double lambda = pitch();
  double target[3] = {d.fx / norm, d.fy / norm, d.mz / lambda / norm};
  const double tn = std::sqrt(target[0] * target[0] + target[1] * target[1] + target[2] * target[2]);
  for (double& c : target) c /= tn;
  double e1[3], e2[3];
  {
    const int smallest = std::abs(target[0]) < std::abs(target[1]) ? (std::abs(target[0]) < std::abs(target[2]) ? 0 : 2)
                                                                   : (std::abs(target[1]) < std::abs(target[2]) ? 1 : 2);
    double axis[3] = {0, 0, 0};
    axis[smallest] = 1.0;
    const double along = axis[0] * target[0] + axis[1] * target[1] + axis[2] * target[2];
    for (int i = 0; i < 3; ++i) e1[i] = axis[i] - along * target[i];
    const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (double& c : e1) c /= n1;
    e2[0] = target[1] * e1[2] - target[2] * e1[1];
    e2[1] = target[2] * e1[0] - target[0] * e1[2];
    e2[2] = target[0] * e1[1] - target[1] * e1[0];
  }
  // The twist in a chart around the target (the ellipse's answer): u = target + a e1 + b e2,
  // regular everywhere (angles would not be at pure spin).
  const auto twist_at = [&](double a, double b) {
    return Twist{target[0] + a * e1[0] + b * e2[0], target[1] + a * e1[1] + b * e2[1],
                 (target[2] + a * e1[2] + b * e2[2]) / lambda};
  };
  const auto residual = [&](const Wrench& w, double r[2]) {
    const double q[3] = {w.fx, w.fy, w.mz / lambda};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    r[0] = (q[0] * e1[0] + q[1] * e1[1] + q[2] * e1[2]) / n;
    r[1] = (q[0] * e2[0] + q[1] * e2[1] + q[2] * e2[2]) / n;
    return q[0] * target[0] + q[1] * target[1] + q[2] * target[2];  // > 0: the right side
  };
  double a = 0.0, b = 0.0;
  Wrench w = wrench(twist_at(a, b));
  double r[2];
  residual(w, r);
  const auto found = [&] {
    if (twist != nullptr) {
      const Twist t = twist_at(a, b);
      const double n = std::sqrt(t.vx * t.vx + t.vy * t.vy + t.omega * lambda * t.omega * lambda);
      *twist = Twist{t.vx / n, t.vy / n, t.omega * lambda / n};
    }
    return w;
  };
  constexpr double h = 1e-6;
  for (int step = 0; step < 60; ++step) {
    if (std::hypot(r[0], r[1]) < 1e-9) return found();
    double ra[2], rb[2];
    residual(wrench(twist_at(a + h, b)), ra);
    residual(wrench(twist_at(a, b + h)), rb);
    const double j00 = (ra[0] - r[0]) / h, j10 = (ra[1] - r[1]) / h;
    const double j01 = (rb[0] - r[0]) / h, j11 = (rb[1] - r[1]) / h;
    const double det = j00 * j11 - j01 * j10;
    if (!(std::abs(det) > 0.0)) break;
    double da = -(j11 * r[0] - j01 * r[1]) / det, db = -(-j10 * r[0] + j00 * r[1]) / det;
    // Damped: at most 0.5 a step in the chart, halved until the residual falls.
    const double largest = std::max(std::abs(da), std::abs(db));
    if (largest > 0.5) {
      da *= 0.5 / largest;
      db *= 0.5 / largest;
    }
    bool improved = false;
    for (int halving = 0; halving < 30 && !improved; ++halving, da *= 0.5, db *= 0.5) {
      const Wrench next = wrench(twist_at(a + da, b + db));
      double rn[2];
      const double side = residual(next, rn);
      if (side > 0.0 && std::hypot(rn[0], rn[1]) < std::hypot(r[0], r[1])) {
        a += da;
        b += db;
        w = next;
        r[0] = rn[0];
        r[1] = rn[1];
        improved = true;
      }
    }
    if (!improved) break;
  }
  if (std::hypot(r[0], r[1]) < 1e-9) return found();
  throw std::runtime_error("boundary_along: no sliding twist found for the direction (" + std::to_string(d.fx) + ", " +
                           std::to_string(d.fy) + ", " + std::to_string(d.mz) + ")");
}

double LimitSurface::pitch() const {
  // COR at the centre (Eq. 20 with the erratum of docs/model.md section 7): only m_z remains,
  //   rectangle: lambda = C_k / (pi beta) int_0^1 w(y) [beta S + y^2 asinh(beta / y)] dy,
  //              S = sqrt(beta^2 + y^2), the closed-form x integral of sqrt(x^2 + y^2);
  //   disc:      lambda = 2 C'_k int_0^1 w(r) r^2 dr.
  double value[1];
  double magnitude;
  if (shape_ == FingertipShape::hemicylinder) {
    const double k = k_;
    const double beta = beta_;
    auto integrand = [k, beta](double y, double from_lo, double to_hi, double (&out)[1]) {
      const double edge = to_hi < 0.25 ? to_hi : 1.0 - y;
      const double s = from_lo;  // the interval starts at 0: y = from_lo exactly
      const double inner = beta * std::hypot(beta, s) + (s > 0.0 ? s * s * std::asinh(beta / s) : 0.0);
      out[0] = pressure_shape_near_edge(k, s, edge) * inner;
    };
    integrate_tanh_sinh<1>(integrand, 0.0, 1.0, options_.tolerance, options_.max_level, value,
                           magnitude);
    return coefficient_ / (kPi * beta_) * value[0];
  }
  const double k = k_;
  auto integrand = [k](double r, double from_lo, double to_hi, double (&out)[1]) {
    const double edge = to_hi < 0.25 ? to_hi : 1.0 - r;
    const double s = from_lo;
    out[0] = pressure_shape_near_edge(k, s, edge) * s * s;
  };
  integrate_tanh_sinh<1>(integrand, 0.0, 1.0, options_.tolerance, options_.max_level, value,
                         magnitude);
  return 2.0 * coefficient_ * value[0];
}

std::vector<CurvePoint> LimitSurface::curve(CorAxis axis, int points) const {
  if (points < 2) throw std::invalid_argument("points: must be at least 2 (got " +
                                              std::to_string(points) + ")");
  if (shape_ == FingertipShape::hemisphere) axis = CorAxis::x;
  const auto wrench_of = [this](const Twist& twist) { return wrench(twist); };
  return detail::boundary_curve(wrench_of, axis, pitch(), points);
}

CurveSummary LimitSurface::summary(CorAxis axis) const {
  if (shape_ == FingertipShape::hemisphere) axis = CorAxis::x;
  // Points are computed a decade tighter than the integrals over them.
  QuadratureOptions inner = options_;
  inner.tolerance = options_.tolerance * 0.1;
  const LimitSurface fine(shape_, k_, beta_, inner);
  const auto wrench_of = [&fine](const Twist& twist) { return fine.wrench(twist); };
  const double edge = (shape_ == FingertipShape::hemicylinder && axis == CorAxis::x) ? beta_ : 1.0;
  return detail::curve_summary(wrench_of, axis, pitch(), edge, options_);
}

double ellipse_moment(double lambda, double ft) {
  return lambda * std::sqrt(std::max(0.0, 1.0 - ft * ft));
}

double rectangle_pitch(double k, double beta, QuadratureOptions options) {
  return LimitSurface::rectangle(k, beta, options).pitch();
}

double disc_pitch(double k, QuadratureOptions options) {
  return LimitSurface::disc(k, options).pitch();
}

double disc_pitch_closed_form(double k) {
  require_shape_factor(k);
  if (std::isinf(k)) return 2.0 / 3.0;
  // lambda = 2 C'_k int_0^1 r^2 (1 - r^k)^(1/k) dr = 2 C'_k B(3/k, 1 + 1/k) / k
  const double beta_function =
      std::exp(std::lgamma(3.0 / k) + std::lgamma(1.0 + 1.0 / k) - std::lgamma(1.0 + 4.0 / k));
  return 2.0 * disc_pressure_coefficient(k) * beta_function / k;
}

}  // namespace softfinger::models
