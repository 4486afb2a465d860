#include "softfinger/models/ellipse_pitch_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "lagrange.hpp"
#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

EllipsePitchTable::EllipsePitchTable(double k) : k_(k) {
  require_shape_factor(k, "k");
  u0_ = std::log(kAspectMin);
  h_ = -u0_ / (kNodes - 1);
  for (int i = 0; i < kNodes; ++i) {
    // The last node is b/a = 1 exactly (the disc), not exp of a rounded sum.
    const double aspect = i == kNodes - 1 ? 1.0 : std::exp(u0_ + h_ * i);
    log_pitch_[i] = std::log(ellipse_pitch(k, aspect));
  }
}

const EllipsePitchTable& EllipsePitchTable::shared(double k) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<EllipsePitchTable>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = tables.find(k);
  if (it == tables.end()) it = tables.emplace(k, std::make_unique<EllipsePitchTable>(k)).first;
  return *it->second;
}

double EllipsePitchTable::operator()(double aspect) const {
  require_ellipse_aspect(aspect);
  return std::exp(log_pitch(std::log(aspect)));
}

double EllipsePitchTable::log_pitch(double log_aspect, double* slope) const {
  if (!(log_aspect <= 0.0)) {
    std::ostringstream message;
    message << "log_aspect: ln(b/a) must be <= 0 (got " << log_aspect << ")";
    throw std::invalid_argument(message.str());
  }
  const double x = (std::max(log_aspect, u0_) - u0_) / h_;  // position in node units
  if (log_aspect <= u0_) {  // clamped: the thin-ellipse limit below the range
    if (slope) *slope = 0.0;
    return log_pitch_[0];
  }
  if (!slope) return detail::cubic_lagrange(log_pitch_.data(), kNodes, x);
  double slope_in_nodes;
  const double value = detail::cubic_lagrange(log_pitch_.data(), kNodes, x, &slope_in_nodes);
  *slope = slope_in_nodes / h_;  // d/d ln(b/a)
  return value;
}

}  // namespace softfinger::models
