#include "softfinger/models/contact_size.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace softfinger::models {

namespace {
// gamma = n/(n+1) for the hemicylinder and n/(2n+1) for the hemisphere (docs/model.md section 3):
// n in (0, 1] bounds gamma by 1/2 and 1/3.
double gamma_limit(FingertipShape shape) {
  return shape == FingertipShape::hemicylinder ? 0.5 : 1.0 / 3.0;
}
}  // namespace

double effective_modulus(double modulus, double poisson) {
  require_positive(modulus, "modulus");
  if (!(poisson >= 0.0 && poisson <= 0.5)) {
    std::ostringstream message;
    message << "poisson: Poisson ratio must be in [0, 0.5] (got " << poisson << ")";
    throw std::invalid_argument(message.str());
  }
  return modulus / (1.0 - poisson * poisson);
}

ContactSizeLaw ContactSizeLaw::from_fit(FingertipShape shape, double c, double gamma) {
  require_positive(c, "c");
  // A tiny tolerance so that 1/3 typed as 0.333333333 or computed as n/(2n+1) is accepted.
  const double limit = gamma_limit(shape);
  if (!(gamma > 0.0 && gamma <= limit * (1.0 + 1e-9))) {
    std::ostringstream message;
    message << "gamma: must be in (0, " << (shape == FingertipShape::hemicylinder ? "1/2" : "1/3")
            << "] for a " << to_string(shape) << " (got " << gamma << ")";
    throw std::invalid_argument(message.str());
  }
  return ContactSizeLaw{shape, c, gamma};
}

ContactSizeLaw ContactSizeLaw::hertz_hemisphere(double radius, double modulus, double poisson) {
  require_positive(radius, "radius");
  const double e_star = effective_modulus(modulus, poisson);
  // a = (3 N R / (4 E*))^(1/3)
  return from_fit(FingertipShape::hemisphere, std::cbrt(3.0 * radius / (4.0 * e_star)), 1.0 / 3.0);
}

ContactSizeLaw ContactSizeLaw::hertz_hemicylinder(double radius, double modulus, double poisson,
                                                  double contact_length) {
  require_positive(radius, "radius");
  require_positive(contact_length, "length");
  const double e_star = effective_modulus(modulus, poisson);
  // a = sqrt(4 N R / (pi L_f E*)), line contact
  return from_fit(FingertipShape::hemicylinder,
                  std::sqrt(4.0 * radius / (std::numbers::pi * contact_length * e_star)), 0.5);
}

double ContactSizeLaw::half_width(double normal_force) const {
  require_non_negative(normal_force, "force");
  return c * std::pow(normal_force, gamma);
}

double ContactSizeLaw::normal_force(double contact_half_width) const {
  require_non_negative(contact_half_width, "half-width");
  return std::pow(contact_half_width / c, 1.0 / gamma);
}

}  // namespace softfinger::models
