#include "softfinger/models/fingertip_shape.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softfinger::models {

std::string_view to_string(FingertipShape shape) {
  return shape == FingertipShape::hemicylinder ? "hemicylinder" : "hemisphere";
}

FingertipShape parse_fingertip_shape(std::string_view name) {
  if (name == "hemicylinder") return FingertipShape::hemicylinder;
  if (name == "hemisphere") return FingertipShape::hemisphere;
  throw std::invalid_argument("shape: unknown shape '" + std::string(name) +
                              "' (expected hemicylinder or hemisphere)");
}

namespace {
[[noreturn]] void refuse(std::string_view what, std::string_view reason, double value) {
  std::ostringstream message;
  message << what << ": " << reason << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}
}  // namespace

bool is_shape_factor(double k) { return k >= kMinShapeFactor; }  // inf included, NaN not

void require_shape_factor(double k, std::string_view what) {
  // k = +inf is the uniform profile and allowed; NaN compares false and is refused here.
  if (!(k > 0.0)) refuse(what, "shape factor must be > 0 (inf for uniform pressure)", k);
  // Below kMinShapeFactor the pressure sits within 1e-16 a of the centre line (C_k overflows a
  // double below k ~ 0.012): no double-precision integration resolves it, so say so.
  if (k < kMinShapeFactor)
    refuse(what, "shape factors below 0.1 put the pressure on the centre line, beyond double "
                 "precision",
           k);
}

void require_aspect_ratio(double beta, std::string_view what) {
  if (!(beta >= kMinAspectRatio && beta <= kMaxAspectRatio))
    refuse(what, "aspect ratio l/a must be in [1e-3, 1e3]", beta);
}

void require_positive(double value, std::string_view what) {
  if (!(value > 0.0) || !std::isfinite(value)) refuse(what, "must be a finite number > 0", value);
}

void require_non_negative(double value, std::string_view what) {
  if (!(value >= 0.0) || !std::isfinite(value)) refuse(what, "must be a finite number >= 0", value);
}

void require_friction_coefficient(double mu, std::string_view what) {
  if (!(mu >= 0.0 && mu <= kMaxFrictionCoefficient))
    refuse(what, "must be in [0, 10] (a friction coefficient)", mu);
}

}  // namespace softfinger::models
