#include "softfinger/models/soft_finger_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softfinger/models/ellipse_pitch_table.hpp"
#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/integrated_limit_surface.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/line_contact.hpp"
#include "softfinger/models/pitch_table.hpp"

namespace softfinger::models {
namespace {

// lambda(k, beta) of the rectangle by integration, continued outside [1e-3, 1e3] as the table
// is (pitch_table.hpp): constant below, the long-patch asymptote of slope 1/2 above.
double integrated_rectangle_pitch(double k, double beta) {
  if (beta >= kMaxAspectRatio) return rectangle_pitch(k, kMaxAspectRatio) + 0.5 * (beta - kMaxAspectRatio);
  return rectangle_pitch(k, std::max(beta, kMinAspectRatio));
}

// A load for a fit's size law's second point: any ratio gives the same gamma for a power law;
// 1 % keeps both points on the same side of a hemicylinder's ellipse-to-line switch but rarely.
constexpr double kSizeLawLoadRatio = 1.01;

}  // namespace

std::string_view to_string(PatchShape shape) {
  switch (shape) {
    case PatchShape::rectangle: return "rectangle";
    case PatchShape::disc: return "disc";
    case PatchShape::ellipse: return "ellipse";
  }
  return "?";
}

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
  disc_pitch_ = disc_pitch(fingertip_.k);
  flat_.log_c = std::log(size_.c);
  flat_.gamma = size_.gamma;
  if (!rectangular()) {
    flat_.shape = PatchShape::disc;
    flat_.log_pitch = std::log(disc_pitch_);
  } else {
    flat_.shape = PatchShape::rectangle;
    flat_.aspect = 0.0;
    if (source_ == PitchSource::table) table_ = &PitchTable::shared(fingertip_.k);
  }
  if (fingertip_.limit_surface == LimitSurfaceKind::integrated)
    integrated_ = &IntegratedLimitSurface::shared(fingertip_.shape, fingertip_.k);
}

double SoftFingerLaw::pitch(double beta) const {
  if (!rectangular()) return disc_pitch_;
  if (table_ != nullptr) return (*table_)(beta);
  return integrated_rectangle_pitch(fingertip_.k, beta);
}

PatchLimits SoftFingerLaw::patch(double normal_force, double half_length) const {
  return patch(normal_force, half_length, flat_);
}

PatchLimits SoftFingerLaw::patch(double normal_force, double half_length, const PatchSize& size) const {
  require_non_negative(normal_force, "normal_force");
  const bool rectangle = size.shape == PatchShape::rectangle;
  if (rectangle) require_non_negative(half_length, "half_length");
  PatchLimits p;
  p.shape = size.shape;
  p.normal_force = normal_force;
  // The flat face's size as section 3 writes it (c N^gamma), the same to the last bit as before
  // curved objects; theirs from the logarithms.
  if (size == flat_)
    p.half_width = size_.half_width(normal_force);
  else
    p.half_width = normal_force > 0.0 ? std::exp(size.log_c + size.gamma * std::log(normal_force)) : 0.0;
  if (rectangle) {
    // No normal force, no patch: beta 0 (the strip limit) rather than l / 0.
    p.half_length = half_length;
    p.beta = p.half_width > 0.0 ? half_length / p.half_width : 0.0;
    p.pitch = pitch(p.beta);
    p.log_beta = p.beta > 0.0 ? std::log(p.beta) : 0.0;
  } else {
    p.half_length = p.half_width;
    p.semi_minor = size.aspect * p.half_width;
    p.pitch = std::exp(size.log_pitch);
  }
  p.surface.force_limit = fingertip_.mu * normal_force;
  p.surface.moment_limit = p.pitch * p.half_width * p.surface.force_limit;
  return p;
}

PatchSize SoftFingerLaw::flat_patch_over(double contact_length) const {
  if (!(contact_length > 0.0) || !std::isfinite(contact_length))
    throw std::invalid_argument("contact_length: must be positive and finite (got " + std::to_string(contact_length) +
                                ")");
  if (!rectangular() || contact_length >= fingertip_.length) return flat_;
  PatchSize size = flat_;
  size.log_c = log_c_over(flat_line_law(*this), contact_length);
  return size;
}

PatchSize SoftFingerLaw::patch_on(const ObjectSurface& object, double normal_force) const {
  if (!(normal_force > 0.0) || !std::isfinite(normal_force))
    throw std::invalid_argument("normal_force: must be positive and finite for a patch on a curved object (got " +
                                std::to_string(normal_force) + ")");
  // Hertz's ellipse from its table for the solver, solved for the predictions that check it
  // (hertz_contact.hpp, HertzSolution), as lambda below.
  const HertzSolution solution = source_ == PitchSource::table ? HertzSolution::table : HertzSolution::exact;
  const HertzContact at = curved_contact(fingertip_, object, normal_force, solution);
  // The size that grows with N: a line contact's half-width (its length is the fingertip's),
  // else the disc's radius or the ellipse's major semi-axis.
  const auto size_of = [](const HertzContact& c) { return c.shape == HertzShape::line ? c.semi_minor : c.semi_major; };
  PatchSize size;
  if (fingertip_.contact_size.kind == ContactSizeSpec::Kind::hertz) {
    // Hertz's own exponents (section 8): a line contact's half-width grows as N^(1/2), a disc's
    // or an ellipse's semi-axes as N^(1/3).
    size.gamma = at.shape == HertzShape::line ? 0.5 : 1.0 / 3.0;
  } else {
    // A fit's apparent modulus moves with N: gamma through a second load.
    const HertzContact above = curved_contact(fingertip_, object, kSizeLawLoadRatio * normal_force, solution);
    size.gamma = at.shape == above.shape ? std::log(size_of(above) / size_of(at)) / std::log(kSizeLawLoadRatio)
                                         : flat_.gamma;
  }
  size.log_c = std::log(size_of(at)) - size.gamma * std::log(normal_force);
  switch (at.shape) {
    case HertzShape::line:
      size.shape = PatchShape::rectangle;
      size.aspect = 0.0;
      break;
    case HertzShape::disc:
      size.shape = PatchShape::disc;
      size.log_pitch = std::log(disc_pitch_);
      break;
    case HertzShape::ellipse: {
      // lambda(k, b/a) of docs/model.md section 5, "Elliptical patches": the table for the
      // solver (built on first use of k), the integration for the predictions that check it.
      size.shape = PatchShape::ellipse;
      size.aspect = at.semi_minor / at.semi_major;
      size.major_axis_angle = at.major_axis_angle;
      size.log_pitch = source_ == PitchSource::table
                           ? EllipsePitchTable::shared(fingertip_.k).log_pitch(std::log(size.aspect))
                           : std::log(ellipse_pitch(fingertip_.k, size.aspect));
      break;
    }
  }
  return size;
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
  return log_pitch_times_half_width(log_normal_force, log_half_length, flat_, exponent, log_beta);
}

double SoftFingerLaw::log_pitch_times_half_width(double log_normal_force, double log_half_length,
                                                 const PatchSize& size, double* exponent, double* log_beta) const {
  const double log_a = size.log_c + size.gamma * log_normal_force;
  if (size.shape != PatchShape::rectangle) {
    if (exponent != nullptr) *exponent = size.gamma;
    if (log_beta != nullptr) *log_beta = 0.0;
    return size.log_pitch + log_a;
  }
  if (log_beta != nullptr) *log_beta = log_half_length - log_a;
  double slope = 0.0;
  const double log_lambda = log_pitch(log_half_length - log_a, exponent != nullptr ? &slope : nullptr);
  if (exponent != nullptr) *exponent = size.gamma * (1.0 - slope);
  return log_lambda + log_a;
}

}  // namespace softfinger::models
