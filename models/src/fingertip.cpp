#include "softfinger/models/fingertip.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace softfinger::models {
namespace {

// "fingertip.radius" or "fingertip thumb.radius": names the field in every message.
std::string field(const FingertipDescription& f, const char* name) {
  return f.name.empty() ? std::string("fingertip.") + name
                        : "fingertip " + f.name + "." + name;
}

[[noreturn]] void refuse(const std::string& what, const char* reason, double value) {
  std::ostringstream message;
  message << what << ": " << reason << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

double axis_length(const std::array<double, 3>& axis) {
  return std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
}

}  // namespace

std::string_view to_string(LimitSurfaceKind kind) {
  return kind == LimitSurfaceKind::ellipse ? "ellipse" : "integrated";
}

LimitSurfaceKind parse_limit_surface(std::string_view name) {
  if (name == "ellipse") return LimitSurfaceKind::ellipse;
  if (name == "integrated") return LimitSurfaceKind::integrated;
  throw std::invalid_argument("limit_surface: unknown limit surface '" + std::string(name) +
                              "' (expected ellipse or integrated)");
}

void validate(const FingertipDescription& f) {
  if (!(f.radius > 0.0) || !std::isfinite(f.radius)) refuse(field(f, "radius"), "must be > 0", f.radius);
  if (!(f.mu >= 0.0 && f.mu <= kMaxFrictionCoefficient)) refuse(field(f, "mu"), "must be in [0, 10]", f.mu);
  // The one rule for k, [0.1, inf]; the field's name is built only for its message: a solver
  // validates at every curved patch it sizes, and a named fingertip's name would allocate.
  if (!is_shape_factor(f.k)) require_shape_factor(f.k, field(f, "k"));
  if (f.shape == FingertipShape::hemicylinder) {
    if (!(f.length > 0.0) || !std::isfinite(f.length))
      refuse(field(f, "length"), "must be > 0 for a hemicylinder", f.length);
    const double n = axis_length(f.axis);
    if (!(n > 0.0) || !std::isfinite(n)) refuse(field(f, "axis"), "must be a non-zero vector", n);
  }
  const ContactSizeSpec& s = f.contact_size;
  if (s.kind == ContactSizeSpec::Kind::hertz) {
    if (!(s.modulus > 0.0) || !std::isfinite(s.modulus))
      refuse(field(f, "E"), "must be > 0", s.modulus);
    if (!(s.poisson >= 0.0 && s.poisson <= 0.5))
      refuse(field(f, "nu"), "must be in [0, 0.5]", s.poisson);
  } else {
    if (!(s.c > 0.0) || !std::isfinite(s.c)) refuse(field(f, "c"), "must be > 0", s.c);
    // docs/model.md section 3: gamma = n/(n+1) <= 1/2 (line contact), n/(2n+1) <= 1/3 (disc).
    const bool cylinder = f.shape == FingertipShape::hemicylinder;
    const double gamma_max = cylinder ? 0.5 : 1.0 / 3.0;
    if (!(s.gamma > 0.0 && s.gamma <= gamma_max))
      refuse(field(f, "gamma"),
             cylinder ? "must be in (0, 1/2] for a hemicylinder" : "must be in (0, 1/3] for a hemisphere",
             s.gamma);
  }
}

ContactSizeLaw contact_size_law(const FingertipDescription& f) {
  validate(f);
  const ContactSizeSpec& s = f.contact_size;
  if (s.kind == ContactSizeSpec::Kind::fit) return ContactSizeLaw::from_fit(f.shape, s.c, s.gamma);
  if (f.shape == FingertipShape::hemisphere)
    return ContactSizeLaw::hertz_hemisphere(f.radius, s.modulus, s.poisson);
  // The whole cylinder length is taken as the length in contact L_f (docs/model.md section 3).
  return ContactSizeLaw::hertz_hemicylinder(f.radius, s.modulus, s.poisson, f.length);
}

std::array<double, 3> unit_axis(const FingertipDescription& f) {
  validate(f);
  if (f.shape != FingertipShape::hemicylinder) return {0.0, 0.0, 1.0};
  const double n = axis_length(f.axis);
  return {f.axis[0] / n, f.axis[1] / n, f.axis[2] / n};
}

}  // namespace softfinger::models
