// compare: one run of both shapes through release, pivot and wrist-rotate. The table's entries
// agree with the models, the hemicylinder beats the hemisphere as the model says, the figures'
// measured points lie on their model curves, and the command writes the table with progress.
#include "softfinger/sim/compare.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "cli_runner.hpp"
#include "scenario_test_support.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::test {
namespace {

// The oracle's inputs: compare's fingertips are the URDFs' (its defaults: grip force 4 N, offset
// 20 mm), the box for release, the bar for pivot and wrist-rotate.
sim::ScenarioOptions compare_options(sim::Scenario kind, models::FingertipShape shape) {
  return scenario(kind, shape);
}
double oracle_weight_of(sim::Scenario kind) {
  return oracle_mass(compare_options(kind, models::FingertipShape::hemisphere)) * oracle::kGravity;
}
double oracle_pivot_onset(models::FingertipShape shape) {
  return oracle::pivot_onset_grip_force(oracle_fingertip(compare_options(sim::Scenario::pivot, shape)),
                                        oracle_weight_of(sim::Scenario::pivot), 0.02);
}

const sim::CompareResult& compare_result() {
  static const sim::CompareResult result = [] {
    sim::CompareOptions o;
    o.urdf_dir = SOFTFINGER_URDF_DIR;
    return sim::run_compare(o);
  }();
  return result;
}

void check_OnsetsAgreeWithTheModels() {
  for (const sim::ShapeComparison& s : compare_result().shapes) {
    SCOPED_TRACE(std::string(models::to_string(s.shape)));
    ASSERT_TRUE(s.release_force.measured && s.pivot_force.measured);
    // Release and pivot against the oracle, with the bounds of scenario_release/pivot_test.cpp
    // (the same simulations).
    const double release = oracle::release_onset_grip_force(
        oracle_weight_of(sim::Scenario::release) / oracle::kGravity,
        oracle_fingertip(compare_options(sim::Scenario::release, s.shape)).mu);
    EXPECT_NEAR(*s.release_force.predicted / release, 1.0, 1e-7);  // the float mass's rounding
    EXPECT_NEAR(*s.release_force.measured / release, 1.0, 0.0033);
    const double pivot = oracle_pivot_onset(s.shape);
    EXPECT_NEAR(*s.pivot_force.predicted / pivot, 1.0, 1e-7);
    EXPECT_NEAR(*s.pivot_force.measured / pivot, 1.0,
                s.shape == models::FingertipShape::hemicylinder ? 0.0055 : 0.0017);
    ASSERT_TRUE(s.wrist_angle.predicted && s.wrist_angle.measured);
    // The URDFs' fingertips slide on the ellipse: its predictions are the table's, the integrated
    // surface's stand next to them; without a moment (release) the two are the same.
    for (const sim::CompareEntry* e : {&s.release_force, &s.pivot_force, &s.wrist_angle}) {
      ASSERT_TRUE(e->predicted_ellipse && e->predicted_integrated);
      EXPECT_EQ(*e->predicted, *e->predicted_ellipse);
    }
    EXPECT_EQ(*s.release_force.predicted_ellipse, *s.release_force.predicted_integrated);
    EXPECT_NE(*s.pivot_force.predicted_ellipse, *s.pivot_force.predicted_integrated);
  }
}

// The native column is a measurement with Bullet's own friction: an onset, or slipping before
// the ramp began, never both; and Bullet's spinning friction, a constant moment limit per newton,
// does not hold the bar as the soft finger does in wrist-rotate (the model's angle within 2 %).
void check_NativeColumnIsBulletsOwnFriction() {
  for (const sim::ShapeComparison& s : compare_result().shapes) {
    SCOPED_TRACE(std::string(models::to_string(s.shape)));
    for (const sim::CompareEntry* e : {&s.release_force, &s.pivot_force, &s.wrist_angle})
      EXPECT_FALSE(e->native && e->native_slipped_at_start);
    ASSERT_TRUE(s.wrist_angle.native || s.wrist_angle.native_slipped_at_start);
    if (s.wrist_angle.native) {
      EXPECT_GT(std::abs(*s.wrist_angle.native / *s.wrist_angle.predicted - 1.0), 0.02);
    }
  }
}

void check_NormalisedAndPhysicalComparisonsComeFromTheModels() {
  const sim::ShapeComparison& cyl = compare_result().shapes[0];
  const sim::ShapeComparison& sph = compare_result().shapes[1];
  EXPECT_EQ(cyl.shape, models::FingertipShape::hemicylinder);
  EXPECT_NEAR(cyl.normalised_pitch, models::rectangle_pitch(2.0, 1.0), 1e-12);
  // The hemisphere's closed form 3 pi / 16 at k = 2 (docs/model.md section 5).
  EXPECT_NEAR(sph.normalised_pitch, 3.0 * std::numbers::pi / 16.0, 1e-9);
  // Physically the hemicylinder's long patch wins by far more than at beta = 1.
  EXPECT_GT(cyl.physical.moment_limit / sph.physical.moment_limit,
            cyl.normalised_pitch / sph.normalised_pitch);
  // ... and it holds the offset bar at a lower grip force, by the oracle's factor (the bound of
  // scenario_pivot_test.cpp).
  const double predicted = oracle_pivot_onset(models::FingertipShape::hemicylinder) /
                           oracle_pivot_onset(models::FingertipShape::hemisphere);
  const double measured = *cyl.pivot_force.measured / *sph.pivot_force.measured;
  EXPECT_NEAR(measured / predicted, 1.0, 0.006);
}

void check_TorqueFigureMeasuredPointsLieOnTheModelCurves() {
  const sim::PlotPanel& panel = compare_result().torque_figure.panels.at(0);
  // Model (the fingertips' surface, the ellipse) and measured for each shape, then the other
  // surface's model curves.
  ASSERT_EQ(panel.series.size(), 6u);
  for (int shape = 0; shape < 2; ++shape) {
    const sim::PlotSeries& model = panel.series[2 * shape];
    const sim::PlotSeries& measured = panel.series[2 * shape + 1];
    ASSERT_EQ(measured.points.size(), 3u);
    // The model curve is the oracle's ellipse: one patch carrying half the weight and half the
    // pair's moment is on it.
    const oracle::Fingertip fingertip = oracle_fingertip(
        compare_options(sim::Scenario::pivot, compare_result().shapes[shape].shape));
    const double W = oracle_weight_of(sim::Scenario::pivot);
    for (std::size_t i = 1; i < model.points.size(); i += 7) {
      const auto [N, moment] = model.points[i];
      if (0.5 * W >= fingertip.mu * N) continue;  // below the release onset: no moment is held
      EXPECT_NEAR(oracle::ellipse_level(oracle::patch_at(fingertip, N), 0.5 * W, 0.5 * moment), 1.0, 1e-6)
          << model.title << " at N = " << N;
    }
    for (const auto& [N, moment] : measured.points) {
      // Interpolate the model curve at the measured grip force (it is smooth and sampled
      // densely: interpolation error well below the 1 % of the pivot onsets).
      for (std::size_t i = 1; i < model.points.size(); ++i) {
        if (model.points[i][0] < N) continue;
        const auto& a = model.points[i - 1];
        const auto& b = model.points[i];
        const double on_curve = a[1] + (b[1] - a[1]) * (N - a[0]) / (b[0] - a[0]);
        // The moment held at the measured onset force against the capacity there: within 2 %
        // (pivot onsets are within 1 % in N; the capacity grows like N^(1 + gamma)).
        EXPECT_NEAR(moment / on_curve, 1.0, 0.02) << measured.title << " at N = " << N;
        break;
      }
    }
  }
}

void check_SlipAngleMeasuredPointsLieOnTheModelCurves() {
  const sim::CompareResult& r = compare_result();
  const sim::PlotPanel& panel = r.angle_figure.panels.at(0);
  ASSERT_EQ(panel.series.size(), 6u);
  for (int shape = 0; shape < 2; ++shape) {
    const sim::ShapeComparison& s = r.shapes[shape];
    const sim::PlotSeries& measured = panel.series[2 * shape + 1];
    ASSERT_EQ(measured.points.size(), 3u) << measured.title;
    for (const auto& [e_mm, degrees] : measured.points) {
      const auto predicted = oracle::wrist_rotate_onset_angle(
          oracle_fingertip(compare_options(sim::Scenario::wrist_rotate, s.shape)),
          oracle_weight_of(sim::Scenario::wrist_rotate), 1e-3 * e_mm, r.options.grip_force);
      ASSERT_TRUE(predicted);
      // The bound of scenario_wrist_rotate_test.cpp (measured here: within 0.6 %).
      EXPECT_NEAR(degrees * std::numbers::pi / 180.0 / *predicted, 1.0, 0.015)
          << measured.title << " at e = " << e_mm << " mm";
    }
  }
}

// The integrated surface's torque curve, checked from its definition by integration: at each
// plotted (N, moment of the pair), one patch carrying half of each (the weight along the
// hemicylinder's axis: the gripper holds the bar with that axis vertical) is on the surface.
void check_IntegratedTorqueCurveLiesOnTheIntegratedSurface() {
  const sim::CompareResult& r = compare_result();
  const sim::PlotPanel& panel = r.torque_figure.panels.at(0);
  ASSERT_EQ(panel.series.size(), 6u);
  const double W = oracle_weight_of(sim::Scenario::pivot);
  for (int shape = 0; shape < 2; ++shape) {
    const sim::ShapeComparison& s = r.shapes[shape];
    const sim::PlotSeries& curve = panel.series[4 + shape];
    EXPECT_NE(curve.title.find("integrated"), std::string::npos) << curve.title;
    ASSERT_GE(curve.points.size(), 30u);
    const oracle::Fingertip fingertip = oracle_fingertip(compare_options(sim::Scenario::pivot, s.shape));
    for (std::size_t i = 1; i < curve.points.size(); i += 7) {
      const auto [N, moment] = curve.points[i];
      EXPECT_NEAR(oracle::integrated_level(oracle::patch_at(fingertip, N), 0.5 * W, 0.0, 0.5 * moment), 1.0, 1e-6)
          << curve.title << " at N = " << N;
    }
  }
}

// One test, so that ctest (a process per test) runs the 20 simulations once.
TEST(Compare, TableAndFiguresAgreeWithTheModels) {
  {
    SCOPED_TRACE("OnsetsAgreeWithTheModels");
    check_OnsetsAgreeWithTheModels();
  }
  {
    SCOPED_TRACE("NativeColumnIsBulletsOwnFriction");
    check_NativeColumnIsBulletsOwnFriction();
  }
  {
    SCOPED_TRACE("NormalisedAndPhysicalComparisonsComeFromTheModels");
    check_NormalisedAndPhysicalComparisonsComeFromTheModels();
  }
  {
    SCOPED_TRACE("TorqueFigureMeasuredPointsLieOnTheModelCurves");
    check_TorqueFigureMeasuredPointsLieOnTheModelCurves();
  }
  {
    SCOPED_TRACE("SlipAngleMeasuredPointsLieOnTheModelCurves");
    check_SlipAngleMeasuredPointsLieOnTheModelCurves();
  }
  {
    SCOPED_TRACE("IntegratedTorqueCurveLiesOnTheIntegratedSurface");
    check_IntegratedTorqueCurveLiesOnTheIntegratedSurface();
  }
}

// The text and the progress (--table-only: the table's twelve simulations are enough to see both;
// Compare.TableAndFiguresAgreeWithTheModels runs all twenty).
TEST(CompareCli, WritesTheTableWithProgressOnStderr) {
  const CliResult r = run_softfinger({"compare", "--table-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("release: grip force at slip"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Normalised comparison"), std::string::npos);
  EXPECT_NE(r.out.find("Physical comparison"), std::string::npos);
  EXPECT_NE(r.out.find("cyl native"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12 simulations in"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("compare: 12/12"), std::string::npos) << r.err;
}

// The simulations run on several threads; each is deterministic, so the result is the same on
// one thread (the table's six simulations, without the figures' extra offsets and natives).
TEST(Compare, ResultDoesNotDependOnTheNumberOfThreads) {
  sim::CompareOptions o;
  o.urdf_dir = SOFTFINGER_URDF_DIR;
  o.pivot_offsets.clear();
  o.wrist_offsets.clear();
  o.native_columns = false;
  o.jobs = 1;
  nlohmann::json one = sim::compare_json(sim::run_compare(o));
  o.jobs = 3;
  nlohmann::json three = sim::compare_json(sim::run_compare(o));
  EXPECT_EQ(one.at("simulations"), 6);
  one.erase("wall_s");
  three.erase("wall_s");
  EXPECT_EQ(one, three);
}

// With the fingertips on the integrated surface every onset is measured against that surface's
// prediction (measured: release -0.11 %, pivot -0.19 % and 0.00 %, wrist-rotate +0.37 % and
// +0.57 %), and the ellipse's stands next to it. The rows are the table's, so --table-only: its
// twelve simulations, without the figures' other offsets.
TEST(CompareCli, OnTheIntegratedSurface) {
  const CliResult r =
      run_softfinger({"compare", "--limit-surface", "integrated", "--table-only", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("simulations"), 12);
  int ratios = 0;
  for (const auto& [shape, rows] : j.at("shapes").items()) {
    EXPECT_EQ(rows.at("fingertip").at("limit_surface"), "integrated") << shape;
    for (const auto& [name, row] : rows.items())
      if (row.is_object() && row.contains("ratio") && row.at("ratio").is_number()) {
        ++ratios;
        EXPECT_NEAR(row.at("ratio").get<double>(), 1.0, 0.01) << shape << " " << name;
        EXPECT_EQ(row.at("predicted"), row.at("predicted_integrated")) << shape << " " << name;
        EXPECT_TRUE(row.at("predicted_ellipse").is_number()) << shape << " " << name;
      }
  }
  EXPECT_EQ(ratios, 6);
}

TEST(CompareCli, RefusesBadArguments) {
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--offset", "-0.01"}, {"--iterations", "0"}, {"--joint-coupling", "maybe"},
        {"--limit-surface", "paraboloid"},
        {"--jobs", "-1"}, {"--grip-force", "21"}, {"--grip-force", "1e9"}}) {
    std::vector<std::string> args = {"compare"};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliResult r = run_softfinger(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0];
    ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find(bad[0]), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("compare: 1/"), std::string::npos) << "refused only after simulating";
  }
}

// The settings before the joint coupling (100 iterations, patches solved alone) stay within 1 %
// of the model too (measured: release +0.00 % and -0.01 %, pivot -0.28 % and -0.57 %,
// wrist-rotate -0.19 % and -0.47 %), and the JSON says what it ran with. The table's rows only,
// as above.
TEST(CompareCli, AtHundredIterationsWithoutTheJointCoupling) {
  const CliResult r = run_softfinger(
      {"compare", "--iterations", "100", "--joint-coupling", "off", "--table-only", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("solver").at("iterations"), 100);
  EXPECT_FALSE(j.at("solver").at("joint_coupling").get<bool>());
  int ratios = 0;
  for (const auto& [shape, rows] : j.at("shapes").items())
    for (const auto& [name, row] : rows.items())
      if (row.is_object() && row.contains("ratio") && row.at("ratio").is_number()) {
        ++ratios;
        EXPECT_NEAR(row.at("ratio").get<double>(), 1.0, 0.01) << shape << " " << name;
      }
  EXPECT_EQ(ratios, 6);
}

}  // namespace
}  // namespace softfinger::test
