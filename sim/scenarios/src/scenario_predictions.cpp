// Model predictions of the grasp scenarios (scenarios.hpp), from models/ only: the fingertip's
// soft-finger law (models::SoftFingerLaw: the contact size of docs/model.md section 3) with
// lambda(k, beta) by converged integration (PitchSource::integration, section 5), not the
// solver's table; and the patch's limit surface, the ellipse of section 6 in closed form or the
// integrated surface of section 10 by integration alone (models::LimitSurface::boundary_along,
// not the solver's radial table). Nothing here asks the plugin, so a test comparing these with
// the simulation tests the plugin.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {
namespace {

// Bisection in ln N stops when the bracket is this narrow (relative): far below any measurement.
constexpr double kForceBracket = 1e-10;
// wrist-rotate with the integrated surface: the utilisation along the turn is sampled this often
// on [0, pi/2] for its first crossing of 1, which bisection then refines to kAngleBracket (rad).
constexpr int kAngleSamples = 48;
constexpr double kAngleBracket = 1e-10;

// The patch's utilisation on the integrated surface: the load's distance from the origin over the
// surface's radius along it, in the surface's normalised coordinates (limit_surface.hpp: x along
// the cylinder axis, forces over mu N, the moment over a mu N).
double integrated_utilisation(const plugin::FingertipDescription& fingertip,
                              const PatchCapacity& cap, const PatchLoad& load) {
  const double force_scale = cap.force_limit, moment_scale = cap.half_width * cap.force_limit;
  const double norm = std::hypot(load.direction.along_axis, load.direction.across_axis);
  const double fx = norm > 0.0 ? load.tangential_force * load.direction.along_axis / norm : 0.0;
  const double fy = norm > 0.0 ? load.tangential_force * load.direction.across_axis / norm
                               : load.tangential_force;
  const models::Wrench q{fx / force_scale, fy / force_scale, load.moment / moment_scale};
  const double size = std::sqrt(q.fx * q.fx + q.fy * q.fy + q.mz * q.mz);
  if (size == 0.0) return 0.0;
  const bool rectangle = fingertip.shape == models::FingertipShape::hemicylinder;
  const models::LimitSurface surface =
      models::LimitSurface::for_shape(fingertip.shape, fingertip.k, rectangle ? cap.beta : 1.0);
  const models::Wrench w = surface.boundary_along(q);
  return size / std::sqrt(w.fx * w.fx + w.fy * w.fy + w.mz * w.mz);
}

}  // namespace

plugin::FingertipDescription with_limit_surface(plugin::FingertipDescription fingertip,
                                                models::LimitSurfaceKind surface) {
  fingertip.limit_surface = surface;
  return fingertip;
}

PatchCapacity patch_capacity(const plugin::FingertipDescription& fingertip, double contact_length,
                             double normal_force) {
  // The ellipse's law: the integrated surface's own table is not needed for the limits.
  const models::SoftFingerLaw law(with_limit_surface(fingertip, models::LimitSurfaceKind::ellipse),
                                  models::PitchSource::integration);
  // A hemicylinder over part of its length carries the load over that part (flat_patch_over).
  const models::PatchSize size = contact_length > 0.0 ? law.flat_patch_over(contact_length) : law.flat_patch();
  const models::PatchLimits p = law.patch(normal_force, 0.5 * contact_length, size);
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

double patch_utilisation(const plugin::FingertipDescription& fingertip, double contact_length,
                         double normal_force, const PatchLoad& load) {
  const PatchCapacity cap = patch_capacity(fingertip, contact_length, normal_force);
  if (fingertip.limit_surface == models::LimitSurfaceKind::ellipse)
    return ellipse_utilisation(cap, load.tangential_force, load.moment);
  if (!(cap.force_limit > 0.0))
    return load.tangential_force == 0.0 && load.moment == 0.0 ? 0.0 : INFINITY;
  return integrated_utilisation(fingertip, cap, load);
}

double release_onset_force(double mu, double weight) {
  models::require_positive(mu, "mu");
  return weight / (2.0 * mu);
}

double pivot_onset_force(const plugin::FingertipDescription& fingertip, double contact_length,
                         double weight, double offset, InPlaneDirection load_direction) {
  // The utilisation falls monotonically with N (both limits grow with N, and the surface's shape
  // changes slowly with beta), so bisection in ln N between the release onset (u >= 1 from the
  // force alone) and a force that holds.
  const PatchLoad load{0.5 * weight, load_direction, 0.5 * weight * std::abs(offset)};
  const auto utilisation = [&](double N) {
    return patch_utilisation(fingertip, contact_length, N, load);
  };
  double low = release_onset_force(fingertip.mu, weight);
  double high = 2.0 * low;
  for (int i = 0; utilisation(high) > 1.0; ++i) {
    if (i > 60) throw std::invalid_argument("offset: no grip force holds the bar");
    low = high;
    high *= 2.0;
  }
  while (high > low * (1.0 + kForceBracket)) {
    const double mid = std::sqrt(low * high);
    (utilisation(mid) > 1.0 ? low : high) = mid;
  }
  return std::sqrt(low * high);
}

std::optional<double> wrist_rotate_onset_angle(const plugin::FingertipDescription& fingertip,
                                               double contact_length, double weight, double offset,
                                               double grip_force, InPlaneDirection hanging,
                                               InPlaneDirection level, double phase) {
  const PatchCapacity cap = patch_capacity(fingertip, contact_length, grip_force);
  if (0.5 * weight >= cap.force_limit) return 0.0;
  const double largest_moment = 0.5 * weight * std::abs(offset);
  if (fingertip.limit_surface == models::LimitSurfaceKind::ellipse) {
    // Per patch f_t = W/2 at every angle, m_z = W e |sin(theta + phase)| / 2: the ellipse is
    // reached where sin(theta + phase) = (m_z,max / (W e / 2)) sqrt(1 - (W / (2 mu N))^2) =: s,
    // whatever the direction. theta + phase rises from phase (|phase| <= pi/2), so the first such
    // theta >= 0 is asin(s) - phase, unless |sin(phase)| >= s already at the start.
    const double sine =
        models::EllipticLimitSurface{cap.force_limit, cap.moment_limit}.moment_at(0.5 * weight) /
        largest_moment;
    if (!(sine < 1.0)) return std::nullopt;
    if (std::abs(std::sin(phase)) >= sine) return 0.0;
    const double theta = std::asin(sine) - phase;
    if (!(theta <= 0.5 * std::numbers::pi)) return std::nullopt;
    return theta;
  }
  // The integrated surface: the wrist turns about the patch normal, so the weight's direction in
  // the patch turns with theta from `hanging` to `level` while the moment follows the arm.
  const auto utilisation = [&](double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    const PatchLoad load{0.5 * weight,
                         {c * hanging.along_axis + s * level.along_axis,
                          c * hanging.across_axis + s * level.across_axis},
                         largest_moment * std::abs(std::sin(theta + phase))};
    return patch_utilisation(fingertip, contact_length, grip_force, load);
  };
  if (utilisation(0.0) >= 1.0) return 0.0;
  double low = 0.0;
  for (int i = 1; i <= kAngleSamples; ++i) {
    double high = 0.5 * std::numbers::pi * double(i) / double(kAngleSamples);
    if (utilisation(high) < 1.0) {
      low = high;
      continue;
    }
    while (high - low > kAngleBracket) {
      const double mid = 0.5 * (low + high);
      (utilisation(mid) < 1.0 ? low : high) = mid;
    }
    return 0.5 * (low + high);
  }
  return std::nullopt;
}

TurnArm wrist_rotate_arm(double centre_of_mass_x, double centre_of_mass_z) {
  if (centre_of_mass_z == 0.0) return {std::abs(centre_of_mass_x), 0.0};
  double phase = std::atan2(centre_of_mass_z, centre_of_mass_x);
  if (phase > 0.5 * std::numbers::pi) phase -= std::numbers::pi;
  if (phase <= -0.5 * std::numbers::pi) phase += std::numbers::pi;
  return {std::hypot(centre_of_mass_x, centre_of_mass_z), phase};
}

}  // namespace softfinger::sim
