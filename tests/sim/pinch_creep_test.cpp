// No creep below onset with the plugin; what Bullet's own friction does in the same scene.
#include <gtest/gtest.h>

#include <cstdio>

#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

using models::FingertipShape;

PinchResult run(FingertipShape shape, PinchFriction friction, double theta, double N = 5.0) {
  PinchSceneOptions o;
  o.fingertip.shape = shape;
  o.friction = friction;
  o.load_angle_deg = theta;
  o.grip_force = N;
  return run_pinch(o);
}

// At 90 % of capacity for 1 s: slide <= 1e-5 m and spin <= 1e-4 rad (the bounds).
TEST(PinchCreep, SoftFingerHoldsBelowOnset) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere})
    for (double theta : {0.0, 45.0, 90.0})
      for (double N : {1.0, 20.0}) {
        const PinchResult r = run(shape, PinchFriction::soft, theta, N);
        EXPECT_EQ(r.creep.load_fraction, 0.9);
        EXPECT_EQ(r.creep.duration_s, 1.0);
        EXPECT_LE(r.creep.slide_m, 1e-5) << "theta " << theta << " N " << N;
        EXPECT_LE(r.creep.spin_rad, 1e-4) << "theta " << theta << " N " << N;
      }
}

// Bullet's own friction (spinning friction lambda a mu, as docs/bullet.md describes) in the same scene: the
// suite records what it does so that the difference is shown by tests, not prose. Measured
// (Bullet 3.24, float, dt 1 ms, 10 iterations): pure torsion makes the box turn at once
// (slip detected at s < 0.01: the spinning row ignores the step's external torque, so the box
// creeps from the first load step), and at 90 % of the soft-finger capacity the box turns by
// more than 0.1 rad in 1 s. The assertions are the qualitative facts, with margins of 10x.
TEST(PinchNative, PureTorsionCreepsFromTheStart) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const PinchResult r = run(shape, PinchFriction::native, 90.0);
    ASSERT_TRUE(r.slip_load_fraction.has_value());
    std::printf("native %s torsion: slip at s = %.4f, creep spin %.4g rad slide %.3g m\n",
                shape == FingertipShape::hemisphere ? "hemisphere" : "hemicylinder", *r.slip_load_fraction,
                r.creep.spin_rad, r.creep.slide_m);
    EXPECT_LT(*r.slip_load_fraction, 0.1);
    EXPECT_GT(r.creep.spin_rad, 1e-2);  // 100 times the soft finger's bound
  }
}

// Tangential force alone: Bullet's point friction holds the force far better than torsion but
// still moves at 90 %: the suite records the slide (soft finger: 0).
TEST(PinchNative, TangentialLoadIsRecorded) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const PinchResult soft = run(shape, PinchFriction::soft, 0.0);
    const PinchResult native = run(shape, PinchFriction::native, 0.0);
    std::printf("tangential, %s: native slip at s = %.4f slide %.3g m; soft slip at %.4f slide %.3g m\n",
                shape == FingertipShape::hemisphere ? "hemisphere" : "hemicylinder",
                native.slip_load_fraction.value_or(-1.0), native.creep.slide_m,
                soft.slip_load_fraction.value_or(-1.0), soft.creep.slide_m);
    ASSERT_TRUE(native.slip_load_fraction.has_value());
    EXPECT_GT(native.creep.slide_m, 10.0 * soft.creep.slide_m + 1e-6);
  }
}

}  // namespace
}  // namespace softfinger::sim
