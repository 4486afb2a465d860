// `softfinger sweep` and its spec (sweep.hpp): expansion, bad specs refused before any trial,
// rows the same whatever the number of threads, resume after a kill, and each row the same as
// `softfinger simulate` gives for its trial.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::test {
namespace {

using ::testing::HasSubstr;

std::filesystem::path write(const TemporaryDirectory& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path path = dir.path() / name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A CSV with its last column (wall_s) and a JSON lines file with its wall times removed: what
// must not depend on the number of threads.
std::string csv_without_wall_times(const std::string& csv) {
  std::string out;
  for (const std::string& line : lines_of(csv)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}
std::string jsonl_without_wall_times(const std::string& jsonl) {
  std::string out;
  for (const std::string& line : lines_of(jsonl)) {
    nlohmann::json row = nlohmann::json::parse(line);
    row.erase("wall_s");
    row["result"].erase("wall_s");
    out += row.dump() + "\n";
  }
  return out;
}

TEST(SweepSpec, ExpandsTheGridInAxisOrderWithGripForceFastest) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "grid.yaml", R"(name: a grid
scenario: pivot
fingertip: [hemicylinder, hemisphere]
offset: {from: 0.01, to: 0.03, count: 3}
grip_force: [20, 18]
k: inf
)");
  const sim::SweepSpec s = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR);
  ASSERT_EQ(s.trials.size(), 12u);  // 2 fingertips x 3 offsets x 2 forces
  EXPECT_EQ(s.trials[0].inputs, nlohmann::json::parse(
                                    R"({"scenario":"pivot","fingertip":"hemicylinder","offset":0.01,"grip_force":20,"k":"inf"})"));
  EXPECT_EQ(*s.trials[1].options.grip_force, 18.0);
  EXPECT_EQ(*s.trials[2].options.offset, 0.02);
  EXPECT_EQ(s.trials[6].options.shape, models::FingertipShape::hemisphere);
  EXPECT_EQ(*s.trials[11].options.offset, 0.03);
  EXPECT_TRUE(std::isinf(*s.trials[0].options.k));
  for (long i = 0; i < 12; ++i) EXPECT_EQ(s.trials[static_cast<std::size_t>(i)].index, i);
}

TEST(SweepSpec, JsonAndYamlAndAListOfGrids) {
  TemporaryDirectory dir;
  const auto json = write(dir, "list.json", R"({"scenario": "hold", "fingertip": "hemisphere",
    "trials": [{"grip_force": [2, 3]}, {"scenario": "release", "friction": "native", "iterations": 20}]})");
  const auto yaml = write(dir, "list.yml", R"(scenario: hold
fingertip: hemisphere
trials:
  - grip_force: [2, 3]
  - {scenario: release, friction: native, iterations: 20}
)");
  const sim::SweepSpec a = sim::read_sweep_spec(json, SOFTFINGER_URDF_DIR);
  const sim::SweepSpec b = sim::read_sweep_spec(yaml, SOFTFINGER_URDF_DIR);
  ASSERT_EQ(a.trials.size(), 3u);
  ASSERT_EQ(b.trials.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(a.trials[i].inputs, b.trials[i].inputs) << i;
  EXPECT_EQ(a.trials[2].options.scenario, sim::Scenario::release);
  EXPECT_EQ(a.trials[2].options.friction, plugin::ContactFriction::native);
  EXPECT_EQ(a.trials[2].options.solver_iterations, 20);
  EXPECT_FALSE(a.trials[2].options.grip_force.has_value());
}

// The README's example, as shipped.
TEST(SweepSpec, TheShippedExampleReads) {
  const std::filesystem::path example =
      std::filesystem::path(SOFTFINGER_URDF_DIR).parent_path() / "docs" / "examples" / "pivot_sweep.yaml";
  const sim::SweepSpec s = sim::read_sweep_spec(example, SOFTFINGER_URDF_DIR);
  EXPECT_EQ(s.trials.size(), 12u);
  EXPECT_NO_THROW(sim::check_sweep(s));
}

struct BadSpec {
  const char* name;
  const char* text;
  std::vector<const char*> expected;  // in the one line on stderr
};

class SweepBadSpec : public ::testing::TestWithParam<BadSpec> {};

// Exit 2 and one line naming the key or value, before any trial runs: no output is written.
TEST_P(SweepBadSpec, IsRefusedBeforeAnyTrialWithOneLine) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "bad.yaml", GetParam().text);
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bad.yaml"));
  for (const char* part : GetParam().expected) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.jsonl"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepBadSpec,
    ::testing::Values(
        BadSpec{"unknown_key", "scenario: hold\nfingertip: hemisphere\ngrip_forse: 3\n", {"grip_forse", "unknown key"}},
        BadSpec{"empty_list", "scenario: hold\nfingertip: []\n", {"fingertip", "an empty list"}},
        BadSpec{"empty_range", "scenario: hold\nfingertip: hemisphere\nmu: {from: 0.5, to: 1, count: 0}\n",
                {"mu", "an empty range"}},
        BadSpec{"grip_force_above_the_limit", "scenario: hold\nfingertip: hemisphere\ngrip_force: [5, 25]\n",
                {"trial 1", "grip_force", "<= 20"}},
        BadSpec{"negative_mu", "scenario: hold\nfingertip: hemisphere\nmu: -1\n", {"trial 0", "--mu"}},
        BadSpec{"unknown_scenario", "scenario: squeeze\nfingertip: hemisphere\n", {"scenario", "squeeze"}},
        BadSpec{"missing_fingertip", "scenario: hold\n", {"fingertip", "required"}},
        BadSpec{"text_for_a_number", "scenario: hold\nfingertip: hemisphere\nmass: heavy\n", {"mass", "a number"}},
        BadSpec{"dt_too_large", "scenario: hold\nfingertip: hemisphere\ndt: 0.1\n", {"dt", "0.02"}},
        BadSpec{"not_yaml", "scenario: [hold\n", {"not YAML"}},
        BadSpec{"not_utf8_name", "scenario: hold\nfingertip: hemi\xd2sphere\n", {"fingertip", "unknown shape"}},
        BadSpec{"too_many_trials",
                "scenario: hold\nfingertip: hemisphere\nmu: {from: 0.1, to: 1, count: 100}\n"
                "trials: [{mass: {from: 0.1, to: 1, count: 1000}}, {grip_force: [2, 3]}]\n",
                {"100200 trials", "more than 100000"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Sweep, MissingSpecIsNamed) {
  const CliResult r = run_softfinger({"sweep", "--spec", "/nonexistent/spec.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/spec.yaml"));
}

constexpr const char* kHoldSweep = R"(scenario: hold
fingertip: [hemicylinder, hemisphere]
grip_force: [2, 3.5, 5]
)";

// The same rows, byte for byte apart from the wall times, on one thread and on two; each row is
// the run `softfinger simulate` makes of its trial.
TEST(Sweep, RowsDoNotDependOnTheNumberOfThreadsAndMatchSimulate) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "hold.yaml", kHoldSweep);
  const auto sweep = [&](const char* output, const char* jobs) {
    return run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / output).string(), "--jobs", jobs});
  };
  const CliResult one = sweep("one", "1");
  const CliResult two = sweep("two", "2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_THAT(one.out, HasSubstr("6 trials (6 run, 0 already done)"));
  const std::string csv = read_whole_file(dir.path() / "one.csv");
  EXPECT_EQ(csv_without_wall_times(csv), csv_without_wall_times(read_whole_file(dir.path() / "two.csv")));
  const std::string jsonl = read_whole_file(dir.path() / "one.jsonl");
  EXPECT_EQ(jsonl_without_wall_times(jsonl), jsonl_without_wall_times(read_whole_file(dir.path() / "two.jsonl")));

  const std::vector<std::string> rows = lines_of(csv);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0], sim::sweep_csv_header().substr(0, sim::sweep_csv_header().size() - 1));
  // Trial 4: the hemisphere at 3.5 N, as simulate runs it.
  const nlohmann::json row = nlohmann::json::parse(lines_of(jsonl)[4]);
  EXPECT_EQ(row["trial"], 4);
  EXPECT_EQ(row["fingertip"], "hemisphere");
  EXPECT_EQ(row["grip_force"], 3.5);
  const CliResult simulate = run_softfinger(
      {"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--grip-force", "3.5", "--format", "json"});
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  nlohmann::json alone = nlohmann::json::parse(simulate.out), in_sweep = row["result"];
  alone.erase("wall_s");
  in_sweep.erase("wall_s");
  EXPECT_EQ(in_sweep, alone);
  EXPECT_EQ(row["predicted"], alone["predicted"]["utilisation"]);
  EXPECT_EQ(row["measured"], alone["measured"]["utilisation"]);
  EXPECT_EQ(row["ratio"], alone["ratio"]);
}

// A run killed after some rows (the last one half written) resumes: the whole rows are kept and
// not run again, the half row is dropped and its trial run, and the outputs end as a full run's.
TEST(Sweep, ResumesAfterAKillLeavingHalfARow) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "hold.yaml", kHoldSweep);
  const std::string full = (dir.path() / "full").string(), resumed = (dir.path() / "resumed").string();
  ASSERT_EQ(run_softfinger({"sweep", "--spec", spec.string(), "--output", full, "--jobs", "2", "--quiet"}).exit_code, 0);
  const std::vector<std::string> rows = lines_of(read_whole_file(full + ".jsonl"));
  ASSERT_EQ(rows.size(), 6u);
  {
    std::ofstream killed(resumed + ".jsonl");
    killed << rows[0] << "\n" << rows[3] << "\n" << rows[4].substr(0, rows[4].size() / 2);
  }
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", resumed, "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("6 trials (4 run, 2 already done)"));
  EXPECT_THAT(r.err, HasSubstr("2 of 6 trials already done"));
  EXPECT_EQ(jsonl_without_wall_times(read_whole_file(resumed + ".jsonl")),
            jsonl_without_wall_times(read_whole_file(full + ".jsonl")));
  EXPECT_EQ(csv_without_wall_times(read_whole_file(resumed + ".csv")),
            csv_without_wall_times(read_whole_file(full + ".csv")));
  // The kept rows are the ones written before, wall times and all.
  EXPECT_EQ(lines_of(read_whole_file(resumed + ".jsonl"))[0], rows[0]);
  EXPECT_EQ(lines_of(read_whole_file(resumed + ".jsonl"))[3], rows[3]);
}

TEST(Sweep, RefusesAnOutputWrittenByAnotherSpec) {
  TemporaryDirectory dir;
  const auto first = write(dir, "first.yaml", "scenario: hold\nfingertip: hemisphere\ngrip_force: 2\n");
  const auto second = write(dir, "second.yaml", "scenario: hold\nfingertip: hemisphere\ngrip_force: 3\n");
  const std::string out = (dir.path() / "out").string();
  ASSERT_EQ(run_softfinger({"sweep", "--spec", first.string(), "--output", out, "--quiet"}).exit_code, 0);
  const std::string before = read_whole_file(out + ".jsonl");
  const CliResult r = run_softfinger({"sweep", "--spec", second.string(), "--output", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("another spec"));
  EXPECT_EQ(read_whole_file(out + ".jsonl"), before);
}

TEST(Sweep, ProgressShowsTheCountRateAndTimeLeft) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "hold.yaml", "scenario: hold\nfingertip: hemisphere\ngrip_force: [2, 3]\n");
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / "p").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::ContainsRegex(R"(\[2/2\] [0-9.]+ trials/s, [0-9]+ s left)"));
}

}  // namespace
}  // namespace softfinger::test
