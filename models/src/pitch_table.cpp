#include "softfinger/models/pitch_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "lagrange.hpp"
#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {

PitchTable::PitchTable(double k) : k_(k) {
  require_shape_factor(k, "k");
  u0_ = std::log(kBetaMin);
  h_ = (std::log(kBetaMax) - u0_) / (kNodes - 1);
  for (int i = 0; i < kNodes; ++i) {
    const double beta = std::exp(u0_ + h_ * i);
    log_pitch_[i] = std::log(rectangle_pitch(k, beta));
  }
}

const PitchTable& PitchTable::shared(double k) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<PitchTable>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = tables.find(k);
  if (it == tables.end()) it = tables.emplace(k, std::make_unique<PitchTable>(k)).first;
  return *it->second;
}

double PitchTable::operator()(double beta) const {
  if (beta >= kBetaMax) return std::exp(log_pitch_[kNodes - 1]) + 0.5 * (beta - kBetaMax);
  return std::exp(log_pitch(std::log(std::max(beta, kBetaMin))));
}

double PitchTable::log_pitch(double log_beta, double* slope) const {
  const double u_max = u0_ + h_ * (kNodes - 1);
  if (log_beta >= u_max) {  // long-patch asymptote, as in operator()
    const double beta = std::exp(log_beta);
    const double lambda = std::exp(log_pitch_[kNodes - 1]) + 0.5 * (beta - kBetaMax);
    if (slope) *slope = 0.5 * beta / lambda;
    return std::log(lambda);
  }
  if (log_beta <= u0_ && slope) *slope = 0.0;  // clamped: constant below the range
  const double x = (std::max(log_beta, u0_) - u0_) / h_;  // position in node units
  if (!slope || log_beta <= u0_) return detail::cubic_lagrange(log_pitch_.data(), kNodes, x);
  double slope_in_nodes;
  const double value = detail::cubic_lagrange(log_pitch_.data(), kNodes, x, &slope_in_nodes);
  *slope = slope_in_nodes / h_;  // d/d ln(beta)
  return value;
}

}  // namespace softfinger::models
