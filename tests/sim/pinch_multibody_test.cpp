// The pinch scene with multibody fingers (PinchSceneOptions::multibody: each fingertip the link
// of a Featherstone multibody on a prismatic joint, MultiBodySoftFingerSolver): slip onset
// against the oracle's ellipse at every load angle, both fingertip shapes and three grip forces,
// no creep below onset, and the patches' report against the oracle's patch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pinch_test_support.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

using models::FingertipShape;

PinchSceneOptions multibody_scene(FingertipShape shape, double N, double theta) {
  PinchSceneOptions o;
  o.fingertip.shape = shape;
  o.grip_force = N;
  o.load_angle_deg = theta;
  o.multibody = true;
  return o;
}

// The worst |level - 1| at slip on the oracle's ellipse over grip forces 1, 5 and 20 N and load
// angles 0 to 90 degrees; printed, bounded per test from what it measures.
void check_onsets(FingertipShape shape, double bound) {
  PinchProtocol onset_only;
  onset_only.measure_creep = false;
  double worst = 0.0;
  for (double N : {1.0, 5.0, 20.0}) {
    for (double theta : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0}) {
      const PinchResult r = run_pinch(multibody_scene(shape, N, theta), onset_only);
      ASSERT_TRUE(r.slip_load_fraction.has_value()) << "no slip up to 1.5, N " << N << " theta " << theta;
      const double level = test::ellipse_level_at_slip(r);
      EXPECT_NEAR(level, 1.0, bound) << "N " << N << " theta " << theta;
      worst = std::max(worst, std::abs(level - 1.0));
    }
  }
  std::printf("multibody worst |level - 1| = %.5f\n", worst);
}

// Bounds: three times the worst measured over the 21 cases (see the note in pinch_slip_test.cpp
// on what the error is).
TEST(PinchMultibody, HemicylinderOnsetAtEveryLoadAngle) { check_onsets(FingertipShape::hemicylinder, 0.0024); }
TEST(PinchMultibody, HemisphereOnsetAtEveryLoadAngle) { check_onsets(FingertipShape::hemisphere, 0.0038); }

// At 90 % of capacity for 1 s: slide <= 1e-5 m and spin <= 1e-4 rad, as for rigid fingertips.
TEST(PinchMultibody, HoldsBelowOnset) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere})
    for (double theta : {0.0, 45.0, 90.0})
      for (double N : {1.0, 20.0}) {
        const PinchResult r = run_pinch(multibody_scene(shape, N, theta));
        EXPECT_LE(r.creep.slide_m, 1e-5) << "theta " << theta << " N " << N;
        EXPECT_LE(r.creep.spin_rad, 1e-4) << "theta " << theta << " N " << N;
      }
}

// After the grip settles each patch reports the grip force and the oracle's a and l. Measured:
// N within 3.5e-7 N (float Bullet), a within 3.5e-8 relative, l within 4e-16 m.
TEST(PinchMultibody, PatchesAreTheModelsAtTheGripForce) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    PinchScene scene(multibody_scene(shape, 5.0, 45.0));
    scene.settle(0.2);
    ASSERT_NE(scene.multibody_solver(), nullptr);
    EXPECT_EQ(scene.soft_solver(), nullptr);
    const std::vector<plugin::PatchReport>* reports = scene.patch_reports();
    ASSERT_NE(reports, nullptr);
    ASSERT_EQ(reports->size(), 2u);
    const oracle::Patch expected = test::oracle_patch(scene.options());
    for (const plugin::PatchReport& r : *reports) {
      EXPECT_NEAR(r.normal_force, 5.0, 1e-6);
      EXPECT_NEAR(r.half_width / expected.half_width, 1.0, 1e-7);
      if (shape == FingertipShape::hemicylinder) {
        EXPECT_NEAR(r.half_length, expected.half_length, 1e-12);
      }
      EXPECT_FALSE(r.outside_model);
    }
  }
}

// Misuse: a tilted fingertip is refused in the multibody scene, naming the option.
TEST(PinchMultibody, RefusesATiltedFingertip) {
  PinchSceneOptions o = multibody_scene(FingertipShape::hemicylinder, 5.0, 45.0);
  o.fingertip_tilt_deg = 5.0;
  EXPECT_THROW({ PinchScene scene(o); }, std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::sim
