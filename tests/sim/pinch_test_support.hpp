#pragma once
// Shared by the pinch tests: the load at slip, in newtons and newton-metres per patch, on the
// oracle's limit surfaces (tests/oracle/soft_finger_oracle.hpp) from the scene options' own
// fingertip values.
#include <cmath>
#include <numbers>

#include "oracle/soft_finger_oracle.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::test {

inline oracle::Fingertip oracle_fingertip(const models::FingertipDescription& d) {
  oracle::Fingertip f;
  f.shape = d.shape == models::FingertipShape::hemisphere ? oracle::Shape::hemisphere
                                                           : oracle::Shape::hemicylinder;
  f.radius = d.radius;
  f.length = d.length;
  f.mu = d.mu;
  f.k = d.k;
  f.hertz = d.contact_size.kind == models::ContactSizeSpec::Kind::hertz;
  f.modulus = d.contact_size.modulus;
  f.poisson = d.contact_size.poisson;
  f.c = d.contact_size.c;
  f.gamma = d.contact_size.gamma;
  return f;
}

inline oracle::Patch oracle_patch(const sim::PinchSceneOptions& o) {
  return oracle::patch_at(oracle_fingertip(o.fingertip), o.grip_force);
}

// What the scene applies to each patch at load fraction s (pinch_scene.hpp): half of the pair's
// force s * 2 mu N cos(theta), at alpha from across the hemicylinder's axis towards along it, and
// half of the torque s * 2 m_z,max sin(theta).
struct PatchLoad {
  double along, across, moment;
};
inline PatchLoad patch_load(const sim::PinchResult& r, double load_fraction) {
  const double theta = r.scene.load_angle_deg * std::numbers::pi / 180.0;
  const double alpha = r.scene.load_azimuth_deg * std::numbers::pi / 180.0;
  const double force = 0.5 * load_fraction * r.capacity.force * std::cos(theta);
  return {force * std::sin(alpha), force * std::cos(alpha),
          0.5 * load_fraction * r.capacity.torque * std::sin(theta)};
}

// The level of the load at slip on the oracle's ellipse and integrated surface: 1 where the model
// says the patch slips.
inline double ellipse_level_at_slip(const sim::PinchResult& r) {
  const PatchLoad q = patch_load(r, r.slip_load_fraction.value());
  return oracle::ellipse_level(oracle_patch(r.scene), std::hypot(q.along, q.across), q.moment);
}
inline double integrated_level_at_slip(const sim::PinchResult& r) {
  const PatchLoad q = patch_load(r, r.slip_load_fraction.value());
  return oracle::integrated_level(oracle_patch(r.scene), q.along, q.across, q.moment);
}

}  // namespace softfinger::test
