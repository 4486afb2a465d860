// Model predictions of the grasp scenarios (scenarios.hpp), from models/ only: the fingertip's
// soft-finger law (models::SoftFingerLaw: the contact size of docs/model.md section 3 and the
// ellipse of section 6) with lambda(k, beta) by converged integration (PitchSource::integration,
// section 5), not the solver's table. Nothing here asks the plugin, so a test comparing these
// with the simulation tests the plugin.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {

PatchCapacity patch_capacity(const plugin::FingertipDescription& fingertip, double contact_length,
                             double normal_force) {
  const models::SoftFingerLaw law(fingertip, models::PitchSource::integration);
  const models::PatchLimits p = law.patch(normal_force, 0.5 * contact_length);
  PatchCapacity cap;
  cap.half_width = p.half_width;
  cap.beta = p.beta;
  cap.pitch = p.pitch;
  cap.force_limit = p.force_limit();
  cap.moment_limit = p.moment_limit();
  return cap;
}

double ellipse_utilisation(const PatchCapacity& cap, double tangential_force, double moment) {
  return models::EllipticLimitSurface{cap.force_limit, cap.moment_limit}.level(tangential_force, moment);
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
  if (0.5 * weight >= cap.force_limit) return 0.0;
  const double moment_at_horizontal = 0.5 * weight * std::abs(offset);
  const double sine =
      models::EllipticLimitSurface{cap.force_limit, cap.moment_limit}.moment_at(0.5 * weight) /
      moment_at_horizontal;
  if (!(sine < 1.0)) return std::nullopt;
  return std::asin(sine);
}

}  // namespace softfinger::sim
