// A hemicylinder over part of its length (docs/model.md section 8, "Edges"): the pinch scene's box
// shifted along the fingertips' axis until they overhang its edge, or narrower than they are
// long. The prediction is the rectangle of the length over the face, L_c from the scene options'
// own geometry, with section 3's Hertz line contact over L_c, a = sqrt(4 N R / (pi L_c E*)), and
// lambda(k, (L_c / 2) / a) by integration: not the solver's table or its clipping.
// Overhanging by more than about 10 mm of the 20 mm (measured: 10 mm) the scene's box does not stay
// between the fingertips: Bullet gives each capsule one point, off the patch and not opposite the
// other's, and the box turns out of the grip while the grip builds up; so the overhangs stop at 8 mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

struct Case {
  const char* name;
  double box_length;  // along the axis (m)
  double box_shift;   // along the axis (m)
};

PinchSceneOptions edge_scene(const Case& c) {
  PinchSceneOptions o;
  o.fingertip.shape = models::FingertipShape::hemicylinder;
  o.box_length_along_axis = c.box_length;
  o.box_shift_along_axis = c.box_shift;
  o.grip_force = 5.0;
  o.load_angle_deg = 90.0;  // pure torsion
  return o;
}

// The fingertip spans [-L/2, L/2] along y, the box [shift - length/2, shift + length/2].
double overlap(const PinchSceneOptions& o) {
  const double tip = 0.5 * o.fingertip.length, box = 0.5 * o.box_length_along_axis;
  return std::min(tip, o.box_shift_along_axis + box) - std::max(-tip, o.box_shift_along_axis - box);
}

double half_width(const PinchSceneOptions& o, double normal_force) {
  const double nu = o.fingertip.contact_size.poisson;
  const double e_star = o.fingertip.contact_size.modulus / (1.0 - nu * nu);
  return std::sqrt(4.0 * normal_force * o.fingertip.radius / (std::numbers::pi * overlap(o) * e_star));
}

class PinchOverPartOfTheLength : public ::testing::TestWithParam<Case> {};

TEST_P(PinchOverPartOfTheLength, PatchIsThePartOnTheFaceAndSpinsAtItsTorque) {
  const PinchSceneOptions o = edge_scene(GetParam());
  const double length = overlap(o);
  const double centre = 0.5 * (std::max(-0.5 * o.fingertip.length, o.box_shift_along_axis - 0.5 * o.box_length_along_axis) +
                               std::min(0.5 * o.fingertip.length, o.box_shift_along_axis + 0.5 * o.box_length_along_axis));
  {
    PinchScene scene(o);
    scene.settle(0.2);
    for (int i = 0; i < 50; ++i) scene.step(0.0);
    ASSERT_EQ(scene.soft_solver()->patch_reports().size(), 2u);
    for (const plugin::PatchReport& r : scene.soft_solver()->patch_reports()) {
      EXPECT_TRUE(r.cut_by_edge);
      EXPECT_NEAR(r.half_length, 0.5 * length, 1e-6);
      EXPECT_NEAR(double(r.centre.y()), centre, 2e-5);
      EXPECT_NEAR(r.half_width / half_width(o, r.normal_force), 1.0, 1e-6);
    }
  }
  PinchProtocol protocol;
  protocol.measure_creep = false;
  const PinchResult r = run_pinch(o, protocol);
  ASSERT_TRUE(r.slip_load_fraction.has_value());
  const double a = half_width(o, o.grip_force);
  const double predicted = 2.0 * models::rectangle_pitch(o.fingertip.k, 0.5 * length / a) * a * o.fingertip.mu * o.grip_force;
  const double measured = *r.slip_load_fraction * r.capacity.torque;
  std::printf("%s: L_c %.4g mm, onset %.6g N m, predicted %.6g N m (%+.3f %%)\n", GetParam().name, 1e3 * length, measured,
              predicted, 100.0 * (measured / predicted - 1.0));
  // Measured: +0.025 to +0.040 % (the detection lag); about four times the worst.
  EXPECT_NEAR(measured / predicted, 1.0, 1.5e-3);
}

INSTANTIATE_TEST_SUITE_P(Edges, PinchOverPartOfTheLength,
                         ::testing::Values(Case{"overhanging_by_2_mm", 0.04, 0.012}, Case{"overhanging_by_5_mm", 0.04, 0.015},
                                           Case{"overhanging_by_8_mm", 0.04, 0.018}, Case{"plate_10_mm", 0.01, 0.0},
                                           Case{"plate_4_mm_off_centre", 0.004, 0.003}),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// The whole length on the face: the flat patch as before, not cut.
TEST(PinchOverTheWholeLength, IsNotCut) {
  PinchSceneOptions o = edge_scene({"", 0.04, 0.0});
  PinchScene scene(o);
  scene.settle(0.2);
  for (const plugin::PatchReport& r : scene.soft_solver()->patch_reports()) {
    EXPECT_FALSE(r.cut_by_edge);
    // l follows the axis's tilt, here float Bullet's rounding: 1e-16 relative measured.
    EXPECT_NEAR(r.half_length, 0.5 * o.fingertip.length, 1e-15);
  }
}

}  // namespace
}  // namespace softfinger::sim
