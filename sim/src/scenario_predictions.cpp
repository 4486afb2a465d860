// Model predictions of the grasp scenarios (scenarios.hpp), from models/ only: the contact size
// law of the fingertip description (docs/model.md section 3), lambda(k, beta) by the converged
// integration of models::rectangle_pitch / disc_pitch (section 5) and the ellipse of section 6.
// Nothing here asks the plugin, so a test comparing these with the simulation tests the plugin.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "softfinger/models/contact_size.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {

PatchCapacity patch_capacity(const plugin::FingertipDescription& fingertip, double contact_length,
                             double normal_force) {
  const models::ContactSizeLaw law = plugin::contact_size_law(fingertip);
  PatchCapacity cap;
  cap.half_width = law.half_width(normal_force);
  if (fingertip.shape == models::FingertipShape::hemicylinder) {
    const double half_length = 0.5 * contact_length;
    cap.beta =
        std::clamp(half_length / cap.half_width, models::kMinAspectRatio, models::kMaxAspectRatio);
    cap.pitch = models::rectangle_pitch(fingertip.k, cap.beta);
  } else {
    cap.pitch = models::disc_pitch(fingertip.k);
  }
  cap.force_limit = fingertip.mu * normal_force;
  cap.moment_limit = cap.pitch * cap.half_width * cap.force_limit;
  return cap;
}

double ellipse_utilisation(const PatchCapacity& cap, double tangential_force, double moment) {
  if (!(cap.force_limit > 0.0)) return tangential_force == 0.0 && moment == 0.0 ? 0.0 : INFINITY;
  const double f = tangential_force / cap.force_limit;
  const double m = moment / cap.moment_limit;
  return std::sqrt(f * f + m * m);
}

double release_onset_force(double mu, double weight) {
  models::require_positive(mu, "mu");
  return weight / (2.0 * mu);
}

double pivot_onset_force(const plugin::FingertipDescription& fingertip, double contact_length,
                         double weight, double offset) {
  // The utilisation falls monotonically with N (both limits grow with N), so bisection in ln N
  // between the release onset (u >= 1 from the force alone) and a force that holds.
  const auto utilisation = [&](double N) {
    return ellipse_utilisation(patch_capacity(fingertip, contact_length, N), 0.5 * weight,
                               0.5 * weight * std::abs(offset));
  };
  double low = release_onset_force(fingertip.mu, weight);
  double high = 2.0 * low;
  for (int i = 0; utilisation(high) > 1.0; ++i) {
    if (i > 60) throw std::invalid_argument("offset: no grip force holds the bar");
    low = high;
    high *= 2.0;
  }
  // 60 halvings of ln(high/low) <= ln 2: relative error 1e-18, below double precision.
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(low * high);
    (utilisation(mid) > 1.0 ? low : high) = mid;
  }
  return std::sqrt(low * high);
}

std::optional<double> wrist_rotate_onset_angle(const plugin::FingertipDescription& fingertip,
                                               double contact_length, double weight, double offset,
                                               double grip_force) {
  // Per patch f_t = W/2 at every angle, m_z = W e sin(theta) / 2: the ellipse is reached at
  // sin(theta*) = (m_z,max / (W e / 2)) sqrt(1 - (W / (2 mu N))^2).
  const PatchCapacity cap = patch_capacity(fingertip, contact_length, grip_force);
  const double force_ratio = 0.5 * weight / cap.force_limit;
  if (force_ratio >= 1.0) return 0.0;
  const double moment_at_horizontal = 0.5 * weight * std::abs(offset);
  const double sine =
      cap.moment_limit * std::sqrt(1.0 - force_ratio * force_ratio) / moment_at_horizontal;
  if (!(sine < 1.0)) return std::nullopt;
  return std::asin(sine);
}

}  // namespace softfinger::sim
