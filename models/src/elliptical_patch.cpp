#include "softfinger/models/elliptical_patch.hpp"

#include <algorithm>
#include <array>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "boundary_curve.hpp"
#include "softfinger/models/pressure_profile.hpp"
#include "tanh_sinh.hpp"

namespace softfinger::models {

namespace {

using detail::integrate_tanh_sinh;
constexpr double kPi = std::numbers::pi;
// A rho-ellipse has at most four angles where the sliding speed is stationary (a point has at
// most four normals to an ellipse), and it turns fastest next to its minima.
constexpr int kMaxStationary = 4;

// The angles phi in [0, 2 pi) where the sliding speed along the rho-ellipse is stationary, the
// split points of the integral over phi: its integrand turns fastest at the minima (it is
// discontinuous where the speed reaches 0, the COR on the rho-ellipse), and inside the ellipse's
// evolute, which for a thin ellipse reaches far beyond the patch, two minima can lie arbitrarily
// close together, so they are found exactly, not by sampling. With the COR c (omega != 0),
// |v|^2 / omega^2 = (rho cos - c_x)^2 + (e rho sin - c_y)^2, whose derivative vanishes where
//   g(phi) = A sin cos + B sin + C cos = 0,   A = (e^2 - 1) rho, B = c_x, C = -e c_y,
// and with t = tan(phi / 2): -C t^4 + 2 (B - A) t^3 + 2 (A + B) t + C = 0, solved as the
// eigenvalues of its companion matrix and polished by Newton's method on g itself.
int stationary_angles(double A, double B, double C, std::array<double, kMaxStationary + 1>& out) {
  const double coefficients[5] = {C, 2.0 * (A + B), 0.0, 2.0 * (B - A), -C};  // of t^0 .. t^4
  double largest = 0.0;
  for (double c : coefficients) largest = std::max(largest, std::abs(c));
  int count = 0;
  if (largest == 0.0) return count;
  int degree = 4;
  while (degree > 0 && std::abs(coefficients[degree]) <= 1e-14 * largest) --degree;
  if (degree < 4) out[count++] = kPi;  // t = inf: the root the vanishing t^4 term lost
  using Companion = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  if (degree > 0) {
    Companion companion = Companion::Zero(degree, degree);
    for (int i = 1; i < degree; ++i) companion(i, i - 1) = 1.0;
    for (int i = 0; i < degree; ++i) companion(i, degree - 1) = -coefficients[i] / coefficients[degree];
    const Eigen::EigenSolver<Companion> solver(companion, false);
    for (const std::complex<double>& t : solver.eigenvalues()) {
      // A pair of nearly equal real roots may come out complex: its real part is still the place
      // where the speed is flattest, and an extra split point costs only a piece.
      if (std::abs(t.imag()) <= 1e-6 * (1.0 + std::abs(t))) out[count++] = 2.0 * std::atan(t.real());
    }
  }
  auto g = [&](double phi) {
    return A * std::sin(phi) * std::cos(phi) + B * std::sin(phi) + C * std::cos(phi);
  };
  auto dg = [&](double phi) {
    return A * std::cos(2.0 * phi) + B * std::cos(phi) - C * std::sin(phi);
  };
  for (int i = 0; i < count; ++i) {
    for (int iteration = 0; iteration < 4; ++iteration) {
      const double slope = dg(out[i]);
      if (slope == 0.0) break;
      const double next = out[i] - g(out[i]) / slope;
      if (!(std::abs(g(next)) < std::abs(g(out[i])))) break;
      out[i] = next;
    }
    out[i] = std::fmod(out[i], 2.0 * kPi);
    if (out[i] < 0.0) out[i] += 2.0 * kPi;
  }
  std::sort(out.begin(), out.begin() + count);
  return count;
}

// The split points of [0, 2 pi) for the integral over phi (stationary_angles), sorted, at least
// one: without spin the speed is the same everywhere.
int speed_split_points(const Twist& t, double aspect, double rho,
                       std::array<double, kMaxStationary + 1>& out) {
  if (t.omega == 0.0) {
    out[0] = 0.0;
    return 1;
  }
  const double cx = -t.vy / t.omega, cy = t.vx / t.omega;
  const int count = stationary_angles((aspect * aspect - 1.0) * rho, cx, -aspect * cy, out);
  if (count > 0) return count;
  out[0] = 0.0;
  return 1;
}

// The pieces of one turn between consecutive split points, each at most pi long (tanh-sinh
// resolves the ends of a piece, not its middle), longest first: the first piece's magnitude is
// the error scale of the rest, as in the rectangle's and the disc's integrals.
struct Piece {
  double lo, hi;
};

// Insertion sort, longest first: at most ten pieces.
void sort_longest_first(Piece* pieces, int count) {
  for (int i = 1; i < count; ++i) {
    const Piece piece = pieces[i];
    int j = i;
    for (; j > 0 && pieces[j - 1].hi - pieces[j - 1].lo < piece.hi - piece.lo; --j) {
      pieces[j] = pieces[j - 1];
    }
    pieces[j] = piece;
  }
}

int turn_pieces(const std::array<double, kMaxStationary + 1>& splits, int count,
                std::array<Piece, 2 * (kMaxStationary + 1)>& pieces) {
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const double lo = splits[i];
    const double hi = i + 1 < count ? splits[i + 1] : splits[0] + 2.0 * kPi;
    if (!(hi - lo > 1e-14)) continue;  // a repeated split point
    if (hi - lo > kPi) {
      pieces[n++] = {lo, 0.5 * (lo + hi)};
      pieces[n++] = {0.5 * (lo + hi), hi};
    } else {
      pieces[n++] = {lo, hi};
    }
  }
  sort_longest_first(pieces.data(), n);
  return n;
}

// int_0^{2 pi} (v_x, v_y, x v_y - y v_x) / |v| dphi over the rho-ellipse (units of a).
void integrate_turn(const Twist& t, double aspect, double rho, const QuadratureOptions& options,
                    double (&total)[3]) {
  std::array<double, kMaxStationary + 1> splits{};
  const int split_count = speed_split_points(t, aspect, rho, splits);
  std::array<Piece, 2 * (kMaxStationary + 1)> pieces{};
  const int piece_count = turn_pieces(splits, split_count, pieces);
  auto integrand = [&](double phi, double, double, double (&out)[3]) {
    const double x = rho * std::cos(phi), y = aspect * rho * std::sin(phi);
    const double vx = t.vx - t.omega * y, vy = t.vy + t.omega * x;
    const double speed = std::hypot(vx, vy);
    if (speed == 0.0) {  // a node on the COR itself: a set of measure zero
      out[0] = out[1] = out[2] = 0.0;
      return;
    }
    out[0] = vx / speed;
    out[1] = vy / speed;
    out[2] = (x * vy - y * vx) / speed;
  };
  total[0] = total[1] = total[2] = 0.0;
  double floor = 0.0;
  for (int i = 0; i < piece_count; ++i) {
    double part[3];
    double magnitude;
    integrate_tanh_sinh<3>(integrand, pieces[i].lo, pieces[i].hi, options.tolerance,
                           options.max_level, part, magnitude, floor);
    floor = std::max(floor, magnitude);
    for (int j = 0; j < 3; ++j) total[j] += part[j];
  }
}

// The pieces of [0, 1] for the integral over rho, longest first. It is split where the
// integral over phi is not smooth in rho: at the rho-ellipse through the COR, and at the one
// that touches the line x = c_x through it. Across that line the points of a thin ellipse move in
// opposite directions (v_y changes sign with x - c_x while v_x ~ e is small), so the integrand
// has a near-step along the whole line, and the phi integral a near-kink where its rho-ellipse
// stops crossing the line.
int radial_pieces(const Twist& t, double aspect, std::array<Piece, 3>& pieces) {
  std::array<double, 4> ends{0.0, 1.0, 1.0, 1.0};
  int count = 1;
  if (t.omega != 0.0) {
    const double cx = -t.vy / t.omega, cy = t.vx / t.omega;
    for (double rho : {std::hypot(cx, cy / aspect), std::abs(cx)}) {
      if (rho > 0.0 && rho < 1.0) ends[count++] = rho;
    }
  }
  ends[count] = 1.0;
  std::sort(ends.begin(), ends.begin() + count + 1);
  int n = 0;
  for (int i = 0; i < count; ++i) {
    if (ends[i + 1] - ends[i] > 1e-14) pieces[n++] = {ends[i], ends[i + 1]};
  }
  sort_longest_first(pieces.data(), n);
  return n;
}

}  // namespace

void require_ellipse_aspect(double aspect, std::string_view what) {
  if (!(aspect > 0.0 && aspect <= 1.0)) {
    std::ostringstream message;
    message << what << ": aspect ratio b/a of the ellipse must be in (0, 1] (got " << aspect << ")";
    throw std::invalid_argument(message.str());
  }
}

double ellipse_pressure_coefficient(double k) { return disc_pressure_coefficient(k); }

EllipticalPressure::EllipticalPressure(double shape_factor, double aspect_ratio)
    : k(shape_factor), aspect(aspect_ratio), coefficient(ellipse_pressure_coefficient(shape_factor)) {
  require_ellipse_aspect(aspect_ratio);
}

double EllipticalPressure::at(double normal_force, double semi_major, double x, double y) const {
  require_non_negative(normal_force, "force");
  require_positive(semi_major, "semi-major axis");
  const double semi_minor = aspect * semi_major;
  return coefficient * normal_force / (kPi * semi_major * semi_minor) *
         pressure_shape(k, std::hypot(x / semi_major, y / semi_minor));
}

EllipticalLimitSurface::EllipticalLimitSurface(double k, double aspect, QuadratureOptions options)
    : k_(k), aspect_(aspect), options_(options) {
  // The disc checks k and the options with the messages every patch gives.
  coefficient_ = LimitSurface::disc(k, options).pressure_coefficient();
  require_ellipse_aspect(aspect);
}

Wrench EllipticalLimitSurface::wrench(const Twist& twist) const {
  if (!std::isfinite(twist.vx) || !std::isfinite(twist.vy) || !std::isfinite(twist.omega))
    throw std::invalid_argument("twist: components must be finite");
  if (twist.vx == 0.0 && twist.vy == 0.0 && twist.omega == 0.0)
    throw std::invalid_argument("twist: must not be zero (no sliding, no friction direction)");
  // docs/model.md section 4 over the ellipse, x = rho cos(phi), y = (b/a) rho sin(phi):
  //   wrench = C_k / pi int_0^1 w(rho) rho int_0^{2 pi} (v_x, v_y, x v_y - y v_x) / |v| dphi drho
  const double k = k_, aspect = aspect_;
  auto integrand = [&](double lo, double hi) {
    return [=, this](double rho, double from_lo, double to_hi, double (&out)[3]) {
      const double edge = hi == 1.0 ? to_hi : 1.0 - rho;  // exact next to the patch edge
      const double r = lo == 0.0 ? from_lo : rho;          // exact next to the centre
      double turn[3];
      integrate_turn(twist, aspect, r, options_, turn);
      const double weight = pressure_shape_near_edge(k, r, edge) * r;
      for (int j = 0; j < 3; ++j) out[j] = weight * turn[j];
    };
  };
  std::array<Piece, 3> pieces{};
  const int count = radial_pieces(twist, aspect, pieces);
  double total[3] = {};
  double floor = 0.0;
  for (int i = 0; i < count; ++i) {
    double part[3];
    double magnitude;
    integrate_tanh_sinh<3>(integrand(pieces[i].lo, pieces[i].hi), pieces[i].lo, pieces[i].hi,
                           options_.tolerance, options_.max_level, part, magnitude, floor);
    floor = std::max(floor, magnitude);
    for (int j = 0; j < 3; ++j) total[j] += part[j];
  }
  const double scale = coefficient_ / kPi;
  return {scale * total[0], scale * total[1], scale * total[2]};
}

Wrench EllipticalLimitSurface::wrench_at_cor(double cx, double cy) const {
  if (!std::isfinite(cx) || !std::isfinite(cy))
    throw std::invalid_argument("cor: COR coordinates must be finite (use wrench() for a twist)");
  return wrench(Twist{cy, -cx, 1.0});
}

CurvePoint EllipticalLimitSurface::point(CorAxis axis, double d) const {
  if (std::isnan(d)) throw std::invalid_argument("cor: COR distance must not be NaN");
  const Wrench w = wrench(detail::axis_twist(axis, d));
  return {d, detail::axis_force(axis, w), w.mz};
}

double EllipticalLimitSurface::pitch() const {
  // Mean of |q| / rho = sqrt(cos^2 + e^2 sin^2) over a turn: four times the quarter [0, pi/2],
  // whose ends (the ends of the axes) are where the integrand is least smooth for a thin ellipse.
  const double aspect = aspect_;
  auto integrand = [aspect](double phi, double, double, double (&out)[1]) {
    out[0] = std::hypot(std::cos(phi), aspect * std::sin(phi));
  };
  double quarter[1];
  double magnitude;
  integrate_tanh_sinh<1>(integrand, 0.0, 0.5 * kPi, options_.tolerance, options_.max_level,
                         quarter, magnitude);
  const double mean = quarter[0] / (0.5 * kPi);
  return disc_pitch(k_, options_) * mean;
}

std::vector<CurvePoint> EllipticalLimitSurface::curve(CorAxis axis, int points) const {
  if (points < 2) throw std::invalid_argument("points: must be at least 2 (got " +
                                              std::to_string(points) + ")");
  const auto wrench_of = [this](const Twist& twist) { return wrench(twist); };
  return detail::boundary_curve(wrench_of, axis, pitch(), points);
}

CurveSummary EllipticalLimitSurface::summary(CorAxis axis) const {
  // Points are computed a decade tighter than the integrals over them.
  QuadratureOptions inner = options_;
  inner.tolerance = options_.tolerance * 0.1;
  const EllipticalLimitSurface fine(k_, aspect_, inner);
  const auto wrench_of = [&fine](const Twist& twist) { return fine.wrench(twist); };
  const double edge = axis == CorAxis::x ? 1.0 : aspect_;
  return detail::curve_summary(wrench_of, axis, pitch(), edge, options_);
}

double ellipse_pitch(double k, double aspect, QuadratureOptions options) {
  return EllipticalLimitSurface(k, aspect, options).pitch();
}

}  // namespace softfinger::models
