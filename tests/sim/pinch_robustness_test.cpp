// The pinch scene at the ends of the force and time-step ranges: no NaN, no explosion, no lost
// contact, and the load held below onset ("Robust").
#include <gtest/gtest.h>

#include <cmath>

#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

TEST(PinchRobustness, ForceAndStepRanges) {
  for (auto shape : {models::FingertipShape::hemicylinder, models::FingertipShape::hemisphere}) {
    for (double N : {0.01, 1.0, 1000.0}) {
      for (double dt : {1.0 / 2000.0, 1.0 / 120.0}) {
        PinchSceneOptions o;
        o.fingertip.shape = shape;
        o.grip_force = N;
        o.time_step = dt;
        PinchScene scene(o);
        scene.settle(0.2);
        const PinchScene::Pose start = scene.box_pose();
        const long steps = std::lround(0.5 / dt);
        for (long i = 0; i < steps; ++i) {
          scene.step(0.5);
          const btVector3 p = scene.box().getWorldTransform().getOrigin();
          ASSERT_TRUE(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
          ASSERT_EQ(scene.soft_solver()->patch_reports().size(), 2u)
              << "lost contact: N " << N << " dt " << dt << " step " << i;
        }
        // Held at half the capacity for 0.5 s: the box stays within 1e-5 m and 1e-4 rad (the
        // creep bounds), and the fingertips did not fly apart (box still between them).
        const PinchScene::Pose end = scene.box_pose();
        EXPECT_LE(PinchScene::slide_between(start, end), 1e-5) << "N " << N << " dt " << dt;
        EXPECT_LE(PinchScene::spin_between(start, end), 1e-4) << "N " << N << " dt " << dt;
        for (const plugin::PatchReport& r : scene.soft_solver()->patch_reports())
          EXPECT_NEAR(r.normal_force / N, 1.0, 0.01) << "N " << N << " dt " << dt;  // 1 %: at rest
      }
    }
  }
}

}  // namespace
}  // namespace softfinger::sim
