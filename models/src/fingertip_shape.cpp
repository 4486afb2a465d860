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

void require_shape_factor(double k, std::string_view what) {
  // k = +inf is the uniform profile and allowed; NaN compares false and is refused here.
  if (!(k > 0.0)) refuse(what, "shape factor must be > 0 (inf for uniform pressure)", k);
}

void require_positive(double value, std::string_view what) {
  if (!(value > 0.0) || !std::isfinite(value)) refuse(what, "must be a finite number > 0", value);
}

void require_non_negative(double value, std::string_view what) {
  if (!(value >= 0.0) || !std::isfinite(value)) refuse(what, "must be a finite number >= 0", value);
}

}  // namespace softfinger::models
