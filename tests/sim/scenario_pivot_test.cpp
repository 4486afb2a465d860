// pivot: grip force at which the offset bar starts to move in the grasp against the oracle's
// ellipse with both loads, both shapes, two offsets; and the hemicylinder's advantage over the
// hemisphere as the model predicts it.
#include <gtest/gtest.h>

#include <cstdio>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

sim::ScenarioResult run_pivot(models::FingertipShape shape, double offset) {
  sim::ScenarioOptions o = scenario(sim::Scenario::pivot, shape);
  o.offset = offset;
  return sim::run_scenario(o);
}

// The oracle's onset from the URDF's fingertip, the bar URDF's mass and the test's offset.
double oracle_onset(models::FingertipShape shape, double offset) {
  const sim::ScenarioOptions o = scenario(sim::Scenario::pivot, shape);
  return oracle::pivot_onset_grip_force(oracle_fingertip(o), oracle_mass(o) * oracle::kGravity, offset);
}

class PivotOnset : public ::testing::TestWithParam<std::tuple<models::FingertipShape, double>> {};

TEST_P(PivotOnset, GripForceAtOnsetOnTheOraclesEllipse) {
  auto [shape, offset] = GetParam();
  const sim::ScenarioResult r = run_pivot(shape, offset);
  ASSERT_TRUE(r.slipped) << "no onset found";
  const double onset = oracle_onset(shape, offset);
  // The library's prediction is the oracle's to the accuracy of their integrations.
  EXPECT_NEAR(outcome_of<sim::PivotOutcome>(r).predicted.onset_grip_force_N / onset, 1.0, 1e-7);
  const double measured = onset_force(r);
  std::printf("pivot %s e %g: measured / oracle - 1 = %+.4f %%\n", models::to_string(shape).data(), offset,
              100.0 * (measured / onset - 1.0));
  // Measured (10 iterations with the joint coupling): hemicylinder -0.184 % (20 mm), -0.131 %
  // (30 mm): the bar holds on slightly longer than the model says; hemisphere +0.015 % (20 mm),
  // +0.055 % (30 mm). Bounded at about three times each shape's largest: 0.55 % and 0.17 %.
  const double bound = shape == models::FingertipShape::hemicylinder ? 0.0055 : 0.0017;
  EXPECT_NEAR(measured / onset, 1.0, bound) << "measured " << measured << " N, oracle " << onset << " N";
}

INSTANTIATE_TEST_SUITE_P(BothShapesTwoOffsets, PivotOnset,
                         ::testing::Combine(::testing::ValuesIn(kShapes),
                                            ::testing::Values(0.02, 0.03)));

TEST(Pivot, HemicylinderHoldsTheBarAtLowerGripForceByTheModelsFactor) {
  const sim::ScenarioResult cyl = run_pivot(models::FingertipShape::hemicylinder, 0.02);
  const sim::ScenarioResult sph = run_pivot(models::FingertipShape::hemisphere, 0.02);
  const double predicted = oracle_onset(models::FingertipShape::hemicylinder, 0.02) /
                           oracle_onset(models::FingertipShape::hemisphere, 0.02);
  const double measured =
      onset_force(cyl) / onset_force(sph);
  EXPECT_LT(measured, 1.0);
  // Measured: -0.20 % (the two onsets' errors at 20 mm); bounded at 0.6 %, three times that.
  EXPECT_NEAR(measured / predicted, 1.0, 0.006)
      << "measured ratio " << measured << ", oracle " << predicted;
}

// urdf/bar.urdf given as a file (its own centre of mass 50 mm along x) is gripped 20 mm from its
// centre of mass as the built-in bar is (whose centre of mass the scenario moves there instead): the
// same weight, offset and inertia about the centre of mass, so the same prediction and onset.
TEST(Pivot, ABarFileIsGrippedAtTheOffsetFromItsOwnCentreOfMass) {
  for (const models::FingertipShape shape : kShapes) {
    sim::ScenarioOptions o = scenario(sim::Scenario::pivot, shape);
    o.object = sim::ScenarioObject::from_file(o.urdf_dir / "bar.urdf");
    o.offset = 0.02;
    const sim::ScenarioResult file = sim::run_scenario(o);
    const sim::ScenarioResult builtin = run_pivot(shape, 0.02);
    ASSERT_TRUE(file.slipped) << "no onset found";
    EXPECT_EQ(outcome_of<sim::PivotOutcome>(file).predicted.onset_grip_force_N,
              outcome_of<sim::PivotOutcome>(builtin).predicted.onset_grip_force_N);
    const double onset = oracle_onset(shape, 0.02);
    const double measured = onset_force(file);
    std::printf("pivot bar file %s: file / built-in - 1 = %+.2e, file / oracle - 1 = %+.4f %%\n",
                models::to_string(shape).data(), measured / onset_force(builtin) - 1.0,
                100.0 * (measured / onset - 1.0));
    // Measured: 0 (hemisphere) and +3.0e-5 (hemicylinder, one step of the slow ramp) from the
    // built-in bar; bounded at 1e-4, about three times that.
    EXPECT_NEAR(measured / onset_force(builtin), 1.0, 1e-4);
    // Against the oracle as the built-in bar (PivotOnset at 20 mm): within the same bounds.
    const double bound = shape == models::FingertipShape::hemicylinder ? 0.0055 : 0.0017;
    EXPECT_NEAR(measured / onset, 1.0, bound) << "measured " << measured << " N, oracle " << onset << " N";
  }
}

}  // namespace
}  // namespace softfinger::test
