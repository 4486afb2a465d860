#include "softfinger/models/pressure_profile.hpp"

#include <cmath>
#include <numbers>

namespace softfinger::models {

// lgamma keeps C_k finite for small k, where Gamma(1/k) and Gamma(2/k) overflow separately.
double rectangle_pressure_coefficient(double k) {
  require_shape_factor(k);
  if (std::isinf(k)) return std::numbers::pi / 2.0;  // uniform: N / (2 a L) = C N / (pi a L)
  return std::numbers::pi * k * std::exp(std::lgamma(2.0 / k) - 2.0 * std::lgamma(1.0 / k));
}

double disc_pressure_coefficient(double k) {
  require_shape_factor(k);
  if (std::isinf(k)) return 1.0;  // uniform: N / (pi a^2)
  return 1.5 * k *
         std::exp(std::lgamma(3.0 / k) - std::lgamma(1.0 / k) - std::lgamma(2.0 / k));
}

double pressure_coefficient(FingertipShape shape, double k) {
  return shape == FingertipShape::hemicylinder ? rectangle_pressure_coefficient(k)
                                               : disc_pressure_coefficient(k);
}

double pressure_shape_near_edge(double k, double s, double t) {
  // w = (1 - |s|^k)^(1/k). With t = 1 - |s| known exactly, 1 - |s|^k = -expm1(k log1p(-t))
  // stays accurate where |s| -> 1 and w has its infinite slope (docs/model.md section 4).
  if (!(t > 0.0)) return 0.0;
  if (std::isinf(k)) return 1.0;
  if (k == 2.0) return std::sqrt(t * (2.0 - t));
  if (k == 1.0) return t;  // the linear profile: 1 - |s|, exactly
  const double abs_s = std::abs(s);
  const double one_minus_sk = t < 0.5 ? -std::expm1(k * std::log1p(-t))
                                      : -std::expm1(k * std::log(abs_s));
  if (one_minus_sk >= 1.0) return 1.0;
  return std::exp(std::log(one_minus_sk) / k);
}

double pressure_shape(double k, double s) {
  const double abs_s = std::abs(s);
  if (abs_s >= 1.0) return 0.0;
  return pressure_shape_near_edge(k, abs_s, 1.0 - abs_s);
}

RectangularPressure::RectangularPressure(double shape_factor)
    : k(shape_factor), coefficient(rectangle_pressure_coefficient(shape_factor)) {}

double RectangularPressure::at(double normal_force, double half_width, double half_length,
                               double x, double y) const {
  require_non_negative(normal_force, "force");
  require_positive(half_width, "half-width");
  require_positive(half_length, "half-length");
  if (std::abs(x) > half_length) return 0.0;
  const double length = 2.0 * half_length;
  return coefficient * normal_force / (std::numbers::pi * half_width * length) *
         pressure_shape(k, y / half_width);
}

DiscPressure::DiscPressure(double shape_factor)
    : k(shape_factor), coefficient(disc_pressure_coefficient(shape_factor)) {}

double DiscPressure::at(double normal_force, double radius, double x, double y) const {
  require_non_negative(normal_force, "force");
  require_positive(radius, "radius");
  return coefficient * normal_force / (std::numbers::pi * radius * radius) *
         pressure_shape(k, std::hypot(x, y) / radius);
}

}  // namespace softfinger::models
