#include "oracle/tilted_line_oracle.hpp"

#include <cmath>
#include <numbers>

namespace softfinger::oracle {
namespace {

// The lowest point's depth below the surface z = 0 of the cylinder's section at axial s, for the
// axis through (0, 0, height) along (cos t, 0, -sin t): min over the circle of radius R around
// the axis point (e1 = (sin t, 0, cos t), e2 = y), by golden-section search on the angle.
double section_depth(double s, double height, double tilt, double radius) {
  const auto z_at = [&](double phi) { return height - s * std::sin(tilt) + radius * std::cos(phi) * std::cos(tilt); };
  double lo = 0.0, hi = 2.0 * std::numbers::pi;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  for (int i = 0; i < 40; ++i) {
    if (z_at(x1) < z_at(x2)) hi = x2; else lo = x1;
    x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  }
  return -z_at(0.5 * (lo + hi));
}

// The whole line's load at half-width a, over its length: the load per unit length.
double load_per_length(const LineLawOracle& law, double depth) {
  if (!(depth > 0.0)) return 0.0;
  const double a = std::sqrt(2.0 * law.radius * depth);  // the rigid section's chord there
  const double whole = law.hertz ? a * a * std::numbers::pi * law.length * law.e_star / (4.0 * law.radius)
                                 : std::pow(a / law.c, 1.0 / law.gamma);
  return whole / law.length;
}

}  // namespace

TiltedLineOracle tilted_line_oracle(const LineLawOracle& law, double N, double tilt, double from, double to) {
  const double R = law.radius;
  const auto contact_start = [&](double height) {
    if (section_depth(from, height, tilt, R) > 0.0) return from;
    double lo = from, hi = to;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (section_depth(mid, height, tilt, R) > 0.0 ? hi : lo) = mid;
    }
    return hi;
  };
  // Load and its first moment over the part in contact (Simpson; smooth there).
  const auto integrate = [&](double height, double* moment) {
    const double start = contact_start(height);
    const int n = 2000;
    const double h = (to - start) / n;
    double sum = 0.0, first = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const double s = start + i * h;
      const double q = load_per_length(law, section_depth(s, height, tilt, R));
      sum += w * q;
      first += w * q * s;
    }
    if (moment != nullptr) *moment = first * h / 3.0;
    return sum * h / 3.0;
  };
  // Bisection on the axis height: from touching at the deep end only to far below.
  double hi = R * std::cos(tilt) + to * std::sin(tilt), lo = hi - 0.5 * R;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (integrate(mid, nullptr) > N ? lo : hi) = mid;
  }
  const double height = 0.5 * (lo + hi);
  double moment = 0.0;
  const double load = integrate(height, &moment);
  return {contact_start(height), to, section_depth(to, height, tilt, R), moment / load};
}

}  // namespace softfinger::oracle
