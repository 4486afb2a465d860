#include "softfinger/models/soft_finger_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "softfinger/models/integrated_limit_surface.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pitch_table.hpp"

namespace softfinger::models {
namespace {

// lambda(k, beta) of the rectangle by integration, continued outside [1e-3, 1e3] as the table
// is (pitch_table.hpp): constant below, the long-patch asymptote of slope 1/2 above.
double integrated_rectangle_pitch(double k, double beta) {
  if (beta >= kMaxAspectRatio) return rectangle_pitch(k, kMaxAspectRatio) + 0.5 * (beta - kMaxAspectRatio);
  return rectangle_pitch(k, std::max(beta, kMinAspectRatio));
}

}  // namespace

double EllipticLimitSurface::level(double tangential_force, double moment) const {
  if (!(force_limit > 0.0) || !(moment_limit > 0.0))
    return tangential_force == 0.0 && moment == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::hypot(tangential_force / force_limit, moment / moment_limit);
}

double EllipticLimitSurface::moment_at(double tangential_force) const {
  const double f = std::abs(tangential_force) / force_limit;
  if (!(f < 1.0)) return 0.0;
  return moment_limit * std::sqrt(1.0 - f * f);
}

SoftFingerLaw::SoftFingerLaw(const FingertipDescription& fingertip, PitchSource pitch)
    : fingertip_(fingertip), size_(contact_size_law(fingertip)), source_(pitch) {
  log_c_ = std::log(size_.c);
  if (!rectangular()) {
    disc_pitch_ = disc_pitch(fingertip_.k);
    log_disc_pitch_ = std::log(disc_pitch_);
  } else if (source_ == PitchSource::table)
    table_ = &PitchTable::shared(fingertip_.k);
  if (fingertip_.limit_surface == LimitSurfaceKind::integrated)
    integrated_ = &IntegratedLimitSurface::shared(fingertip_.shape, fingertip_.k);
}

double SoftFingerLaw::pitch(double beta) const {
  if (!rectangular()) return disc_pitch_;
  if (table_ != nullptr) return (*table_)(beta);
  return integrated_rectangle_pitch(fingertip_.k, beta);
}

PatchLimits SoftFingerLaw::patch(double normal_force, double half_length) const {
  require_non_negative(normal_force, "normal_force");
  if (rectangular()) require_non_negative(half_length, "half_length");
  PatchLimits p;
  p.normal_force = normal_force;
  p.half_width = size_.half_width(normal_force);
  if (rectangular()) {
    // No normal force, no patch: beta 0 (the strip limit) rather than l / 0.
    p.half_length = half_length;
    p.beta = p.half_width > 0.0 ? half_length / p.half_width : 0.0;
  } else {
    p.half_length = p.half_width;
  }
  p.pitch = pitch(p.beta);
  p.log_beta = rectangular() && p.beta > 0.0 ? std::log(p.beta) : 0.0;
  p.surface.force_limit = fingertip_.mu * normal_force;
  p.surface.moment_limit = p.pitch * p.half_width * p.surface.force_limit;
  return p;
}

double SoftFingerLaw::log_pitch(double log_beta, double* slope) const {
  if (table_ != nullptr) return table_->log_pitch(log_beta, slope);
  // Integration: the slope by a central difference in ln(beta) (step 1e-4: truncation 1e-9).
  const auto at = [&](double u) { return std::log(integrated_rectangle_pitch(fingertip_.k, std::exp(u))); };
  if (slope != nullptr) {
    constexpr double h = 1e-4;
    *slope = (at(log_beta + h) - at(log_beta - h)) / (2.0 * h);
  }
  return at(log_beta);
}

double SoftFingerLaw::log_pitch_times_half_width(double log_normal_force, double log_half_length,
                                                 double* exponent, double* log_beta) const {
  const double log_a = log_c_ + size_.gamma * log_normal_force;
  if (!rectangular()) {
    if (exponent != nullptr) *exponent = size_.gamma;
    if (log_beta != nullptr) *log_beta = 0.0;
    return log_disc_pitch_ + log_a;
  }
  if (log_beta != nullptr) *log_beta = log_half_length - log_a;
  double slope = 0.0;
  const double log_lambda = log_pitch(log_half_length - log_a, exponent != nullptr ? &slope : nullptr);
  if (exponent != nullptr) *exponent = size_.gamma * (1.0 - slope);
  return log_lambda + log_a;
}

}  // namespace softfinger::models
