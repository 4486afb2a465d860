#include "softfinger/models/hertz_shape_table.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lagrange.hpp"
#include "softfinger/models/hertz_contact.hpp"

namespace softfinger::models {

HertzShapeTable::HertzShapeTable() {
  for (int i = 0; i < kNodes; ++i) {
    // The first node is B/A = 1 exactly (the disc), not exp of a rounded product.
    const double ratio = i == 0 ? 1.0 : std::exp(double(i) / kNodesPerUnit);
    const double k = hertz_axis_ratio(ratio);
    log_axis_ratio_[i] = std::log(k);
    log_size_factor_[i] = std::log(hertz_size_factor(k));
  }
}

const HertzShapeTable& HertzShapeTable::shared() {
  static const HertzShapeTable table;
  return table;
}

HertzShapeTable::Shape HertzShapeTable::operator()(double log_curvature_ratio) const {
  if (!(log_curvature_ratio >= 0.0 && log_curvature_ratio <= kMaxLogRatio)) {
    std::ostringstream message;
    message << "log_curvature_ratio: ln(B/A) must be in [0, " << kMaxLogRatio << "] (got "
            << log_curvature_ratio << ")";
    throw std::invalid_argument(message.str());
  }
  const double x = log_curvature_ratio * kNodesPerUnit;  // position in node units
  return {std::exp(detail::cubic_lagrange(log_axis_ratio_.data(), kNodes, x)),
          std::exp(detail::cubic_lagrange(log_size_factor_.data(), kNodes, x))};
}

}  // namespace softfinger::models
