// The pinch scene on curved objects (docs/model.md section 8): a sphere and a cylinder between
// the fingertips, twisted about the grip axis until they spin. The prediction is each case's
// Hertz contact from the scene options' own radii, in closed form where there is one (the disc and
// the line contact of section 3 with the effective radius) and from models/' Hertz solution for
// the ellipse, with lambda by integration (limit_surface.hpp, elliptical_patch.hpp), not the
// solver's tables: the test checks that the solver reads the object's curvature from Bullet's
// shape and sizes the patch by it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/hertz_contact.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

using models::FingertipShape;
constexpr double kPi = std::numbers::pi;

// The default fingertip (fingertip.hpp): R 10 mm, L 20 mm, E 1 MPa, nu 0.5 against a rigid
// object, mu 0.8, k 2.
PinchSceneOptions curved_scene(FingertipShape shape, PinchObject object, double axis_deg = 90.0) {
  PinchSceneOptions o;
  o.fingertip.shape = shape;
  o.object = object;
  o.object_radius = 0.02;
  o.object_axis_deg = axis_deg;
  o.grip_force = 5.0;
  o.load_angle_deg = 90.0;  // pure torsion about the grip axis
  return o;
}

double effective_modulus(const PinchSceneOptions& o) {
  const double nu = o.fingertip.contact_size.poisson;
  return o.fingertip.contact_size.modulus / (1.0 - nu * nu);
}

struct Prediction {
  models::PatchShape shape;
  double a, b;    // semi-axes (m): the disc's radius twice, or a rectangle's half-width and 0
  double torque;  // the pair's m_z,max (N m)
};

// Hemisphere on a sphere: a disc of a^3 = 3 N R' / (4 E*), R' = R Ro / (R + Ro) (section 8).
Prediction sphere_prediction(const PinchSceneOptions& o) {
  const double R = o.fingertip.radius, Ro = o.object_radius;
  const double a = std::cbrt(3.0 * o.grip_force * (R * Ro / (R + Ro)) / (4.0 * effective_modulus(o)));
  return {models::PatchShape::disc, a, a, 2.0 * models::disc_pitch(o.fingertip.k) * a * o.fingertip.mu * o.grip_force};
}

// Hemicylinder along a cylinder: the line contact over L, a = sqrt(4 N R' / (pi L E*)), and the
// rectangle's lambda(k, beta = (L/2) / a).
Prediction parallel_prediction(const PinchSceneOptions& o) {
  const double R = o.fingertip.radius, Ro = o.object_radius, L = o.fingertip.length;
  const double a = std::sqrt(4.0 * o.grip_force * (R * Ro / (R + Ro)) / (kPi * L * effective_modulus(o)));
  const double lambda = models::rectangle_pitch(o.fingertip.k, 0.5 * L / a);
  return {models::PatchShape::rectangle, a, 0.0, 2.0 * lambda * a * o.fingertip.mu * o.grip_force};
}

// An ellipse: Hertz's elliptic-integral solution (hertz_contact.hpp) for the options' radii and
// crossing angle, lambda(k, b/a) by integration.
Prediction ellipse_prediction(const PinchSceneOptions& o) {
  models::HertzGeometry g;
  const bool cylinder_tip = o.fingertip.shape == FingertipShape::hemicylinder;
  g.fingertip = cylinder_tip ? models::cylinder_surface(o.fingertip.radius) : models::sphere_surface(o.fingertip.radius);
  g.fingertip_length = cylinder_tip ? o.fingertip.length : models::kStraight;
  g.object = models::cylinder_surface(o.object_radius);
  g.crossing_angle = o.object_axis_deg * kPi / 180.0;
  const models::HertzContact c = models::hertz_contact(g, effective_modulus(o), o.grip_force);
  const double lambda = models::ellipse_pitch(o.fingertip.k, c.semi_minor / c.semi_major);
  return {models::PatchShape::ellipse, c.semi_major, c.semi_minor,
          2.0 * lambda * c.semi_major * o.fingertip.mu * o.grip_force};
}

PinchProtocol onset_only() {
  PinchProtocol p;
  p.measure_creep = false;
  return p;
}

struct Case {
  const char* name;
  PinchSceneOptions scene;
  Prediction (*predict)(const PinchSceneOptions&);
};

class PinchOnCurvedObject : public ::testing::TestWithParam<Case> {};

// The solver's patch (the report after the grip settles) has the predicted shape and semi-axes,
// and the object spins at the predicted torque.
TEST_P(PinchOnCurvedObject, SpinsAtTheHertzPatchsTorque) {
  const Case& c = GetParam();
  const Prediction expected = c.predict(c.scene);
  {
    PinchScene scene(c.scene);
    scene.settle(0.2);
    ASSERT_EQ(scene.soft_solver()->patch_reports().size(), 2u);
    for (const plugin::PatchReport& r : scene.soft_solver()->patch_reports()) {
      // The patch at the normal force the solver found.
      PinchSceneOptions at_report = c.scene;
      at_report.grip_force = r.normal_force;
      const Prediction patch = c.predict(at_report);
      EXPECT_EQ(r.object_surface, plugin::ObjectSurfaceReading::curved);
      EXPECT_EQ(r.shape, expected.shape);
      // Measured: below 1e-6 (the law's logarithms against the closed forms).
      EXPECT_NEAR(r.half_width / patch.a, 1.0, 1e-5) << "a, N " << r.normal_force;
      if (expected.shape == models::PatchShape::ellipse) {
        EXPECT_NEAR(r.semi_minor / patch.b, 1.0, 1e-5) << "b, N " << r.normal_force;
      }
      std::printf("%s: a %.6g (%+.4f %%), b %.6g (%+.4f %%) at N %.6g\n", c.name, r.half_width,
                  100.0 * (r.half_width / patch.a - 1.0), r.semi_minor,
                  patch.b > 0.0 ? 100.0 * (r.semi_minor / patch.b - 1.0) : 0.0, r.normal_force);
      // Outside the model only where the half-width (an ellipse's minor semi-axis) exceeds R/3:
      // the settling grip's normal forces reach 11 N on one side.
      const double width = r.shape == models::PatchShape::ellipse ? r.semi_minor : r.half_width;
      EXPECT_EQ(r.outside_model, width > c.scene.fingertip.radius / 3.0) << "a " << r.half_width;
    }
  }
  const PinchResult r = run_pinch(c.scene, onset_only());
  ASSERT_TRUE(r.slip_load_fraction.has_value()) << "no spin up to 1.5 times the prediction";
  const double measured = *r.slip_load_fraction * r.capacity.torque;
  std::printf("%s: onset %.6g N m, predicted %.6g N m (%+.3f %%)\n", c.name, measured, expected.torque,
              100.0 * (measured / expected.torque - 1.0));
  // Measured: +0.035 to +0.085 % (the detection lag); three and a half times the worst.
  EXPECT_NEAR(measured / expected.torque, 1.0, 3e-3);
}

INSTANTIATE_TEST_SUITE_P(
    HertzCases, PinchOnCurvedObject,
    ::testing::Values(
        Case{"hemisphere_on_sphere", curved_scene(FingertipShape::hemisphere, PinchObject::sphere), sphere_prediction},
        Case{"hemisphere_on_cylinder", curved_scene(FingertipShape::hemisphere, PinchObject::cylinder),
             ellipse_prediction},
        Case{"hemicylinder_crossing_cylinder_90",
             curved_scene(FingertipShape::hemicylinder, PinchObject::cylinder, 90.0), ellipse_prediction},
        Case{"hemicylinder_crossing_cylinder_45",
             curved_scene(FingertipShape::hemicylinder, PinchObject::cylinder, 45.0), ellipse_prediction},
        Case{"hemicylinder_along_cylinder", curved_scene(FingertipShape::hemicylinder, PinchObject::cylinder, 0.0),
             parallel_prediction}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace softfinger::sim
