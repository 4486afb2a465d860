// pivot: grip force at which the offset bar starts to move in the grasp against the ellipse
// prediction with both loads (within 1 %), both shapes, two offsets; and the
// hemicylinder's advantage over the hemisphere as the model predicts it (within 2 %).
#include <gtest/gtest.h>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

sim::ScenarioResult run_pivot(models::FingertipShape shape, double offset) {
  sim::ScenarioOptions o = scenario(sim::Scenario::pivot, shape);
  o.offset = offset;
  return sim::run_scenario(o);
}

class PivotOnset : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(PivotOnset, GripForceAtOnsetWithinOnePercentOfEllipse) {
  auto [shape, offset] = GetParam();
  const sim::ScenarioResult r = run_pivot(shape, offset);
  ASSERT_TRUE(r.slipped) << "no onset found";
  const double predicted = value(r.predicted, "onset_grip_force");
  // The prediction lies on the ellipse (docs/model.md section 6), checked from its definition.
  const sim::PatchCapacity cap = sim::patch_capacity(r.fingertip, r.contact_length, predicted);
  const double W = r.mass * sim::kGravity;
  EXPECT_NEAR(sim::ellipse_utilisation(cap, 0.5 * W, 0.5 * W * offset), 1.0, 1e-9);
  const double measured = value(r.measured, "onset_grip_force");
  // Pivot within 1 %. Measured (10 iterations with the joint coupling): hemicylinder -0.21 %
  // (20 mm), -0.17 % (30 mm), hemisphere -0.19 % (20 mm), -0.14 % (30 mm): the bar holds on
  // slightly longer than the model says (at 100 iterations without the coupling -0.5 to -0.65 %).
  EXPECT_NEAR(measured / predicted, 1.0, 0.01)
      << "measured " << measured << " N, predicted " << predicted << " N";
}

INSTANTIATE_TEST_SUITE_P(BothShapesTwoOffsets, PivotOnset,
                         ::testing::Combine(::testing::ValuesIn(kShapes),
                                            ::testing::Values(0.02, 0.03)));

TEST(Pivot, HemicylinderHoldsTheBarAtLowerGripForceByTheModelsFactor) {
  const sim::ScenarioResult cyl = run_pivot(models::FingertipShape::hemicylinder, 0.02);
  const sim::ScenarioResult sph = run_pivot(models::FingertipShape::hemisphere, 0.02);
  const double predicted =
      value(cyl.predicted, "onset_grip_force") / value(sph.predicted, "onset_grip_force");
  const double measured =
      value(cyl.measured, "onset_grip_force") / value(sph.measured, "onset_grip_force");
  EXPECT_LT(measured, 1.0);
  // Within 2 %.
  EXPECT_NEAR(measured / predicted, 1.0, 0.02)
      << "measured ratio " << measured << ", predicted " << predicted;
}

}  // namespace
}  // namespace softfinger::test
