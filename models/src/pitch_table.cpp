#include "softfinger/models/pitch_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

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
  // The four nodes around x, shifted inwards at the ends of the table.
  const int first = std::clamp(static_cast<int>(x) - 1, 0, kNodes - 4);
  const double t = x - first;  // in [0, 3]
  const double* v = &log_pitch_[first];
  // Lagrange basis on nodes 0, 1, 2, 3.
  const double l0 = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0;
  const double l1 = t * (t - 2.0) * (t - 3.0) / 2.0;
  const double l2 = -t * (t - 1.0) * (t - 3.0) / 2.0;
  const double l3 = t * (t - 1.0) * (t - 2.0) / 6.0;
  if (slope && log_beta > u0_) {
    // Derivatives of the basis in t, divided by h for d/d ln(beta).
    const double d0 = -((t - 2.0) * (t - 3.0) + (t - 1.0) * (t - 3.0) + (t - 1.0) * (t - 2.0)) / 6.0;
    const double d1 = ((t - 2.0) * (t - 3.0) + t * (t - 3.0) + t * (t - 2.0)) / 2.0;
    const double d2 = -((t - 1.0) * (t - 3.0) + t * (t - 3.0) + t * (t - 1.0)) / 2.0;
    const double d3 = ((t - 1.0) * (t - 2.0) + t * (t - 2.0) + t * (t - 1.0)) / 6.0;
    *slope = (d0 * v[0] + d1 * v[1] + d2 * v[2] + d3 * v[3]) / h_;
  }
  return l0 * v[0] + l1 * v[1] + l2 * v[2] + l3 * v[3];
}

}  // namespace softfinger::models
