#include "softfinger/models/line_contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softfinger::models {
namespace {

[[noreturn]] void refuse(const std::string& what, const std::string& rule, double value) {
  throw std::invalid_argument(what + ": " + rule + " (got " + std::to_string(value) + ")");
}

void validate(const LineContactLaw& law) {
  if (!std::isfinite(law.log_c)) refuse("line law log_c", "must be finite", law.log_c);
  if (!(law.gamma > 0.0 && law.gamma <= 0.5)) refuse("line law gamma", "must be in (0, 1/2]", law.gamma);
  if (!(law.length > 0.0) || !std::isfinite(law.length)) refuse("line law length", "must be positive and finite", law.length);
  if (!(law.radius > 0.0) || !std::isfinite(law.radius)) refuse("line law radius", "must be positive and finite", law.radius);
}

// ln K of q(delta) = K delta^m (line_contact.hpp).
double log_stiffness(const LineContactLaw& law, double m) {
  return m * std::log(2.0 * law.radius) - std::log(law.length) - law.log_c / law.gamma;
}

// The mean of delta^m over a span whose indentation rises linearly by h to its deeper end's D,
// over D^m: phi(r) = (1 - (1 - r)^(m+1)) / ((m + 1) r), r = h / D in [0, 1]; written with
// expm1 and log1p so that a nearly level span (r -> 0, phi -> 1) keeps its digits.
double mean_power_ratio(double r, double m) {
  if (r <= 0.0) return 1.0;
  return -std::expm1((m + 1.0) * std::log1p(-r)) / ((m + 1.0) * r);
}

// The deeper end's indentation D of a span touching over its whole length: the mean of delta^m
// over it is that of the level span, D^m phi(h / D) = delta_u^m, for D in
// [max(delta_u, h), delta_u + h / 2] (the upper end is Jensen's: the mean of delta is at most
// delta_u for m >= 1). Linear law (m = 1, Hertz's line contact): the mean of delta is delta_u.
double whole_span_depth(double level_depth, double rise, double m) {
  if (m == 1.0) return level_depth + 0.5 * rise;
  const auto residual = [&](double depth) {
    return m * std::log(depth / level_depth) + std::log(mean_power_ratio(rise / depth, m));
  };
  double lo = std::max(level_depth, rise), hi = level_depth + 0.5 * rise;
  double f_lo = residual(lo), f_hi = residual(hi);
  if (!(f_lo < 0.0)) return lo;
  if (!(f_hi > 0.0)) return hi;
  // Illinois regula falsi: the residual is smooth and monotone in the bracket.
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > 1e-14 * hi; ++i) {
    const double depth = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double f = residual(depth);
    if (f == 0.0) return depth;
    if (f < 0.0) {
      lo = depth, f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = depth, f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

// The centre of q ~ delta^m over a span of width W whose indentation rises linearly from
// `shallow` to `deep` (both > 0), from its shallow end: 8-point Gauss-Legendre of s delta^m and
// delta^m (both smooth there; the linear law, m = 1, the trapezoid's centroid exactly).
double whole_span_pressure_centre(double width, double shallow, double deep, double m) {
  if (m == 1.0) return width * (shallow + 2.0 * deep) / (3.0 * (shallow + deep));
  static constexpr double nodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                      0.9602898564975363};
  static constexpr double weights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                        0.1012285362903763};
  double moment = 0.0, load = 0.0;
  for (int i = 0; i < 4; ++i)
    for (const double x : {0.5 * (1.0 - nodes[i]), 0.5 * (1.0 + nodes[i])}) {
      const double q = weights[i] * std::pow(shallow + (deep - shallow) * x, m);
      moment += q * x;
      load += q;
    }
  return width * moment / load;
}

}  // namespace

LineContactLaw flat_line_law(const SoftFingerLaw& law) {
  if (!law.rectangular())
    throw std::invalid_argument("fingertip " + law.fingertip().name +
                                ": a line contact needs a hemicylinder (shape is hemisphere)");
  const PatchSize& flat = law.flat_patch();
  return {flat.log_c, flat.gamma, law.fingertip().length, law.fingertip().radius};
}

LineIndentation tilted_line_contact(const LineContactLaw& law, double normal_force, double slope, double span_from,
                                    double span_to) {
  validate(law);
  if (!(normal_force > 0.0) || !std::isfinite(normal_force))
    refuse("normal_force", "must be positive and finite", normal_force);
  if (!(std::abs(slope) < 1.0)) refuse("slope", "must be the sine of a tilt, in (-1, 1)", slope);
  if (!std::isfinite(span_from) || !std::isfinite(span_to)) refuse("span", "must be finite", span_from);
  if (!(span_from < span_to)) refuse("span_to", "must exceed span_from", span_to);
  if (slope < 0.0) {  // the mirror image: deeper towards -s
    LineIndentation mirrored = tilted_line_contact(law, normal_force, -slope, -span_to, -span_from);
    return {-mirrored.to, -mirrored.from, mirrored.deepest, -mirrored.pressure_centre, mirrored.lifted};
  }
  const double m = 0.5 / law.gamma;
  const double log_k = log_stiffness(law, m);
  const double width = span_to - span_from;
  const double rise = slope * width;  // h: the indentation's rise over the span
  // The level span's indentation, N = K delta_u^m W.
  const double level_depth = std::exp((std::log(normal_force / width) - log_k) / m);
  if (slope > 0.0) {
    // Touching at the deeper end only: N = K D^(m+1) / ((m + 1) slope).
    const double end_depth =
        std::exp((std::log((m + 1.0) * slope * normal_force) - log_k) / (m + 1.0));
    if (end_depth < rise) {
      const double length = end_depth / slope;
      return {span_to - length, span_to, end_depth, span_to - length / (m + 2.0), true};
    }
  }
  const double deep = whole_span_depth(level_depth, rise, m);
  return {span_from, span_to, deep, span_from + whole_span_pressure_centre(width, std::max(0.0, deep - rise), deep, m), false};
}

double log_c_over(const LineContactLaw& law, double contact_length) {
  validate(law);
  if (!(contact_length > 0.0) || !std::isfinite(contact_length))
    refuse("contact_length", "must be positive and finite", contact_length);
  if (contact_length >= law.length) return law.log_c;  // the whole line
  return law.log_c + law.gamma * std::log(law.length / contact_length);
}

}  // namespace softfinger::models
