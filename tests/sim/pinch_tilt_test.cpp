// A tilted hemicylinder (docs/model.md section 6, "Tilted hemicylinders"): the pinch scene with
// both fingertips' axes tilted out of the box's faces, 0 to 30 degrees in steps of 1, under pure
// torsion. The prediction is the rectangle over the length the geometric oracle
// (tests/oracle/tilted_line_oracle.hpp: the posed cylinder, its sections' chords and the size
// law's formulas) finds in contact at the grip force, with section 3's Hertz line contact over
// that length, a = sqrt(4 N R / (pi L_c E*)), l = L_c cos(tilt) / 2 on the face and
// lambda(k, l / a) by integration: not the solver's line law, its table or the scene's capacity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "oracle/tilted_line_oracle.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

PinchSceneOptions tilted_scene(double tilt_deg) {
  PinchSceneOptions o;
  o.fingertip.shape = models::FingertipShape::hemicylinder;
  o.grip_force = 5.0;
  o.load_angle_deg = 90.0;  // pure torsion
  o.fingertip_tilt_deg = tilt_deg;
  return o;
}

struct Prediction {
  double half_length, half_width, centre, torque;  // l, a, the centre along y (m), the pair's m_z,max
};

Prediction predict(const PinchSceneOptions& o, double normal_force) {
  const double R = o.fingertip.radius, L = o.fingertip.length, tilt = o.fingertip_tilt_deg * kDegree;
  const double nu = o.fingertip.contact_size.poisson;
  const double e_star = o.fingertip.contact_size.modulus / (1.0 - nu * nu);
  const oracle::TiltedLineOracle part =
      oracle::tilted_line_oracle({R, L, true, e_star}, normal_force, tilt, -0.5 * L, 0.5 * L);
  const double length = part.to - part.from;
  const double a = std::sqrt(4.0 * normal_force * R / (std::numbers::pi * length * e_star));
  const double l = 0.5 * length * std::cos(tilt);
  const double lambda = models::rectangle_pitch(o.fingertip.k, l / a);
  // The lowest line's foot at axial s lies at y = s cos(tilt) - R sin(tilt).
  const double centre = 0.5 * (part.from + part.to) * std::cos(tilt) - R * std::sin(tilt);
  return {l, a, centre, 2.0 * lambda * a * o.fingertip.mu * normal_force};
}

TEST(PinchTilted, OnsetAtEachTiltIsTheModelsForItsLengthInContact) {
  PinchProtocol protocol;
  protocol.measure_creep = false;
  double previous_torque = 0.0, previous_reported = 0.0;
  for (int tilt = 0; tilt <= 30; ++tilt) {
    const PinchSceneOptions o = tilted_scene(tilt);
    const Prediction expected = predict(o, o.grip_force);
    // The solver's patch after the grip settles, against the oracle at its own normal force.
    double reported = 0.0;
    {
      PinchScene scene(o);
      scene.settle(0.2);
      ASSERT_EQ(scene.soft_solver()->patch_reports().size(), 2u) << tilt;
      for (const plugin::PatchReport& r : scene.soft_solver()->patch_reports()) {
        const Prediction at = predict(o, r.normal_force);
        // The solver's length is from the previous step's load, the report's force this step's:
        // measured l within 3.4e-8 m, a within 2.7e-6 relative.
        EXPECT_NEAR(r.half_length, at.half_length, 1.5e-7) << "l at " << tilt << " deg";
        EXPECT_NEAR(double(r.centre.y()), at.centre, 1.5e-7) << "centre at " << tilt << " deg";
        EXPECT_NEAR(r.half_width / at.half_width, 1.0, 1e-5) << "a at " << tilt << " deg";
        reported += r.moment_limit;
      }
    }
    const PinchResult result = run_pinch(o, protocol);
    ASSERT_TRUE(result.slip_load_fraction.has_value()) << "no slip at " << tilt << " deg";
    // The load fraction is of the scene's own capacity: in torque, s times it.
    const double onset = *result.slip_load_fraction * result.capacity.torque / expected.torque;
    std::printf("tilt %2d deg: l %.4f mm, a %.4f mm, centre %+.4f mm, capacity %.3f mN m, onset / prediction %.5f\n",
                tilt, 1e3 * expected.half_length, 1e3 * expected.half_width, 1e3 * expected.centre,
                1e3 * expected.torque, onset);
    // Measured: 1.00025 to 1.00045 (the ramp's detection lag, as in the level pinch).
    EXPECT_NEAR(onset, 1.0, 1.5e-3) << tilt << " deg";
    // No jump: from one degree to the next the solver's capacity changes as the geometry's does,
    // but for the settled normal forces' noise (measured: 1.2e-5 of the capacity).
    if (tilt > 0) {
      EXPECT_NEAR(reported - previous_reported, expected.torque - previous_torque, 4e-5 * expected.torque)
          << "from " << tilt - 1 << " to " << tilt << " deg";
    }
    previous_torque = expected.torque;
    previous_reported = reported;
  }
}

// Force and torque together: the patches lie off the box's centre along the axis when tilted, and
// the scene applies the tangential force on the line through their centres (pinch_scene.hpp), so
// that the load about the patches is the force and the torque alone. Slip on the oracle's
// ellipse, (f / 2 mu N)^2 + (m / the pair's m_z,max)^2 = 1, at load angles 0, 30 and 60 degrees,
// across the axis and along it. (With the force at the box's centre, a 5 degree tilt slipped at
// 0.39 of it under pure force, the force's moment about the patches adding torsion.)
TEST(PinchTilted, ForceAndTorqueTogetherSlipOnTheEllipseAtEachTilt) {
  PinchProtocol protocol;
  protocol.measure_creep = false;
  double worst = 0.0;
  for (const double tilt : {2.0, 5.0, 10.0, 20.0}) {
    for (const double angle : {0.0, 30.0, 60.0}) {
      for (const double azimuth : {0.0, 90.0}) {
        PinchSceneOptions o = tilted_scene(tilt);
        o.load_angle_deg = angle;
        o.load_azimuth_deg = azimuth;
        const Prediction expected = predict(o, o.grip_force);
        const PinchResult result = run_pinch(o, protocol);
        ASSERT_TRUE(result.slip_load_fraction.has_value()) << "no slip at " << tilt << " deg, " << angle;
        const double s = *result.slip_load_fraction, theta = angle * kDegree;
        const double force = s * result.capacity.force * std::cos(theta) / (2.0 * o.fingertip.mu * o.grip_force);
        const double torque = s * result.capacity.torque * std::sin(theta) / expected.torque;
        const double level = std::hypot(force, torque);
        EXPECT_NEAR(level, 1.0, 1.5e-3) << "tilt " << tilt << " load angle " << angle << " azimuth " << azimuth;
        worst = std::max(worst, std::abs(level - 1.0));
      }
    }
  }
  std::printf("tilted, force and torque: worst |level - 1| = %.5f\n", worst);
}

}  // namespace
}  // namespace softfinger::sim
