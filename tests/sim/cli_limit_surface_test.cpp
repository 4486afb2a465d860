// `softfinger limit-surface`: JSON and CSV contracts, points equal to the library's, the COR
// at infinity written as "inf", and the ellipse column equal to ellipse_moment(lambda, ft).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/cli_runner.hpp"
#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/cli_format.hpp"

namespace {

using nlohmann::json;
using softfinger::sim::number_from_json;
using softfinger::test::run_softfinger;
namespace models = softfinger::models;

// 17 significant digits in JSON and CSV: the command and the library agree to the last bit.
constexpr double kSameValue = 1e-12;

json limit_surface_json(std::vector<std::string> args) {
  args.insert(args.begin(), "limit-surface");
  args.insert(args.end(), {"--format", "json"});
  const auto result = run_softfinger(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  return json::parse(result.out);
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliLimitSurface, JsonHasEveryKeyWithItsType) {
  const json j = limit_surface_json(
      {"--shape", "hemicylinder", "--k", "2", "--beta", "1.5", "--axis", "y", "--points", "9"});
  EXPECT_EQ(j.at("shape"), "hemicylinder");
  EXPECT_EQ(j.at("axis"), "y");
  for (const char* key : {"k", "beta", "lambda", "area_ni", "area_ellipse", "max_radial_gap_pct"}) {
    EXPECT_TRUE(j.at(key).is_number()) << key;
  }
  ASSERT_TRUE(j.at("points").is_array());
  ASSERT_EQ(j.at("points").size(), 9u);
  for (const json& p : j.at("points")) {
    EXPECT_EQ(p.size(), 4u);
    for (const char* key : {"ft", "mz", "mz_ellipse"}) EXPECT_TRUE(p.at(key).is_number()) << key;
    EXPECT_TRUE(p.at("d").is_number() || p.at("d") == "inf") << p.dump();
  }
}

TEST(CliLimitSurface, CurveEqualsTheLibraryCurveFromCentreToInfinity) {
  const json j = limit_surface_json(
      {"--shape", "hemicylinder", "--k", "4", "--beta", "2", "--axis", "x", "--points", "12"});
  const auto surface = models::LimitSurface::rectangle(4.0, 2.0);
  const auto curve = surface.curve(models::CorAxis::x, 12);
  const auto summary = surface.summary(models::CorAxis::x);
  ASSERT_EQ(j.at("points").size(), curve.size());
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const json& p = j["points"][i];
    EXPECT_EQ(number_from_json(p.at("d")), curve[i].d);
    EXPECT_NEAR(p.at("ft").get<double>(), curve[i].ft, kSameValue);
    EXPECT_NEAR(p.at("mz").get<double>(), curve[i].mz, kSameValue);
    EXPECT_NEAR(p.at("mz_ellipse").get<double>(),
                models::ellipse_moment(summary.lambda, curve[i].ft), kSameValue);
  }
  EXPECT_EQ(j["points"][0].at("d").get<double>(), 0.0);
  EXPECT_EQ(j["points"].back().at("d"), "inf") << "the curve ends at pure translation";
  EXPECT_NEAR(j.at("lambda").get<double>(), surface.pitch(), kSameValue);
  EXPECT_NEAR(j.at("area_ni").get<double>(), summary.area_ni, kSameValue);
  EXPECT_NEAR(j.at("area_ellipse").get<double>(), summary.area_ellipse, kSameValue);
  EXPECT_NEAR(j.at("max_radial_gap_pct").get<double>(), summary.max_radial_gap_pct, kSameValue);
}

TEST(CliLimitSurface, CorListGivesOnePointPerDistanceInOrder) {
  const json j = limit_surface_json(
      {"--shape", "hemisphere", "--k", "2", "--cor", "0", "0.25", "1", "3.5", "inf"});
  const auto surface = models::LimitSurface::disc(2.0);
  const std::vector<double> distances{0, 0.25, 1, 3.5, INFINITY};
  ASSERT_EQ(j.at("points").size(), distances.size());
  EXPECT_TRUE(j.at("beta").is_null()) << "no aspect ratio for the disc";
  for (std::size_t i = 0; i < distances.size(); ++i) {
    const auto expected = surface.point(models::CorAxis::x, distances[i]);
    EXPECT_EQ(number_from_json(j["points"][i].at("d")), distances[i]);
    EXPECT_NEAR(j["points"][i].at("ft").get<double>(), expected.ft, kSameValue);
    EXPECT_NEAR(j["points"][i].at("mz").get<double>(), expected.mz, kSameValue);
  }
  // Both ends of the curve: pure rotation gives (0, lambda), pure translation (1, 0). The
  // library converges to 1e-10 relative; 1e-9 checks the ends, not the rounding.
  EXPECT_NEAR(j["points"][0].at("ft").get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["points"][0].at("mz").get<double>(), j.at("lambda").get<double>(), 1e-9);
  EXPECT_NEAR(j["points"][4].at("ft").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["points"][4].at("mz").get<double>(), 0.0, 1e-9);
}

TEST(CliLimitSurface, CsvHasHeaderAndDefaultSixtyFiveRows) {
  const auto result = run_softfinger({"limit-surface", "--shape", "hemicylinder", "--k", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto rows = csv_rows(result.out);
  ASSERT_EQ(rows.size(), 1u + 65u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"d", "ft", "mz", "mz_ellipse"}));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 4u) << "row " << i;
    for (const std::string& cell : rows[i]) {
      std::size_t used = 0;
      const double value = std::stod(cell, &used);
      EXPECT_EQ(used, cell.size()) << cell;
      EXPECT_FALSE(std::isnan(value)) << "row " << i;
    }
  }
  EXPECT_EQ(rows.back()[0], "inf");
  EXPECT_EQ(rows[1][0], "0");
}

TEST(CliLimitSurface, CsvAndJsonCarryTheSameNumbers) {
  const std::vector<std::string> args{"limit-surface", "--shape", "hemicylinder", "--k", "3",
                                      "--axis",        "y",       "--cor",        "0.1", "2"};
  const auto csv = run_softfinger(args);
  auto json_args = args;
  json_args.insert(json_args.end(), {"--format", "json"});
  const auto json_run = run_softfinger(json_args);
  ASSERT_EQ(csv.exit_code, 0);
  ASSERT_EQ(json_run.exit_code, 0);
  const auto rows = csv_rows(csv.out);
  const json j = json::parse(json_run.out);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::stod(rows[i + 1][1]), j["points"][i]["ft"].get<double>());
    EXPECT_EQ(std::stod(rows[i + 1][2]), j["points"][i]["mz"].get<double>());
  }
}

TEST(CliLimitSurface, EllipsePointsEqualTheLibrarysAlongBothAxes) {
  const models::EllipticalLimitSurface surface(2.0, 0.5);
  for (const char* axis_name : {"x", "y"}) {
    const json j = limit_surface_json({"--shape", "ellipse", "--k", "2", "--aspect", "0.5",
                                       "--axis", axis_name, "--cor", "0", "0.3", "inf"});
    EXPECT_EQ(j.at("shape"), "ellipse");
    EXPECT_EQ(j.at("aspect").get<double>(), 0.5);
    EXPECT_TRUE(j.at("beta").is_null());
    const models::CorAxis axis = axis_name[0] == 'x' ? models::CorAxis::x : models::CorAxis::y;
    const std::vector<double> distances{0, 0.3, INFINITY};
    ASSERT_EQ(j.at("points").size(), distances.size());
    for (std::size_t i = 0; i < distances.size(); ++i) {
      const auto expected = surface.point(axis, distances[i]);
      EXPECT_NEAR(j["points"][i].at("ft").get<double>(), expected.ft, kSameValue) << axis_name;
      EXPECT_NEAR(j["points"][i].at("mz").get<double>(), expected.mz, kSameValue) << axis_name;
    }
    EXPECT_NEAR(j.at("lambda").get<double>(), surface.pitch(), kSameValue);
    // Pure translation: the whole friction force, no moment (1e-9: the ends, not the rounding).
    EXPECT_NEAR(j["points"][2].at("ft").get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(j["points"][2].at("mz").get<double>(), 0.0, 1e-9);
  }
}

TEST(CliLimitSurface, EllipseCsvCurveRunsFromThePitchToTranslation) {
  const auto result = run_softfinger(
      {"limit-surface", "--shape", "ellipse", "--k", "2", "--aspect", "0.3", "--points", "5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto rows = csv_rows(result.out);
  ASSERT_EQ(rows.size(), 1u + 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"d", "ft", "mz", "mz_ellipse"}));
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_NEAR(std::stod(rows[1][2]), models::ellipse_pitch(2.0, 0.3), kSameValue);
  EXPECT_EQ(rows.back()[0], "inf");
  EXPECT_NEAR(std::stod(rows.back()[1]), 1.0, 1e-9);
}

TEST(CliLimitSurface, JsonIsDeterministic) {
  const std::vector<std::string> args{"limit-surface", "--shape", "hemicylinder", "--k", "2",
                                      "--beta",        "0.7",     "--points",     "20",  "--format",
                                      "json"};
  const auto first = run_softfinger(args);
  const auto second = run_softfinger(args);
  EXPECT_EQ(first.exit_code, 0);
  EXPECT_EQ(first.out, second.out);
}

}  // namespace
