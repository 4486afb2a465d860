// `softfinger sweep` and its spec (sweep.hpp): expansion, bad specs refused before any trial,
// rows the same whatever the number of threads, resume after a kill, and each row the same as
// `softfinger simulate` gives for its trial.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "sweep_output.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::test {
namespace {

using ::testing::HasSubstr;

// draw_grasp_perturbation({1, 1, 7}, 0): the first three draws of std::mt19937_64 seeded with
// std::seed_seq{7, 0, 0, 0}, mapped as sweep.hpp says; computed again, from the standard's text of
// both algorithms, by a Python program of its own.
constexpr double kPinnedShiftX = -0.5104883714341953;
constexpr double kPinnedShiftZ = 0.10656979643256348;
constexpr double kPinnedAngle = -0.3716816122682425;

std::filesystem::path write(const TemporaryDirectory& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path path = dir.path() / name;
  std::ofstream(path) << text;
  return path;
}

// A simulation's JSON report without its wall time, the one value two runs of it differ in.
nlohmann::json without_wall_time(nlohmann::json report) {
  report.erase("wall_s");
  return report;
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
        BadSpec{"missing_object_file", "scenario: hold\nfingertip: hemisphere\nobject: [box, nowhere/box.urdf]\n",
                {"trial 1", "object: ", "nowhere/box.urdf", "no such file"}},
        BadSpec{"object_file_not_an_object",
                "scenario: hold\nfingertip: hemisphere\nobject: " SOFTFINGER_TEST_DATA_DIR "/urdf/malformed.urdf\n",
                {"object: ", "malformed.urdf", "malformed XML"}},
        BadSpec{"not_utf8_name", "scenario: hold\nfingertip: hemi\xd2sphere\n", {"fingertip", "unknown shape"}},
        BadSpec{"perturbation_unknown_key",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.001, sed: 7}\n",
                {"perturbation.sed", "unknown key", "position, angle, seed"}},
        BadSpec{"perturbation_negative_position",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: -0.001, seed: 7}\n",
                {"perturbation.position", "from 0", "-0.001"}},
        BadSpec{"perturbation_angle_above_45",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {angle: 60, seed: 7}\n",
                {"perturbation.angle", "to 45"}},
        BadSpec{"perturbation_text_for_a_number",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {angle: five, seed: 7}\n",
                {"perturbation.angle", "a number"}},
        BadSpec{"perturbation_seed_not_whole",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.001, seed: 7.5}\n",
                {"perturbation.seed", "whole number", "7.5"}},
        BadSpec{"perturbation_seed_negative",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.001, seed: -1}\n",
                {"perturbation.seed", "whole number"}},
        BadSpec{"perturbation_seed_missing", "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.001}\n",
                {"perturbation.seed", "required"}},
        BadSpec{"perturbation_not_a_mapping", "scenario: hold\nfingertip: hemisphere\nperturbation: 0.002\n",
                {"perturbation", "a mapping"}},
        BadSpec{"perturbation_in_a_grid_unknown_key",
                "scenario: hold\nfingertip: hemisphere\ntrials: [{grip_force: 2}, {perturbation: {seed: 1, turn: 3}}]\n",
                {"perturbation.turn", "unknown key"}},
        BadSpec{"samples_without_perturbation", "scenario: hold\nfingertip: hemisphere\nsamples: 3\n",
                {"samples", "needs a perturbation"}},
        BadSpec{"samples_zero",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.001, seed: 1}\nsamples: 0\n",
                {"samples", "from 1"}},
        // The box's grip point may move 15 mm along x: draws up to 30 mm take it off the face.
        BadSpec{"perturbation_off_the_face",
                "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.03, seed: 7}\nsamples: 8\n",
                {"trial ", "--grasp-shift-x", "at least 0.01 m inside"}},
        BadSpec{"perturbation_turn_in_lift", "scenario: lift\nfingertip: hemisphere\nperturbation: {angle: 2, seed: 7}\n",
                {"trial 0", "--grasp-angle", "lift"}},
        BadSpec{"too_many_trials",
                "scenario: hold\nfingertip: hemisphere\nmu: {from: 0.1, to: 1, count: 100}\n"
                "trials: [{mass: {from: 0.1, to: 1, count: 1000}}, {grip_force: [2, 3]}]\n",
                {"100200 trials", "more than 100000"}}),
    [](const auto& info) { return std::string(info.param.name); });

// An object file in a spec is relative to the spec's folder; its trial is simulate's run of the
// same file, and its row names the file.
TEST(Sweep, AnObjectFileIsRelativeToTheSpecsFolder) {
  TemporaryDirectory dir;
  write(dir, "my_box.urdf", read_whole_file(std::filesystem::path(SOFTFINGER_URDF_DIR) / "box.urdf"));
  const auto spec = write(dir, "objects.yaml", "scenario: release\nfingertip: hemisphere\nobject: [box, my_box.urdf]\n");
  const sim::SweepSpec s = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR);
  ASSERT_EQ(s.trials.size(), 2u);
  ASSERT_TRUE(s.trials[1].options.object.has_value());
  EXPECT_EQ(s.trials[1].options.object->file(), dir.path() / "my_box.urdf");
  EXPECT_EQ(s.trials[1].inputs["object"], "my_box.urdf");  // as the spec gives it

  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> jsonl = lines_of(read_whole_file(dir.path() / "objects.jsonl"));
  ASSERT_EQ(jsonl.size(), 2u);
  const nlohmann::json builtin = nlohmann::json::parse(jsonl[0]), file = nlohmann::json::parse(jsonl[1]);
  const std::string path = (dir.path() / "my_box.urdf").string();
  EXPECT_EQ(file["object"], path);
  EXPECT_EQ(file["result"]["object"]["name"], path);
  EXPECT_THAT(lines_of(read_whole_file(dir.path() / "objects.csv"))[2], HasSubstr("," + path + ","));
  // The same box: the same prediction and onset as the built-in.
  EXPECT_EQ(file["predicted"], builtin["predicted"]);
  EXPECT_EQ(file["measured"], builtin["measured"]);
  const CliResult simulate = run_softfinger(
      {"simulate", "--scenario", "release", "--fingertip", "hemisphere", "--object", path, "--format", "json"});
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_EQ(without_wall_time(file["result"]), without_wall_time(nlohmann::json::parse(simulate.out)));
}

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
  const nlohmann::json alone = without_wall_time(nlohmann::json::parse(simulate.out));
  EXPECT_EQ(without_wall_time(row["result"]), alone);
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

// ---- Perturbed grasps ----

// 3 draws of a hold (about 0.3 s each).
constexpr const char* kPerturbedSweep = R"(scenario: hold
fingertip: hemisphere
grip_force: 4
perturbation: {position: 0.003, angle: 5, seed: 7}
samples: 3
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the text");
  return text.replace(at, from.size(), to);
}

// Each trial's perturbation is drawn from the seed and the trial's index only: the same seed gives
// the same draws (also in a shard, which makes only its own trials), another seed others; each
// within its bounds, and the draws are the generator's as pinned here.
TEST(SweepPerturbation, TrialsDrawFromTheSeedAndTheirIndexAlone) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "seven.yaml", kPerturbedSweep);
  const sim::SweepSpec a = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR);
  const sim::SweepSpec again = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR);
  const sim::SweepSpec other =
      sim::read_sweep_spec(write(dir, "eight.yaml", replaced(kPerturbedSweep, "seed: 7", "seed: 8")), SOFTFINGER_URDF_DIR);
  const sim::SweepSpec second = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR, sim::SweepShard{2, 2});
  ASSERT_EQ(a.trials.size(), 3u);
  ASSERT_EQ(other.trials.size(), 3u);
  ASSERT_EQ(second.trials.size(), 1u);
  const sim::SweepPerturbation bounds{0.003, 5.0, 7};
  for (std::size_t i = 0; i < 3; ++i) {
    const sim::GraspPerturbation& drawn = a.trials[i].options.grasp;
    EXPECT_EQ(drawn, again.trials[i].options.grasp) << i;
    EXPECT_EQ(drawn, sim::draw_grasp_perturbation(bounds, static_cast<long>(i))) << i;
    EXPECT_NE(drawn, other.trials[i].options.grasp) << i;
    EXPECT_NE(drawn.shift_x, other.trials[i].options.grasp.shift_x) << i;
    EXPECT_NE(drawn.angle_deg, other.trials[i].options.grasp.angle_deg) << i;
    for (const double shift : {drawn.shift_x, drawn.shift_z}) {
      EXPECT_GE(shift, -0.003);
      EXPECT_LE(shift, 0.003);
    }
    EXPECT_GE(drawn.angle_deg, -5.0);
    EXPECT_LE(drawn.angle_deg, 5.0);
    EXPECT_EQ(a.trials[i].inputs["sample"], i);
    EXPECT_EQ(a.trials[i].inputs["perturbation"], nlohmann::json::parse(R"({"position": 0.003, "angle": 5, "seed": 7})"));
  }
  EXPECT_NE(a.trials[0].options.grasp, a.trials[1].options.grasp);
  EXPECT_EQ(second.trials[0].index, 1);
  EXPECT_EQ(second.trials[0].options.grasp, a.trials[1].options.grasp);

  // Pinned: std::mt19937_64 and std::seed_seq are the standard's to the bit and the mapping to
  // reals is the library's own, so these hold on every standard library; a change of either
  // changes every perturbed sweep's rows.
  const sim::GraspPerturbation pinned = sim::draw_grasp_perturbation({1.0, 1.0, 7}, 0);
  std::printf("draw (1, 1, seed 7), trial 0: %.17g %.17g %.17g\n", pinned.shift_x, pinned.shift_z, pinned.angle_deg);
  EXPECT_EQ(pinned.shift_x, kPinnedShiftX);
  EXPECT_EQ(pinned.shift_z, kPinnedShiftZ);
  EXPECT_EQ(pinned.angle_deg, kPinnedAngle);
  // A bound of 0 draws exactly 0, the others as before (every draw is made, in its order).
  const sim::GraspPerturbation unturned = sim::draw_grasp_perturbation({1.0, 0.0, 7}, 0);
  EXPECT_EQ(unturned.shift_x, pinned.shift_x);
  EXPECT_EQ(unturned.angle_deg, 0.0);
  EXPECT_FALSE(std::signbit(unturned.angle_deg));

  // Over many trials the draws fill [-1, 1).
  double lowest = 1.0, highest = -1.0;
  for (long trial = 0; trial < 2000; ++trial) {
    const sim::GraspPerturbation d = sim::draw_grasp_perturbation({1.0, 1.0, 123}, trial);
    for (const double v : {d.shift_x, d.shift_z, d.angle_deg}) {
      ASSERT_GE(v, -1.0);
      ASSERT_LT(v, 1.0);
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
    }
  }
  EXPECT_LT(lowest, -0.99);
  EXPECT_GT(highest, 0.99);
}

// The rows of a perturbed sweep are the same bytes (apart from the wall times) on one thread, on
// two and as two shards merged; each holds its draw as inputs, and is simulate's run of it.
TEST(SweepPerturbation, RowsAreTheSameWhateverTheThreadsOrShards) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "p.yaml", kPerturbedSweep);
  const auto sweep = [&](std::vector<std::string> extra) {
    std::vector<std::string> arguments{"sweep", "--spec", spec.string(), "--quiet"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const CliResult r = run_softfinger(arguments);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  sweep({"--output", (dir.path() / "one").string(), "--jobs", "1"});
  sweep({"--output", (dir.path() / "two").string(), "--jobs", "2"});
  std::filesystem::create_directory(dir.path() / "shards");
  for (const char* shard : {"1/2", "2/2"}) sweep({"--output", (dir.path() / "shards" / "p").string(), "--shard", shard});
  sweep({"--output", (dir.path() / "merged").string(), "--merge", (dir.path() / "shards").string()});
  for (const bool csv : {true, false}) {
    const std::string extension = csv ? ".csv" : ".jsonl";
    const std::string one = bytes_without_wall_times(read_whole_file(dir.path() / ("one" + extension)), csv);
    EXPECT_EQ(lines_of(one).size(), csv ? 4u : 3u);
    EXPECT_EQ(bytes_without_wall_times(read_whole_file(dir.path() / ("two" + extension)), csv), one) << extension;
    EXPECT_EQ(bytes_without_wall_times(read_whole_file(dir.path() / ("merged" + extension)), csv), one) << extension;
  }
  const std::vector<std::string> csv = lines_of(read_whole_file(dir.path() / "one.csv"));
  EXPECT_THAT(csv[0], HasSubstr(",grip_force,grasp_shift_x,grasp_shift_z,grasp_angle_deg,quantity,"));
  const std::vector<std::string> jsonl = lines_of(read_whole_file(dir.path() / "one.jsonl"));
  for (std::size_t i = 0; i < jsonl.size(); ++i) {
    const nlohmann::json row = nlohmann::json::parse(jsonl[i]);
    const sim::GraspPerturbation drawn = sim::draw_grasp_perturbation({0.003, 5.0, 7}, static_cast<long>(i));
    EXPECT_EQ(row["grasp_shift_x"].get<double>(), drawn.shift_x);
    EXPECT_EQ(row["grasp_shift_z"].get<double>(), drawn.shift_z);
    EXPECT_EQ(row["grasp_angle_deg"].get<double>(), drawn.angle_deg);
    EXPECT_EQ(row["result"]["grasp"]["shift_x"].get<double>(), drawn.shift_x);
    EXPECT_THAT(csv[i + 1], HasSubstr("," + sim::exact_number(drawn.shift_x) + "," + sim::exact_number(drawn.shift_z) +
                                      "," + sim::exact_number(drawn.angle_deg) + ",utilisation,"));
  }
  // Trial 2 is simulate's run of its draw.
  const nlohmann::json row = nlohmann::json::parse(jsonl[2]);
  const CliResult simulate = run_softfinger(
      {"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--grip-force", "4",
       "--grasp-shift-x=" + sim::exact_number(row["grasp_shift_x"].get<double>()),
       "--grasp-shift-z=" + sim::exact_number(row["grasp_shift_z"].get<double>()),
       "--grasp-angle=" + sim::exact_number(row["grasp_angle_deg"].get<double>()), "--format", "json"});
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_EQ(without_wall_time(row["result"]), without_wall_time(nlohmann::json::parse(simulate.out)));
}

// A row whose draw is not the spec's (another generator wrote it) is not resumed as the trial's.
TEST(SweepPerturbation, ARowWithAnotherDrawIsNotResumed) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "p.yaml", "scenario: hold\nfingertip: hemisphere\nperturbation: {position: 0.002, seed: 3}\n");
  const std::string out = (dir.path() / "out").string();
  ASSERT_EQ(run_softfinger({"sweep", "--spec", spec.string(), "--output", out, "--quiet"}).exit_code, 0);
  nlohmann::json row = nlohmann::json::parse(lines_of(read_whole_file(out + ".jsonl"))[0]);
  row["grasp_shift_x"] = 0.001;
  std::ofstream(out + ".jsonl") << row.dump() << "\n";
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("another spec"));
}

// The shipped example of a perturbed sweep reads and checks.
TEST(SweepPerturbation, TheShippedExampleReads) {
  const std::filesystem::path example = std::filesystem::path(SOFTFINGER_URDF_DIR).parent_path() / "docs" /
                                        "examples" / "perturbed_pivot_sweep.yaml";
  const sim::SweepSpec s = sim::read_sweep_spec(example, SOFTFINGER_URDF_DIR);
  EXPECT_EQ(s.trials.size(), 16u);
  EXPECT_NO_THROW(sim::check_sweep(s));
}

// ---- Shards, merge and Slurm ----

// 8 cheap trials (hold, about 0.2 s each), for the shard, merge and Slurm tests.
constexpr const char* kShardSweep = R"(scenario: hold
fingertip: [hemicylinder, hemisphere]
grip_force: [2, 3, 4, 5]
)";

std::vector<long> trials_in(const std::filesystem::path& jsonl) {
  std::vector<long> trials;
  for (const std::string& line : lines_of(read_whole_file(jsonl)))
    trials.push_back(nlohmann::json::parse(line)["trial"].get<long>());
  return trials;
}

TEST(SweepShard, ParsesIOfNAndSplitsTheTrialsRoundRobin) {
  const sim::SweepShard shard = sim::parse_sweep_shard("2/3", "--shard");
  EXPECT_EQ(shard.number, 2);
  EXPECT_EQ(shard.count, 3);
  EXPECT_EQ(shard.text(), "2/3");
  EXPECT_EQ(sim::sweep_shard_prefix("out/big", shard), "out/big.shard-2-of-3");

  TemporaryDirectory dir;
  const sim::SweepSpec spec = sim::read_sweep_spec(write(dir, "s.yaml", kShardSweep), SOFTFINGER_URDF_DIR);
  ASSERT_EQ(spec.trials.size(), 8u);
  EXPECT_EQ(spec.total_trials, 8);
  std::vector<int> seen(8, 0);
  for (long number = 1; number <= 3; ++number) {
    const sim::SweepSpec part = sim::read_sweep_spec(dir.path() / "s.yaml", SOFTFINGER_URDF_DIR, sim::SweepShard{number, 3});
    EXPECT_EQ(part.total_trials, 8);
    for (const sim::SweepTrial& trial : part.trials) {
      EXPECT_EQ(trial.index % 3, number - 1);
      EXPECT_EQ(trial.inputs, spec.trials[static_cast<std::size_t>(trial.index)].inputs);
      EXPECT_EQ(trial.options.grip_force, spec.trials[static_cast<std::size_t>(trial.index)].options.grip_force);
      ++seen[static_cast<std::size_t>(trial.index)];
    }
  }
  EXPECT_EQ(seen, std::vector<int>(8, 1));  // every trial in exactly one shard
  const sim::SweepSpec second = sim::read_sweep_spec(dir.path() / "s.yaml", SOFTFINGER_URDF_DIR, sim::SweepShard{2, 3});
  ASSERT_EQ(second.trials.size(), 3u);
  EXPECT_EQ(second.trials[2].index, 7);  // 1, 4, 7
  EXPECT_EQ(sim::read_sweep_spec(dir.path() / "s.yaml", SOFTFINGER_URDF_DIR, sim::SweepShard{1, 1}).trials.size(), 8u);
}

// A shard's trials are made and checked, the others' only counted: a value out of range in
// another shard's trial is that shard's to report (--slurm checks every trial).
TEST(SweepShard, ChecksOnlyItsOwnTrials) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", "scenario: hold\nfingertip: hemisphere\nmu: [0.8, -1]\n");
  EXPECT_THROW(sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR), std::invalid_argument);
  EXPECT_THROW(sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR, sim::SweepShard{2, 2}), std::invalid_argument);
  const sim::SweepSpec first = sim::read_sweep_spec(spec, SOFTFINGER_URDF_DIR, sim::SweepShard{1, 2});
  ASSERT_EQ(first.trials.size(), 1u);
  EXPECT_EQ(first.total_trials, 2);
}

class SweepBadShard : public ::testing::TestWithParam<const char*> {};

// Exit 2, one line naming --shard, before any trial runs.
TEST_P(SweepBadShard, IsRefusedWithOneLine) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  const CliResult r =
      run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / "out").string(), "--shard", GetParam()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--shard"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "s.yaml") << "written: " << entry.path();
}

INSTANTIATE_TEST_SUITE_P(Cases, SweepBadShard,
                         ::testing::Values("0/4", "5/4", "1/0", "4", "x/4", "1/", "/4", "-1/4", "1/4/2", "1.5/4",
                                           " 1/4", "9999999999/4"));

// The shards, each run on its own, hold each trial once, in the shard of its index modulo N; a
// killed shard resumes its own trials only; the merge writes the bytes a local run writes, apart
// from the wall times.
TEST(Sweep, ShardsMergeIntoTheBytesOfALocalRun) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  std::filesystem::create_directory(dir.path() / "shards");
  const std::string shards = (dir.path() / "shards" / "s").string();
  const auto shard_run = [&](const std::string& shard) {
    return run_softfinger({"sweep", "--spec", spec.string(), "--output", shards, "--shard", shard, "--quiet"});
  };
  for (int number = 1; number <= 3; ++number) {
    const std::string shard = std::to_string(number) + "/3";
    const CliResult r = shard_run(shard);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string prefix = shards + ".shard-" + std::to_string(number) + "-of-3";
    EXPECT_THAT(r.out, HasSubstr("shard " + shard + ": " + (number < 3 ? "3" : "2") + " of 8 trials (")) << r.out;
    EXPECT_THAT(r.out, HasSubstr(prefix + ".csv, " + prefix + ".jsonl"));
    const std::vector<long> trials = trials_in(prefix + ".jsonl");
    ASSERT_FALSE(trials.empty());
    for (const long trial : trials) EXPECT_EQ(trial % 3, number - 1) << prefix;
    EXPECT_EQ(lines_of(read_whole_file(prefix + ".csv")).size(), trials.size() + 1);
  }
  // Shard 2/3 killed after one row and half of the next: rerun, it runs only the rest of its own.
  const std::string second = shards + ".shard-2-of-3.jsonl";
  const std::vector<std::string> rows = lines_of(read_whole_file(second));
  ASSERT_EQ(rows.size(), 3u);
  std::ofstream(second) << rows[0] << "\n" << rows[1].substr(0, rows[1].size() / 2);
  const CliResult resumed = shard_run("2/3");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr("shard 2/3: 3 of 8 trials (2 run, 1 already done)"));
  EXPECT_EQ(lines_of(read_whole_file(second))[0], rows[0]);

  const std::string merged = (dir.path() / "merged").string(), local = (dir.path() / "local").string();
  const CliResult merge = run_softfinger(
      {"sweep", "--spec", spec.string(), "--output", merged, "--merge", (dir.path() / "shards").string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_THAT(merge.out, HasSubstr("8 trials from 3 shards"));
  const CliResult whole = run_softfinger({"sweep", "--spec", spec.string(), "--output", local, "--jobs", "2", "--quiet"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  for (const bool csv : {true, false}) {
    const std::string extension = csv ? ".csv" : ".jsonl";
    const std::string merged_bytes = read_whole_file(merged + extension);
    EXPECT_EQ(lines_of(merged_bytes).size(), csv ? 9u : 8u);
    EXPECT_EQ(bytes_without_wall_times(merged_bytes, csv), bytes_without_wall_times(read_whole_file(local + extension), csv))
        << extension;
  }
}

// Shard outputs written here, split by trial modulo N as the shards write them, of rows of a
// local run (`simulated`) or of rows made up for each trial (for the merge's checks, which need
// no simulation).
class ShardFolder {
 public:
  explicit ShardFolder(bool simulated = false) {
    spec_ = write(dir_, "s.yaml", kShardSweep);
    if (simulated) {
      const CliResult r = run_softfinger({"sweep", "--spec", spec_.string(), "--output", local(), "--jobs", "2", "--quiet"});
      if (r.exit_code != 0) throw std::runtime_error("the local run failed: " + r.err);
      rows_ = lines_of(read_whole_file(local() + ".jsonl"));
    } else {
      for (const sim::SweepTrial& trial : sim::read_sweep_spec(spec_, SOFTFINGER_URDF_DIR).trials) {
        sim::SweepRow row;
        row.trial = trial.index;
        row.inputs = trial.inputs;
        row.result = {{"made", "up"}};
        rows_.push_back(sim::sweep_row_json(row).dump());
      }
    }
    std::filesystem::create_directory(shards());
  }
  // Writes NAME.shard-I-of-N.jsonl with the rows of the trials `trials` (all of shard I if empty).
  void write_shard(long number, long count, std::vector<long> trials = {}, const std::string& name = "s") const {
    if (trials.empty())
      for (long t = number - 1; t < static_cast<long>(rows_.size()); t += count) trials.push_back(t);
    std::ofstream out(shards() / (name + ".shard-" + std::to_string(number) + "-of-" + std::to_string(count) + ".jsonl"));
    for (const long t : trials) out << rows_[static_cast<std::size_t>(t)] << "\n";
  }
  CliResult merge(const std::filesystem::path& spec = {}) const {
    return run_softfinger({"sweep", "--spec", (spec.empty() ? spec_ : spec).string(), "--output", merged(), "--merge",
                           shards().string()});
  }
  // Every row in trial order: what a merge of all of them writes.
  std::string all_rows() const {
    std::string text;
    for (const std::string& row : rows_) text += row + "\n";
    return text;
  }
  std::filesystem::path shards() const { return dir_.path() / "shards"; }
  std::string local() const { return (dir_.path() / "local").string(); }
  std::string merged() const { return (dir_.path() / "merged").string(); }
  const TemporaryDirectory& dir() const { return dir_; }

 private:
  TemporaryDirectory dir_;
  std::filesystem::path spec_;
  std::vector<std::string> rows_;
};

// Rows split into shards and merged are the local run's files again, wall times and all: the merge
// writes rows exactly as a run does.
TEST(SweepMerge, OfALocalRunsRowsIsThatRunByteForByte) {
  const ShardFolder folder(true);
  for (long number = 1; number <= 4; ++number) folder.write_shard(number, 4);
  std::ofstream(folder.shards() / "s.shard-1-of-4.csv") << "not read\n";  // the CSVs are not read
  std::ofstream(folder.shards() / "notes.txt") << "other files are left alone\n";
  const CliResult r = folder.merge();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("8 trials from 4 shards, 0 slipped: " + folder.merged() + ".csv, " + folder.merged() + ".jsonl"));
  EXPECT_EQ(read_whole_file(folder.merged() + ".jsonl"), read_whole_file(folder.local() + ".jsonl"));
  EXPECT_EQ(read_whole_file(folder.merged() + ".csv"), read_whole_file(folder.local() + ".csv"));
}

// A half written last line (a killed shard) is no row: its trial is reported missing.
TEST(SweepMerge, NamesTheMissingTrialsAndTheirShards) {
  const ShardFolder folder;
  folder.write_shard(1, 4);
  folder.write_shard(2, 4, {1});  // trial 5 missing
  folder.write_shard(3, 4);
  folder.write_shard(4, 4, {3});  // trial 7 half written
  std::ofstream(folder.shards() / "s.shard-4-of-4.jsonl", std::ios::app) << "{\"trial\": 7, \"inp";
  const CliResult r = folder.merge();
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--merge: " + folder.shards().string() + ": 2 of 8 trials missing: 5, 7 (shard 2/4, 4/4;"));
  EXPECT_FALSE(std::filesystem::exists(folder.merged() + ".jsonl"));
  EXPECT_FALSE(std::filesystem::exists(folder.merged() + ".csv"));
}

struct BadMerge {
  const char* name;
  std::function<void(const ShardFolder&)> prepare;
  std::vector<std::string> expected;  // in the one line on stderr
};

void PrintTo(const BadMerge& bad, std::ostream* out) { *out << bad.name; }

class SweepBadMerge : public ::testing::TestWithParam<BadMerge> {};

TEST_P(SweepBadMerge, IsRefusedWithOneLineAndWritesNothing) {
  const ShardFolder folder;
  GetParam().prepare(folder);
  const CliResult r = folder.merge();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--merge: "));
  for (const std::string& part : GetParam().expected) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_FALSE(std::filesystem::exists(folder.merged() + ".jsonl"));
  EXPECT_FALSE(std::filesystem::exists(folder.merged() + ".csv"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepBadMerge,
    ::testing::Values(
        BadMerge{"no_shards", [](const ShardFolder&) {}, {"holds no shard outputs"}},
        BadMerge{"not_a_folder",
                 [](const ShardFolder& f) { std::filesystem::remove(f.shards()); },
                 {"shards: not a folder"}},
        BadMerge{"a_shard_missing",
                 [](const ShardFolder& f) {
                   f.write_shard(1, 4);
                   f.write_shard(2, 4);
                   f.write_shard(4, 4);
                 },
                 {"shard 3/4 missing (no s.shard-3-of-4.jsonl)"}},
        BadMerge{"two_shard_counts",
                 [](const ShardFolder& f) {
                   for (long i = 1; i <= 2; ++i) f.write_shard(i, 2);
                   for (long i = 1; i <= 4; ++i) f.write_shard(i, 4);
                 },
                 {"shards of runs in 2 and 4 shards"}},
        BadMerge{"a_row_in_the_wrong_shard",
                 [](const ShardFolder& f) {
                   f.write_shard(1, 2, {0, 2, 4, 6, 3});
                   f.write_shard(2, 2, {1, 5, 7});
                 },
                 {"s.shard-1-of-2.jsonl: trial 3 is one of shard 2/2's, not of 1/2's"}},
        BadMerge{"a_row_twice",
                 [](const ShardFolder& f) {
                   f.write_shard(1, 2, {0, 2, 4, 6});
                   f.write_shard(2, 2, {1, 3, 5, 3, 7});
                 },
                 {"s.shard-2-of-2.jsonl: holds trial 3 twice"}},
        BadMerge{"shards_of_several_sweeps_none_the_outputs",
                 [](const ShardFolder& f) {
                   f.write_shard(1, 1, {}, "a");
                   f.write_shard(1, 1, {}, "b");
                 },
                 {"several sweeps (\"a\", \"b\"), none named \"merged\""}}),
    [](const auto& info) { return std::string(info.param.name); });

// The rows are checked against the spec given with --merge.
TEST(SweepMerge, RefusesTheShardsOfAnotherSpec) {
  const ShardFolder folder;
  for (long number = 1; number <= 2; ++number) folder.write_shard(number, 2);
  const auto other = write(folder.dir(), "other.yaml", "scenario: hold\nfingertip: hemisphere\ngrip_force: [2, 3]\n");
  const CliResult r = folder.merge(other);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("s.shard-1-of-2.jsonl: holds rows of another spec (trial 0 "));
  EXPECT_FALSE(std::filesystem::exists(folder.merged() + ".jsonl"));
}

// The merge picks the shards named as its --output among several sweeps' shards, and the only
// sweep's shards whatever their name.
TEST(SweepMerge, FindsTheShardsByTheOutputsNameOrTheOnlyOnes) {
  const ShardFolder folder;
  folder.write_shard(1, 1, {}, "merged");
  folder.write_shard(1, 2, {0}, "other");
  const CliResult named = folder.merge();
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(read_whole_file(folder.merged() + ".jsonl"), folder.all_rows());
  std::filesystem::remove(folder.shards() / "merged.shard-1-of-1.jsonl");
  std::filesystem::remove(folder.shards() / "other.shard-1-of-2.jsonl");
  std::filesystem::remove(folder.merged() + ".jsonl");
  folder.write_shard(1, 2, {}, "anything");
  folder.write_shard(2, 2, {}, "anything");
  const CliResult only = folder.merge();
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_THAT(only.out, HasSubstr("8 trials from 2 shards"));
  EXPECT_EQ(read_whole_file(folder.merged() + ".jsonl"), folder.all_rows());
}

std::string sbatch_line(const std::string& script, const std::string& option) {
  for (const std::string& line : lines_of(script))
    if (line.starts_with("#SBATCH " + option + "=")) return line.substr(std::string("#SBATCH ").size());
  return "";
}

// --slurm writes the array job and the merge job, each calling this softfinger by its absolute
// path with absolute paths; it runs no trial.
TEST(SweepSlurm, WritesAnArrayJobOfTheShardsAndAMergeJob) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / "big").string(),
                                      "--slurm", "--shards", "3", "--time", "0:10:00", "--mem", "500M",
                                      "--cpus-per-task", "2", "--partition", "debug"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::filesystem::path folder = dir.path() / "big.slurm";
  EXPECT_THAT(r.out, HasSubstr("wrote " + (folder / "shards.sbatch").string() + " (3 shards of 8 trials)"));
  EXPECT_THAT(r.out, HasSubstr("sbatch --dependency=afterok:$(sbatch --parsable"));
  const std::string program = "'" + std::filesystem::canonical(SOFTFINGER_EXE).string() + "'";

  const std::string shards = read_whole_file(folder / "shards.sbatch");
  EXPECT_TRUE(shards.starts_with("#!/bin/bash\n"));
  EXPECT_EQ(sbatch_line(shards, "--array"), "--array=1-3");
  EXPECT_EQ(sbatch_line(shards, "--time"), "--time=0:10:00");
  EXPECT_EQ(sbatch_line(shards, "--mem"), "--mem=500M");
  EXPECT_EQ(sbatch_line(shards, "--cpus-per-task"), "--cpus-per-task=2");
  EXPECT_EQ(sbatch_line(shards, "--partition"), "--partition=debug");
  EXPECT_EQ(sbatch_line(shards, "--account"), "");
  EXPECT_EQ(sbatch_line(shards, "--output"), "--output=" + (folder / "big.shard-").string() + "%a-of-3.%A.log");
  EXPECT_EQ(lines_of(shards).back(), "exec " + program + " sweep --spec '" + spec.string() + "' --output '" +
                                         (folder / "big").string() +
                                         "' --shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs 2");

  const std::string merge = read_whole_file(folder / "merge.sbatch");
  EXPECT_EQ(sbatch_line(merge, "--array"), "");
  EXPECT_EQ(sbatch_line(merge, "--time"), "--time=0:10:00");
  EXPECT_EQ(sbatch_line(merge, "--cpus-per-task"), "--cpus-per-task=1");
  EXPECT_EQ(sbatch_line(merge, "--output"), "--output=" + (folder / "big.merge.").string() + "%j.log");
  EXPECT_EQ(lines_of(merge).back(), "exec " + program + " sweep --spec '" + spec.string() + "' --output '" +
                                        (dir.path() / "big").string() + "' --merge '" + folder.string() + "'");
  for (const char* script : {"shards.sbatch", "merge.sbatch"})
    EXPECT_NE(std::filesystem::status(folder / script).permissions() & std::filesystem::perms::owner_exec,
              std::filesystem::perms::none);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "big.csv"));
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    EXPECT_THAT(entry.path().filename().string(), ::testing::EndsWith(".sbatch"));
}

// The defaults, and a path that sbatch needs quoted and escaped.
TEST(SweepSlurm, DefaultsAndAPathWithABlankAndAPercent) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  std::filesystem::create_directory(dir.path() / "my runs");
  const CliResult r = run_softfinger(
      {"sweep", "--spec", spec.string(), "--output", (dir.path() / "my runs" / "100%").string(), "--slurm", "--shards", "8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::filesystem::path folder = dir.path() / "my runs" / "100%.slurm";
  const std::string shards = read_whole_file(folder / "shards.sbatch");
  EXPECT_EQ(sbatch_line(shards, "--array"), "--array=1-8");
  EXPECT_EQ(sbatch_line(shards, "--time"), "--time=1:00:00");
  EXPECT_EQ(sbatch_line(shards, "--mem"), "--mem=2G");
  EXPECT_EQ(sbatch_line(shards, "--cpus-per-task"), "--cpus-per-task=1");
  EXPECT_EQ(sbatch_line(shards, "--partition"), "");
  EXPECT_EQ(sbatch_line(shards, "--job-name"), "--job-name=softfinger-100_");
  EXPECT_EQ(sbatch_line(shards, "--output"), "--output=\"" + (dir.path() / "my runs" / "100%%.slurm" / "100%%.shard-").string() +
                                                 "%a-of-8.%A.log\"");
  EXPECT_THAT(lines_of(shards).back(), HasSubstr(" --output '" + (folder / "100%").string() + "' --shard"));
}

struct BadSlurm {
  const char* name;
  std::vector<std::string> arguments;
  std::vector<std::string> expected;  // in the one line on stderr
};

void PrintTo(const BadSlurm& bad, std::ostream* out) { *out << bad.name; }

class SweepBadSlurm : public ::testing::TestWithParam<BadSlurm> {};

// Exit 2, one line naming the option, nothing written and nothing run.
TEST_P(SweepBadSlurm, IsRefusedWithOneLine) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  std::vector<std::string> arguments{"sweep", "--spec", spec.string()};
  const std::vector<std::string>& given = GetParam().arguments;
  if (std::find(given.begin(), given.end(), "--output") == given.end())
    arguments.insert(arguments.end(), {"--output", (dir.path() / "out").string()});
  arguments.insert(arguments.end(), given.begin(), given.end());
  const CliResult r = run_softfinger(arguments, {{"PATH", "/nonexistent"}});  // no sbatch to call
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  for (const std::string& part : GetParam().expected) EXPECT_THAT(r.err, HasSubstr(part));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "s.yaml") << "written: " << entry.path();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepBadSlurm,
    ::testing::Values(
        BadSlurm{"no_shards", {"--slurm"}, {"--slurm requires --shards"}},
        BadSlurm{"zero_shards", {"--slurm", "--shards", "0"}, {"--shards"}},
        BadSlurm{"more_shards_than_trials", {"--slurm", "--shards", "9"}, {"--shards: more shards (9) than trials (8)"}},
        BadSlurm{"bad_time", {"--slurm", "--shards", "2", "--time", "1 hour"}, {"--time: expected Slurm's time limit"}},
        BadSlurm{"bad_time_text", {"--slurm", "--shards", "2", "--time", "1:00:00\n#SBATCH --x"}, {"--time"}},
        BadSlurm{"bad_memory", {"--slurm", "--shards", "2", "--mem", "2GB"}, {"--mem: expected Slurm's memory"}},
        BadSlurm{"zero_cpus", {"--slurm", "--shards", "2", "--cpus-per-task", "0"}, {"--cpus-per-task"}},
        BadSlurm{"bad_partition", {"--slurm", "--shards", "2", "--partition", "a b"}, {"--partition"}},
        BadSlurm{"bad_account", {"--slurm", "--shards", "2", "--account", "x;y"}, {"--account"}},
        BadSlurm{"jobs_with_slurm", {"--slurm", "--shards", "2", "--jobs", "2"}, {"--slurm", "--jobs"}},
        BadSlurm{"submit_without_slurm", {"--submit"}, {"--submit requires --slurm"}},
        BadSlurm{"shards_without_slurm", {"--shards", "2"}, {"--shards requires --slurm"}},
        BadSlurm{"time_without_slurm", {"--time", "1:00"}, {"--time requires --slurm"}},
        BadSlurm{"shard_and_slurm", {"--slurm", "--shards", "2", "--shard", "1/2"}, {"--shard", "--slurm"}},
        BadSlurm{"shard_and_merge", {"--shard", "1/2", "--merge", "x"}, {"--shard", "--merge"}},
        BadSlurm{"merge_and_jobs", {"--merge", "x", "--jobs", "2"}, {"--merge", "--jobs"}},
        BadSlurm{"a_quote_in_the_path", {"--slurm", "--shards", "2", "--output", "/tmp/a\"b"},
                 {"--output", "double quote"}}),
    [](const auto& info) { return std::string(info.param.name); });

// A stand-in for sbatch on PATH: records its arguments, one call a line, and answers as
// `sbatch --parsable` does, or fails as sbatch does.
std::filesystem::path fake_sbatch(const TemporaryDirectory& dir, const std::string& body) {
  std::filesystem::create_directory(dir.path() / "bin");
  const std::filesystem::path program = dir.path() / "bin" / "sbatch";
  std::ofstream(program) << "#!/bin/sh\necho \"$@\" >> '" << (dir.path() / "sbatch.calls").string() << "'\n" << body;
  std::filesystem::permissions(program, std::filesystem::perms::owner_all);
  return dir.path() / "bin";
}

std::map<std::string, std::string> path_with(const std::filesystem::path& folder) {
  const char* path = std::getenv("PATH");
  return {{"PATH", folder.string() + ":" + (path != nullptr ? path : "/usr/bin:/bin")}};
}

// --submit submits the array, then the merge after it (afterok on the array's id), and says both ids.
TEST(SweepSlurm, SubmitsTheArrayThenTheMergeAfterIt) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  const auto bin = fake_sbatch(dir, "if [ $# -eq 2 ]; then echo 41; else echo '42;cluster'; fi\n");
  const CliResult r = run_softfinger({"sweep", "--spec", spec.string(), "--output", (dir.path() / "big").string(),
                                      "--slurm", "--shards", "2", "--submit"},
                                     path_with(bin));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::filesystem::path folder = dir.path() / "big.slurm";
  EXPECT_THAT(r.out, HasSubstr("submitted array job 41 (2 shards of 8 trials, " + (folder / "shards.sbatch").string() +
                               ") and merge job 42 after it"));
  const std::vector<std::string> calls = lines_of(read_whole_file(dir.path() / "sbatch.calls"));
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0], "--parsable " + (folder / "shards.sbatch").string());
  EXPECT_EQ(calls[1], "--parsable --dependency=afterok:41 " + (folder / "merge.sbatch").string());
}

TEST(SweepSlurm, ASubmissionThatFailsSaysWhySbatchRefused) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  const auto bin =
      fake_sbatch(dir, "echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2\nexit 1\n");
  const std::vector<std::string> arguments{"sweep",  "--spec",   spec.string(), "--output", (dir.path() / "big").string(),
                                           "--slurm", "--shards", "2",           "--submit"};
  const CliResult refused = run_softfinger(arguments, path_with(bin));
  EXPECT_EQ(refused.exit_code, 1);
  ASSERT_EQ(refused.error_lines().size(), 1u) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("shards.sbatch: exit code 1: sbatch: error: Batch job submission failed: Invalid partition"));

  const CliResult missing = run_softfinger(arguments, {{"PATH", "/nonexistent"}});
  EXPECT_EQ(missing.exit_code, 1);
  ASSERT_EQ(missing.error_lines().size(), 1u) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("sbatch: cannot run it"));
  EXPECT_THAT(missing.err, HasSubstr("on PATH"));
}

// A folder holding the shards of a run in another count is refused: a merge could not join them.
TEST(SweepSlurm, RefusesAnotherShardCountThanTheShardsAlreadyThere) {
  TemporaryDirectory dir;
  const auto spec = write(dir, "s.yaml", kShardSweep);
  std::filesystem::create_directory(dir.path() / "big.slurm");
  std::ofstream(dir.path() / "big.slurm" / "big.shard-1-of-3.jsonl") << "";
  const std::vector<std::string> base{"sweep", "--spec", spec.string(), "--output", (dir.path() / "big").string(), "--slurm", "--shards"};
  std::vector<std::string> four = base, three = base;
  four.push_back("4");
  three.push_back("3");
  const CliResult r = run_softfinger(four);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--shards: " + (dir.path() / "big.slurm").string() + " holds the shards of a run in 3 shards"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "big.slurm" / "shards.sbatch"));
  EXPECT_EQ(run_softfinger(three).exit_code, 0);
}

}  // namespace
}  // namespace softfinger::test
