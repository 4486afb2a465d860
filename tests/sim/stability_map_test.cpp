// Stability maps (stability_map.hpp, `softfinger sweep --map`): the boundary against the model
// computed here from models/ alone, the figures drawn by a recording stand-in for gnuplot with
// their panels, points and boundary, and bad map arguments refused before any trial runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "scenario_test_support.hpp"
#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/sim/stability_map.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr double kDegrees = 180.0 / std::numbers::pi;

// ---- The model, from models/ alone (not through the scenario predictions) ----

// The grip force at which a patch carrying W / 2 and W e / 2 reaches the ellipse: the hold's
// utilisation 1. Bisection on N (the level falls with N).
double hold_boundary_force(const models::FingertipDescription& fingertip, double contact_length, double weight,
                           double offset) {
  models::FingertipDescription on_ellipse = fingertip;
  on_ellipse.limit_surface = models::LimitSurfaceKind::ellipse;
  const models::SoftFingerLaw law(on_ellipse, models::PitchSource::integration);
  const auto level = [&](double force) {
    return law.patch(force, 0.5 * contact_length).surface.level(0.5 * weight, 0.5 * weight * std::abs(offset));
  };
  double low = 1e-3, high = 1e3;
  while (high - low > 1e-13 * high) {
    const double middle = 0.5 * (low + high);
    (level(middle) > 1.0 ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

// theta* on the ellipse at grip force N: sin(theta*) = m_z,max(f_t = W / 2) / (W e / 2).
std::optional<double> wrist_boundary_angle(const models::FingertipDescription& fingertip, double contact_length,
                                           double weight, double offset, double force) {
  const models::SoftFingerLaw law(fingertip, models::PitchSource::integration);
  const models::PatchLimits patch = law.patch(force, 0.5 * contact_length);
  if (0.5 * weight >= patch.force_limit()) return 0.0;
  const double sine = patch.surface.moment_at(0.5 * weight) / (0.5 * weight * offset);
  if (sine >= 1.0) return std::nullopt;
  return std::asin(sine);
}

// A trial run as the sweep runs it, with its result kept for the model's inputs.
struct RunTrial {
  sim::SweepRow row;
  sim::ScenarioResult result;
};
RunTrial run_trial(const sim::ScenarioOptions& options, long index, const nlohmann::json& inputs) {
  sim::SweepTrial trial;
  trial.index = index;
  trial.options = options;
  trial.inputs = inputs;
  RunTrial run{{}, sim::run_scenario(options)};
  run.row = sim::sweep_row(trial, run.result);
  return run;
}

const sim::PlotSeries* series_of(const sim::PlotPanel& panel, sim::SeriesStyle style) {
  for (const sim::PlotSeries& s : panel.series)
    if (s.style == style) return &s;
  return nullptr;
}

// Every trial is one point of its panel, a dot if it held and a cross if it slipped.
void expect_trial_points(const sim::PlotPanel& panel, const std::vector<RunTrial>& trials, double scale) {
  std::size_t points = 0;
  for (const RunTrial& t : trials) {
    const sim::PlotSeries* series = series_of(panel, t.row.slipped ? sim::SeriesStyle::crosses : sim::SeriesStyle::dots);
    ASSERT_NE(series, nullptr) << panel.title;
    const double value = t.row.wrist_angle_deg ? *t.row.wrist_angle_deg : scale * t.row.offset_m;
    bool found = false;
    for (const auto& p : series->points) found = found || (p[0] == t.row.grip_force_N && p[1] == value);
    EXPECT_TRUE(found) << panel.title << ": trial " << t.row.trial;
  }
  for (const sim::SeriesStyle style : {sim::SeriesStyle::dots, sim::SeriesStyle::crosses})
    if (const sim::PlotSeries* s = series_of(panel, style)) points += s->points.size();
  EXPECT_EQ(points, trials.size()) << panel.title;
}

// The offset map's boundary: for each offset e, the model's N*(e), over the trials' offsets and 0.
TEST(StabilityMap, OffsetBoundaryIsTheModelsHoldOnsetForce) {
  std::vector<RunTrial> by_shape[2];
  std::vector<sim::SweepRow> rows;
  long index = 0;
  for (int s = 0; s < 2; ++s) {
    for (const double offset : {0.005, 0.03}) {
      sim::ScenarioOptions o = scenario(sim::Scenario::hold, kShapes[s]);
      o.object = sim::GraspObject::bar;
      o.offset = offset;
      o.grip_force = 4.0;
      const nlohmann::json inputs = {{"scenario", "hold"}, {"fingertip", models::to_string(kShapes[s])},
                                     {"object", "bar"}, {"offset", offset}, {"grip_force", 4.0}};
      by_shape[s].push_back(run_trial(o, index++, inputs));
      rows.push_back(by_shape[s].back().row);
    }
  }
  const std::vector<sim::StabilityMap> maps = sim::build_stability_maps(rows);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].name.kind, sim::StabilityMapKind::offset);
  EXPECT_EQ(maps[0].name.file_stem, "stability_map_offset");  // nothing but the axes varies
  EXPECT_EQ(maps[0].name.shared, nlohmann::json({{"object", "bar"}}));
  EXPECT_EQ(maps[0].trials, 4);
  const sim::FigureSpec& figure = maps[0].figure;
  EXPECT_EQ(figure.rows, 1);
  ASSERT_EQ(figure.panels.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const sim::PlotPanel& panel = figure.panels[static_cast<std::size_t>(s)];
    EXPECT_THAT(panel.title, HasSubstr(std::string(models::to_string(kShapes[s])) + ", soft finger"));
    expect_trial_points(panel, by_shape[s], 1000.0);
    const sim::PlotSeries* boundary = series_of(panel, sim::SeriesStyle::profile);
    ASSERT_NE(boundary, nullptr);
    ASSERT_GE(boundary->points.size(), 2u);
    EXPECT_EQ(boundary->points.front()[1], 0.0);   // from e = 0 (the release force) ...
    EXPECT_NEAR(boundary->points.back()[1], 30.0, 1e-12);  // ... to the largest offset, in mm
    const sim::ScenarioResult& r = by_shape[s].front().result;
    for (const auto& [force, offset_mm] : boundary->points) {
      const double model = hold_boundary_force(r.fingertip, r.contact_length, r.mass * oracle::kGravity,
                                               offset_mm / 1000.0);
      EXPECT_NEAR(force / model, 1.0, 1e-8) << "e = " << offset_mm << " mm";
    }
    // The trials' own predictions agree with the curve: slip iff N < N*(e).
    for (const RunTrial& t : by_shape[s]) {
      const double model = hold_boundary_force(r.fingertip, r.contact_length, r.mass * oracle::kGravity, t.row.offset_m);
      EXPECT_EQ(t.row.result.at("predicted").at("slips") == 1, t.row.grip_force_N < model) << t.row.trial;
    }
  }
}

// The wrist-angle map's boundary: theta*(N) of the model from the release force to the largest
// grip force, ending at 90 degrees at the force that holds the bar level.
TEST(StabilityMap, WristAngleBoundaryIsTheModelsOnsetAngle) {
  std::vector<RunTrial> trials;
  std::vector<sim::SweepRow> rows;
  for (const double grip : {3.0, 12.0}) {
    sim::ScenarioOptions o = scenario(sim::Scenario::wrist_rotate, models::FingertipShape::hemisphere);
    o.grip_force = grip;
    o.wrist_angle_deg = 2.0;
    const nlohmann::json inputs = {
        {"scenario", "wrist-rotate"}, {"fingertip", "hemisphere"}, {"wrist_angle", 2.0}, {"grip_force", grip}};
    trials.push_back(run_trial(o, static_cast<long>(trials.size()), inputs));
    rows.push_back(trials.back().row);
  }
  const std::vector<sim::StabilityMap> maps = sim::build_stability_maps(rows);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].name.kind, sim::StabilityMapKind::wrist_angle);
  EXPECT_EQ(maps[0].name.file_stem, "stability_map_wrist_angle");
  ASSERT_EQ(maps[0].figure.panels.size(), 1u);
  const sim::PlotPanel& panel = maps[0].figure.panels[0];
  expect_trial_points(panel, trials, 1.0);
  const sim::PlotSeries* boundary = series_of(panel, sim::SeriesStyle::profile);
  ASSERT_NE(boundary, nullptr);
  ASSERT_GE(boundary->points.size(), 3u);
  const sim::ScenarioResult& r = trials.front().result;
  const double weight = r.mass * oracle::kGravity, offset = 0.02;  // the scenario's default offset
  EXPECT_NEAR(boundary->points.front()[0], r.mass * oracle::kGravity / (2.0 * r.fingertip.mu), 1e-12);
  EXPECT_NEAR(boundary->points.front()[1], 0.0, 1e-4);
  for (std::size_t i = 0; i + 1 < boundary->points.size(); ++i) {
    const auto& [force, angle] = boundary->points[i];
    const std::optional<double> model = wrist_boundary_angle(r.fingertip, r.contact_length, weight, offset, force);
    ASSERT_TRUE(model.has_value()) << force << " N";
    EXPECT_NEAR(angle, kDegrees * *model, 1e-6) << force << " N";
  }
  // 12 N holds the bar level (the hemisphere's pivot onset at 20 mm is 10.7 N): the curve ends at
  // 90 degrees, at the force where the level bar's W / 2 and W e / 2 reach the ellipse.
  const auto& [last_force, last_angle] = boundary->points.back();
  EXPECT_EQ(last_angle, 90.0);
  EXPECT_NEAR(last_force / hold_boundary_force(r.fingertip, r.contact_length, weight, offset), 1.0, 1e-8);
}

// Rows from several combinations of other inputs: a figure each, named and titled by it.
TEST(StabilityMap, OneFigurePerCombinationOfTheOtherInputs) {
  std::vector<nlohmann::json> inputs;
  for (const double mass : {0.1, 0.2})
    for (const char* shape : {"hemicylinder", "hemisphere"})
      inputs.push_back({{"scenario", "hold"}, {"fingertip", shape}, {"mass", mass}, {"offset", 0.01}, {"grip_force", 3}});
  inputs.push_back({{"scenario", "pivot"}, {"fingertip", "hemisphere"}});  // in no map
  for (const char* object : {"my objects/a.urdf", "bar"})
    inputs.push_back({{"scenario", "wrist-rotate"}, {"fingertip", "hemisphere"}, {"object", object}, {"mu", 0.5},
                      {"wrist_angle", 10}});
  inputs.push_back({{"scenario", "wrist-rotate"}, {"fingertip", "hemisphere"}, {"mu", 0.5}, {"wrist_angle", 20}});
  const std::vector<sim::StabilityMapName> names = sim::stability_map_names(inputs);
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[0].file_stem, "stability_map_offset_mass-0.1");
  EXPECT_EQ(names[1].file_stem, "stability_map_offset_mass-0.2");
  EXPECT_EQ(names[1].shared, nlohmann::json::object());  // the offset is the map's axis
  EXPECT_EQ(names[2].file_stem, "stability_map_wrist_angle_object-bar");
  EXPECT_EQ(names[3].file_stem, "stability_map_wrist_angle_object-my_objects_a.urdf");
  EXPECT_EQ(names[3].combination, nlohmann::json({{"object", "my objects/a.urdf"}}));
  EXPECT_EQ(names[3].shared, nlohmann::json({{"mu", 0.5}}));
  EXPECT_EQ(names[4].file_stem, "stability_map_wrist_angle_object-default");  // left out: the bar by default
  EXPECT_FALSE(sim::stability_map_kind({{"scenario", "wrist-rotate"}, {"fingertip", "hemisphere"}}).has_value());
}

// The README's example, as shipped: both maps, nothing else varying.
TEST(StabilityMap, TheShippedExampleReads) {
  const fs::path example = fs::path(SOFTFINGER_URDF_DIR).parent_path() / "docs" / "examples" / "stability_map.yaml";
  const sim::SweepSpec spec = sim::read_sweep_spec(example, SOFTFINGER_URDF_DIR);
  EXPECT_EQ(spec.trials.size(), 100u);
  EXPECT_NO_THROW(sim::check_sweep(spec));
  std::vector<nlohmann::json> inputs;
  for (const sim::SweepTrial& trial : spec.trials) inputs.push_back(trial.inputs);
  const std::vector<sim::StabilityMapName> names = sim::stability_map_names(inputs);
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0].file_stem, "stability_map_offset");
  EXPECT_EQ(names[1].file_stem, "stability_map_wrist_angle");
}

TEST(StabilityMap, RowsOfNoMapAreRefused) {
  sim::SweepRow pivot;
  pivot.inputs = {{"scenario", "pivot"}, {"fingertip", "hemisphere"}};
  try {
    sim::build_stability_maps({pivot});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--map"));
  }
}

// ---- `sweep --map` with a stand-in for gnuplot that records what it is given ----

// A gnuplot that copies its script's folder (the script and the series' data files) to
// record/<figure name>/ and writes a stand-in image to the output the script names.
fs::path recording_gnuplot(const fs::path& dir, const fs::path& record) {
  const fs::path tool = dir / "recording-gnuplot";
  std::ofstream(tool) << "#!/bin/sh\n"
                      << "out=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\" | head -n 1)\n"
                      << "name=$(sed -n \"1s/^# softfinger figure '\\(.*\\)'.*/\\1/p\" \"$1\")\n"
                      << "mkdir -p '" << record.string() << "'\n"
                      << "rm -rf '" << record.string() << "'/\"$name\"\n"
                      << "cp -r \"$(dirname \"$1\")\" '" << record.string() << "'/\"$name\"\n"
                      << "printf '<svg>stand-in</svg>' > \"$out\"\n";
  fs::permissions(tool, fs::perms::owner_all);
  return tool;
}

struct RecordedSeries {
  std::string title;
  std::vector<std::array<double, 2>> points;
};

// The series of panel i of a recorded figure (p<i>_s<j>.dat, the title on the first line).
std::vector<RecordedSeries> recorded_panel(const fs::path& figure, int panel) {
  std::vector<RecordedSeries> series;
  for (int j = 0;; ++j) {
    const std::string name = std::string("p").append(std::to_string(panel)).append("_s").append(std::to_string(j)) + ".dat";
    std::ifstream in(figure / name);
    if (!in) return series;
    RecordedSeries s;
    std::getline(in, s.title);
    for (double x = 0, y = 0; in >> x >> y;) s.points.push_back({x, y});
    series.push_back(std::move(s));
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

// The CSV's rows as column -> cell.
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& csv) {
  const std::vector<std::string> lines = lines_of(read_whole_file(csv));
  const std::vector<std::string> header = cells_of(lines.at(0));
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells = cells_of(lines[i]);
    cells.resize(header.size());
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

constexpr const char* kMapSpec = R"(fingertip: [hemicylinder, hemisphere]
friction: [soft, native]
trials:
  - {scenario: hold, object: bar, offset: 0.02, grip_force: [3, 12]}
  - {scenario: wrist-rotate, wrist_angle: 3, grip_force: [2, 6]}
)";

// The points of a recorded panel's held or slipped series, against the CSV's trials of its
// fingertip and friction, and its boundary.
void expect_recorded_panel(const fs::path& figure, int panel, const std::vector<std::map<std::string, std::string>>& rows,
                           const std::string& scenario, const std::string& fingertip, const std::string& friction) {
  const std::vector<RecordedSeries> series = recorded_panel(figure, panel);
  std::map<std::string, const RecordedSeries*> by_kind;
  for (const RecordedSeries& s : series) {
    if (s.title.starts_with("# held")) by_kind["held"] = &s;
    if (s.title.starts_with("# slipped")) by_kind["slipped"] = &s;
    if (s.title.starts_with("# model")) by_kind["model"] = &s;
  }
  ASSERT_TRUE(by_kind.contains("model")) << figure << " panel " << panel;
  EXPECT_GE(by_kind["model"]->points.size(), 2u);
  std::size_t trials = 0;
  for (const auto& row : rows) {
    if (row.at("scenario") != scenario || row.at("fingertip") != fingertip || row.at("friction") != friction) continue;
    ++trials;
    const double force = std::stod(row.at("grip_force"));
    const double value = scenario == "hold" ? 1000.0 * std::stod(row.at("offset")) : std::stod(row.at("wrist_angle"));
    const std::string kind = row.at("slipped") == "1" ? "slipped" : "held";
    ASSERT_TRUE(by_kind.contains(kind)) << figure << " panel " << panel << ": no " << kind << " series";
    bool found = false;
    for (const auto& p : by_kind[kind]->points)
      found = found || (std::abs(p[0] - force) < 1e-12 && std::abs(p[1] - value) < 1e-9);
    EXPECT_TRUE(found) << figure << " panel " << panel << ": trial " << row.at("trial") << " not a " << kind << " point";
  }
  EXPECT_EQ(trials, 2u);
  std::size_t points = 0;
  for (const char* kind : {"held", "slipped"})
    if (by_kind.contains(kind)) points += by_kind[kind]->points.size();
  EXPECT_EQ(points, trials) << figure << " panel " << panel;
}

// sweep --map: a figure per kind, two rows of two panels (soft over native, hemicylinder beside
// hemisphere), each with its trials as held and slipped points and the model's boundary; drawn
// again from the rows when every trial is resumed.
TEST(SweepMap, DrawsEachKindWithPanelsPointsAndBoundary) {
  TemporaryDirectory dir;
  const fs::path spec = dir.path() / "map.yaml", maps = dir.path() / "maps", record = dir.path() / "record";
  std::ofstream(spec) << kMapSpec;
  fs::create_directory(maps);
  const std::map<std::string, std::string> gnuplot{{"SOFTFINGER_GNUPLOT", recording_gnuplot(dir.path(), record).string()}};
  const std::vector<std::string> command{"sweep", "--spec", spec.string(), "--jobs", "2", "--quiet", "--map", maps.string()};
  const CliResult r = run_softfinger(command, gnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("stability map: " + (maps / "stability_map_offset.svg").string() + " (8 trials, "));
  EXPECT_THAT(r.out, HasSubstr("stability map: " + (maps / "stability_map_wrist_angle.svg").string() + " (8 trials, "));
  const auto rows = csv_rows(dir.path() / "map.csv");
  ASSERT_EQ(rows.size(), 16u);
  const std::pair<std::string, std::string> kinds[] = {{"stability_map_offset", "hold"},
                                                       {"stability_map_wrist_angle", "wrist-rotate"}};
  for (const auto& [name, scenario] : kinds) {
    EXPECT_EQ(read_whole_file(maps / (name + ".svg")), "<svg>stand-in</svg>");
    const fs::path figure = record / name;
    const std::string script = read_whole_file(figure / "figure.gp");
    EXPECT_THAT(script, HasSubstr("set multiplot layout 2,2 rowsfirst"));
    std::vector<std::string> titles;
    for (const std::string& line : lines_of(script))
      if (line.starts_with("set title ")) titles.push_back(line);
    ASSERT_EQ(titles.size(), 4u) << script;
    int panel = 0;
    for (const char* friction : {"soft", "native"}) {
      for (const char* fingertip : {"hemicylinder", "hemisphere"}) {
        EXPECT_THAT(titles[static_cast<std::size_t>(panel)],
                    HasSubstr(std::string(fingertip) + (friction == std::string("soft") ? ", soft finger" : ", Bullet's native friction")));
        expect_recorded_panel(figure, panel, rows, scenario, fingertip, friction);
        ++panel;
      }
    }
  }
  // Every row resumed: the maps are drawn again from them.
  fs::remove_all(record);
  fs::remove(maps / "stability_map_offset.svg");
  const CliResult again = run_softfinger(command, gnuplot);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("16 trials (0 run, 16 already done)"));
  EXPECT_TRUE(fs::exists(maps / "stability_map_offset.svg"));
  EXPECT_TRUE(fs::exists(record / "stability_map_offset" / "figure.gp"));
}

// The map of a merged sharded run, and a failing gnuplot that leaves the maps there as they were.
TEST(SweepMap, FromAMergeAndNotReplacedWhenGnuplotFails) {
  TemporaryDirectory dir;
  const fs::path spec = dir.path() / "hold.yaml", maps = dir.path() / "maps", record = dir.path() / "record";
  std::ofstream(spec) << "scenario: hold\nfingertip: hemisphere\nobject: bar\noffset: 0.01\ngrip_force: [2, 8]\n";
  fs::create_directories(dir.path() / "shards");
  fs::create_directory(maps);
  for (const char* shard : {"1/2", "2/2"}) {
    const CliResult r = run_softfinger(
        {"sweep", "--spec", spec.string(), "--output", (dir.path() / "shards" / "hold").string(), "--shard", shard, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::vector<std::string> merge{"sweep",   "--spec", spec.string(), "--output", (dir.path() / "hold").string(),
                                       "--merge", (dir.path() / "shards").string(), "--map", maps.string(),
                                       "--map-format", "png"};
  const CliResult merged = run_softfinger(merge, {{"SOFTFINGER_GNUPLOT", recording_gnuplot(dir.path(), record).string()}});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_THAT(merged.out, HasSubstr("2 trials from 2 shards"));
  EXPECT_EQ(read_whole_file(maps / "stability_map_offset.png"), "<svg>stand-in</svg>");
  const std::string script = read_whole_file(record / "stability_map_offset" / "figure.gp");
  EXPECT_THAT(script, HasSubstr("set terminal pngcairo"));
  EXPECT_THAT(script, HasSubstr("set multiplot layout 1,1 rowsfirst"));
  expect_recorded_panel(record / "stability_map_offset", 0, csv_rows(dir.path() / "hold.csv"), "hold",
                        "hemisphere", "soft");

  const CliResult failed = run_softfinger(merge, {{"SOFTFINGER_GNUPLOT", "/bin/false"}});
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_EQ(failed.error_lines().size(), 1u) << failed.err;
  EXPECT_EQ(read_whole_file(maps / "stability_map_offset.png"), "<svg>stand-in</svg>");
}

struct BadMap {
  const char* name;
  std::vector<std::string> arguments;  // after sweep --spec <a hold spec> --output <dir>/out
  const char* spec;                    // empty: a hold spec
  std::vector<const char*> expected;   // in the one line on stderr
};

class SweepBadMap : public ::testing::TestWithParam<BadMap> {};

// Exit 2 and one line naming the option, before any trial runs.
TEST_P(SweepBadMap, IsRefusedBeforeAnyTrial) {
  TemporaryDirectory dir;
  const fs::path spec = dir.path() / "spec.yaml";
  std::ofstream(spec) << (*GetParam().spec ? GetParam().spec : "scenario: hold\nfingertip: hemisphere\n");
  fs::create_directories(dir.path() / "maps" / "stability_map_offset.svg");  // a folder named as a map
  fs::create_directories(dir.path() / "other");
  std::vector<std::string> arguments{"sweep", "--spec", spec.string(), "--output", (dir.path() / "out").string()};
  for (const std::string& a : GetParam().arguments) {
    std::string argument = a;
    if (const std::size_t at = argument.find("DIR"); at != std::string::npos) argument.replace(at, 3, dir.path().string());
    arguments.push_back(argument);
  }
  const CliResult r = run_softfinger(arguments);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  for (const char* part : GetParam().expected) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_FALSE(fs::exists(dir.path() / "out.csv"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepBadMap,
    ::testing::Values(
        BadMap{"not_a_folder", {"--map", "DIR/nowhere"}, "", {"--map", "not a folder"}},
        BadMap{"a_map_that_is_a_folder", {"--map", "DIR/maps"}, "", {"--map", "stability_map_offset.svg"}},
        BadMap{"nothing_to_map", {"--map", "DIR/other"}, "scenario: pivot\nfingertip: hemisphere\n",
               {"--map", "no trial to map"}},
        BadMap{"wrist_rotate_without_an_angle", {"--map", "DIR/other"}, "scenario: wrist-rotate\nfingertip: hemisphere\n",
               {"--map", "wrist_angle"}},
        BadMap{"unknown_format", {"--map", "DIR/other", "--map-format", "jpg"}, "", {"--map-format"}},
        BadMap{"format_without_map", {"--map-format", "png"}, "", {"--map-format", "--map"}},
        BadMap{"map_of_a_shard", {"--map", "DIR/other", "--shard", "1/2"}, "", {"--map", "--shard"}},
        BadMap{"wrist_angle_out_of_range", {}, "scenario: wrist-rotate\nfingertip: hemisphere\nwrist_angle: [10, 95]\n",
               {"trial 1", "--wrist-angle", "0 to 90"}},
        BadMap{"wrist_angle_in_hold", {}, "scenario: hold\nfingertip: hemisphere\nwrist_angle: 10\n",
               {"--wrist-angle", "only wrist-rotate"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SimulateWristAngle, BadValuesExitTwoNamingTheOption) {
  const std::vector<std::vector<std::string>> cases{
      {"--scenario", "wrist-rotate", "--wrist-angle", "95"},
      {"--scenario", "wrist-rotate", "--wrist-angle", "-1"},
      {"--scenario", "wrist-rotate", "--wrist-angle", "nan"},
      {"--scenario", "wrist-rotate", "--wrist-angle", "steep"},
      {"--scenario", "pivot", "--wrist-angle", "10"}};
  for (std::vector<std::string> arguments : cases) {
    arguments.insert(arguments.begin(), "simulate");
    arguments.insert(arguments.end(), {"--fingertip", "hemisphere"});
    const CliResult r = run_softfinger(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments[4] << ": " << r.err;
    ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--wrist-angle")) << arguments[4];
  }
}

// --wrist-angle in the report: the held angle, the prediction's slips, the level weight direction.
TEST(SimulateWristAngle, TheReportHasTheHeldAngleAndThePredictedSlip) {
  const CliResult r = run_softfinger({"simulate", "--scenario", "wrist-rotate", "--fingertip", "hemisphere",
                                      "--grip-force", "12", "--wrist-angle", "0", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["wrist_angle_deg"], 0.0);
  EXPECT_EQ(j["predicted"]["slips"], 0.0);
  EXPECT_FALSE(j["predicted"].contains("onset_angle_rad")) << "12 N holds the bar level";
  EXPECT_EQ(j["slipped"], false);
  EXPECT_EQ(j["measured"]["final_angle_rad"], 0.0);
  EXPECT_TRUE(j.contains("weight_direction_in_patch_level"));
}

}  // namespace
}  // namespace softfinger::test
