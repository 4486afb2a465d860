// `softfinger sweep --slurm --submit` on a real Slurm: a single-node cluster of Debian's munge and
// slurm-wlm (scripts/install-deps.sh installs them), started here as child processes with a
// slurm.conf of the test's own in a temporary folder and stopped by their process ids at the end,
// also when an assertion fails (tests/sim/slurm_cluster.hpp). A 4-shard sweep submitted through
// sbatch runs as an array job, the dependent job merges the shards, and the merged outputs are
// those of a local `--jobs 2` run, byte for byte apart from the wall times.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "slurm_cluster.hpp"

namespace softfinger::test {
namespace {

using ::testing::HasSubstr;

constexpr const char* kSpec = R"(scenario: hold
fingertip: [hemicylinder, hemisphere]
grip_force: [2, 3, 4, 5]
)";

std::string job_states(const SlurmCluster& cluster, const std::string& job) {
  std::string states;
  for (const std::string& line : lines_of(cluster.run({"scontrol", "show", "job", "-o", job}).out)) {
    std::smatch state;
    if (std::regex_search(line, state, std::regex(R"(JobState=(\S+).*ExitCode=(\S+))")))
      states += state[1].str() + " " + state[2].str() + "\n";
  }
  return states;
}

TEST(SweepOnSlurm, AFourShardArrayJobAndItsMergeGiveTheRowsOfALocalRun) {
  const Clock::time_point test_begin = Clock::now();
  TemporaryDirectory dir;  // outlives the cluster, which is stopped first
  SlurmCluster cluster(dir.path());
  try {
    cluster.start();
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  std::cout << "slurm: the node idle " << cluster.startup_s() << " s after munged started\n";

  const std::filesystem::path sweep = dir.path() / "sweep";
  std::filesystem::create_directory(sweep);
  const std::filesystem::path spec = sweep / "hold.yaml";
  std::ofstream(spec) << kSpec;
  const std::string prefix = (sweep / "cluster").string();
  const Clock::time_point submit_begin = Clock::now();
  const CliResult submitted =
      run_softfinger({"sweep", "--spec", spec.string(), "--output", prefix, "--slurm", "--shards", "4", "--time",
                      "0:10:00", "--mem", "256M", "--submit"},
                     cluster.environment());
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err << cluster.logs();
  std::smatch ids;
  ASSERT_TRUE(std::regex_search(submitted.out, ids, std::regex(R"(array job (\d+) .* merge job (\d+) after it)")))
      << submitted.out;
  const std::string array_job = ids[1].str(), merge_job = ids[2].str();
  cluster.cancel_at_exit(array_job);
  cluster.cancel_at_exit(merge_job);

  // Finished: neither job in the queue any more (the time limit only stops a hung test).
  try {
    cluster.wait_until("end of the jobs", 600, [&] {
      const CliResult squeue = cluster.run({"squeue", "-h", "-j", array_job + "," + merge_job});
      return squeue.exit_code == 0 && squeue.out.empty();
    });
  } catch (const std::exception& e) {
    FAIL() << e.what() << cluster.run({"squeue"}).out;
  }
  const double jobs_s = seconds_since(submit_begin);
  EXPECT_EQ(job_states(cluster, array_job), "COMPLETED 0:0\nCOMPLETED 0:0\nCOMPLETED 0:0\nCOMPLETED 0:0\n")
      << cluster.logs();
  EXPECT_EQ(job_states(cluster, merge_job), "COMPLETED 0:0\n");

  // Each task ran its own shard's two trials, and only those.
  const std::filesystem::path folder = prefix + ".slurm";
  for (int number = 1; number <= 4; ++number) {
    const std::string shard = "cluster.shard-" + std::to_string(number) + "-of-4";
    std::vector<long> trials;
    double trials_wall_s = 0.0;
    for (const std::string& line : lines_of(read_whole_file(folder / (shard + ".jsonl")))) {
      const nlohmann::json row = nlohmann::json::parse(line);
      trials.push_back(row["trial"].get<long>());
      trials_wall_s += row["wall_s"].get<double>();
    }
    EXPECT_EQ(trials, (std::vector<long>{number - 1, number + 3})) << shard;
    const std::string log = read_whole_file(folder / (shard + "." + array_job + ".log"));
    EXPECT_THAT(log, HasSubstr("shard " + std::to_string(number) + "/4: 2 of 8 trials (2 run, 0 already done)")) << log;
    std::smatch wall;
    const bool has_wall = std::regex_search(log, wall, std::regex(R"(slipped, in ([0-9.]+) s)"));
    std::cout << "slurm: shard " << number << "/4: 2 trials, sweep " << (has_wall ? wall[1].str() : "?")
              << " s, simulations " << trials_wall_s << " s, " << 2.0 / trials_wall_s << " trials/s\n";
  }
  const std::string merge_log = read_whole_file(folder / ("cluster.merge." + merge_job + ".log"));
  EXPECT_THAT(merge_log, HasSubstr("8 trials from 4 shards")) << merge_log;
  std::cout << "slurm: submitted to merged in " << jobs_s << " s\n";

  const std::string local = (sweep / "local").string();
  const CliResult whole = run_softfinger({"sweep", "--spec", spec.string(), "--output", local, "--jobs", "2", "--quiet"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  for (const bool csv : {true, false}) {
    const std::string extension = csv ? ".csv" : ".jsonl";
    const std::string merged = read_whole_file(prefix + extension);
    EXPECT_EQ(lines_of(merged).size(), csv ? 9u : 8u) << extension;
    EXPECT_EQ(bytes_without_wall_times(merged, csv), bytes_without_wall_times(read_whole_file(local + extension), csv))
        << extension;
  }
  std::cout << "slurm: the whole test (without stopping the daemons) " << seconds_since(test_begin) << " s\n";
}

}  // namespace
}  // namespace softfinger::test
