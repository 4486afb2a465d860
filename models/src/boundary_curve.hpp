#pragma once
// The boundary curve of a limit surface along a COR axis and its summary against the ellipse
// (docs/model.md section 5), private to models/. Written once for every patch shape: all they
// need is the patch's wrench of a twist, its pitch lambda and where the COR crosses its edge.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "softfinger/models/limit_surface.hpp"
#include "tanh_sinh.hpp"

namespace softfinger::models::detail {

// The twist whose COR is at distance d along the axis, turning with omega >= 0; d = inf is pure
// translation. x axis: COR (d, 0), centre moving along -y; y axis: COR (0, d), centre along +x.
inline Twist axis_twist(CorAxis axis, double d) {
  if (std::isinf(d)) {
    const double sign = d > 0 ? 1.0 : -1.0;
    return axis == CorAxis::x ? Twist{0.0, -sign, 0.0} : Twist{sign, 0.0, 0.0};
  }
  return axis == CorAxis::x ? Twist{0.0, -d, 1.0} : Twist{d, 0.0, 1.0};
}

// The tangential force of the curve (positive for the twists of axis_twist).
inline double axis_force(CorAxis axis, const Wrench& w) { return axis == CorAxis::x ? -w.fy : w.fx; }

// A point of the curve for twist direction theta in the ellipse-normalised plane
// (f_t / (mu N), m_z / m_z,max): the twist (v, lambda omega) = (cos theta, sin theta), so that
// the COR is at d = lambda cot(theta). theta = pi/2: pure rotation; theta = 0: translation.
template <class WrenchOf>
CurvePoint point_at_angle(const WrenchOf& wrench_of, CorAxis axis, double lambda, double theta) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double speed = lambda * c;
  const Twist twist = axis == CorAxis::x ? Twist{0.0, -speed, s} : Twist{speed, 0.0, s};
  const Wrench w = wrench_of(twist);
  const double d = s > 0.0 ? speed / s : std::numeric_limits<double>::infinity();
  return {d, axis_force(axis, w), w.mz};
}

// n >= 2 points from pure rotation to pure translation, evenly spaced in theta.
template <class WrenchOf>
std::vector<CurvePoint> boundary_curve(const WrenchOf& wrench_of, CorAxis axis, double lambda,
                                       int points) {
  std::vector<CurvePoint> curve;
  curve.reserve(points);
  curve.push_back({0.0, 0.0, lambda});  // the COR at the centre, by definition of lambda
  for (int i = 1; i + 1 < points; ++i) {
    const double theta = 0.5 * std::numbers::pi * (1.0 - static_cast<double>(i) / (points - 1));
    curve.push_back(point_at_angle(wrench_of, axis, lambda, theta));
  }
  const Wrench end = wrench_of(axis_twist(axis, std::numeric_limits<double>::infinity()));
  curve.push_back({std::numeric_limits<double>::infinity(), axis_force(axis, end), end.mz});
  return curve;
}

// Area from the support function h(theta) = p . n and h' = p . t (p the point whose normal
// is n = (cos, sin) in the normalised plane): A = lambda / 2 int_0^{pi/2} (h^2 - h'^2) dtheta,
// exact for a convex curve whose end points (1, 0) and (0, 1) have h' = 0. No derivative of
// the curve is needed. The curve is not smooth where the COR crosses the patch edge, at
// distance `edge` along the axis: split there.
template <class WrenchOf>
double area_under_curve(const WrenchOf& wrench_of, CorAxis axis, double lambda, double edge,
                        const QuadratureOptions& options) {
  auto integrand = [&](double theta, double, double, double (&out)[1]) {
    const CurvePoint p = point_at_angle(wrench_of, axis, lambda, theta);
    const double mz = p.mz / lambda;
    const double h = p.ft * std::cos(theta) + mz * std::sin(theta);
    const double h_prime = -p.ft * std::sin(theta) + mz * std::cos(theta);
    out[0] = h * h - h_prime * h_prime;
  };
  const double theta_edge = std::atan2(lambda, edge);
  double area = 0.0;
  for (auto [lo, hi] : {std::pair{0.0, theta_edge}, std::pair{theta_edge, 0.5 * std::numbers::pi}}) {
    double part[1];
    double magnitude;
    integrate_tanh_sinh<1>(integrand, lo, hi, options.tolerance, options.max_level, part,
                           magnitude);
    area += part[0];
  }
  return 0.5 * lambda * area;
}

struct RadialGap {
  double gap;    // |p| - 1 in the normalised plane where its magnitude is largest
  double theta;  // the twist direction there
};

// Largest radial gap |p| - 1 in the normalised plane: sample, then golden-section search on
// the sample's neighbours.
template <class WrenchOf>
RadialGap largest_radial_gap(const WrenchOf& wrench_of, CorAxis axis, double lambda) {
  constexpr double kPi = std::numbers::pi;
  auto gap = [&](double theta) {
    const CurvePoint p = point_at_angle(wrench_of, axis, lambda, theta);
    return std::hypot(p.ft, p.mz / lambda) - 1.0;
  };
  constexpr int kSamples = 64;
  int best = 1;
  double best_gap = 0.0;
  for (int i = 1; i < kSamples; ++i) {
    const double g = gap(0.5 * kPi * i / kSamples);
    if (std::abs(g) > std::abs(best_gap)) {
      best_gap = g;
      best = i;
    }
  }
  const double sign = best_gap < 0.0 ? -1.0 : 1.0;
  double lo = 0.5 * kPi * (best - 1) / kSamples;
  double hi = 0.5 * kPi * (best + 1) / kSamples;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - golden * (hi - lo);
  double x2 = lo + golden * (hi - lo);
  double g1 = sign * gap(x1);
  double g2 = sign * gap(x2);
  while (hi - lo > 1e-9) {
    if (g1 > g2) {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = hi - golden * (hi - lo);
      g1 = sign * gap(x1);
    } else {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = lo + golden * (hi - lo);
      g2 = sign * gap(x2);
    }
  }
  return {sign * std::max(g1, g2), g1 > g2 ? x1 : x2};
}

// The summary of CurveSummary. wrench_of should integrate a decade tighter than `options`, the
// tolerance of the integrals over the curve.
template <class WrenchOf>
CurveSummary curve_summary(const WrenchOf& wrench_of, CorAxis axis, double lambda, double edge,
                           const QuadratureOptions& options) {
  const double area = area_under_curve(wrench_of, axis, lambda, edge, options);
  const RadialGap gap = largest_radial_gap(wrench_of, axis, lambda);
  return {lambda, area, 0.25 * std::numbers::pi * lambda, 100.0 * gap.gap,
          lambda / std::tan(gap.theta)};
}

}  // namespace softfinger::models::detail
