// How sweep throughput scales over Slurm shards, measured, never asserted. The requirement: N shards
// through Slurm within 10 % of N times one shard's rate, less the scheduler's start-up. On a node of
// C CPUs only min(N, C) one-CPU shards run at once (on the 2-core development machine, 4 shards run
// two at a time), so the rate to expect is min(N, C) times one shard's, and the start-up is measured
// on its own. Every benchmark runs the same 40 pivot trials (both fingertips, 20 offsets) from a
// fresh output folder, one iteration each (a whole sweep, about 10 s here; the trivial arrays 2 s);
// time is the wall time. The binary finds urdf/ itself (sim::urdf_directory), as in the CLI tests.
//   BM_LoneShard        the baseline in the same run: the whole spec as one shard (--shard 1/1),
//                       run locally on one thread (--jobs 1), no Slurm.
//   BM_SlurmArray/shards:N  the same trials as an N-shard array job through the Slurm this program
//                       starts (tests/sim/slurm_cluster.hpp; --cpus-per-task 1 --mem 256M), with
//                       its dependent merge job; time from `sweep --slurm --submit` until the
//                       merged outputs are written (their modification time).
//   BM_SchedulerStartup/shards:N  the scheduler alone: an N-task array of `true` and a job after it
//                       (afterok), like the sweep's two jobs; time from the first sbatch until the
//                       second job's file is written.
// Counters:
//   trials                   trials run (40; 0 for BM_SchedulerStartup).
//   trials_per_minute        trials over the wall time: the aggregate rate, start-up included.
//   shard_trials_per_minute  the per-shard compute rate: trials over the sum of the rows' wall_s
//                            (the simulations' own time, in every shard's JSON lines).
//   parallel_shards          min(N, the node's CPUs): the shards that can run at once.
//   startup_s                wall time less the longest chain of shard compute times, the shards
//                            put in array order on parallel_shards slots, each on the slot free
//                            first: sbatch, scheduling, each task's process start and output
//                            writing, the merge job. For BM_LoneShard the process's own overhead.
//   compute_scaling          (trials / (wall - startup_s)) / (parallel_shards x BM_LoneShard's
//                            shard_trials_per_minute): the requirement's figure, met at >= 0.9;
//                            it is shard_rate_vs_lone times the shards' balance on the slots.
//   wall_scaling             the same with the whole wall time (start-up included).
//   shard_rate_vs_lone       shard_trials_per_minute over BM_LoneShard's: below 1 when shards that
//                            run at once slow each other (or other load takes the CPUs).
//   load_average             the machine's 1-minute load at the end of the run (this benchmark's
//                            own shards included): the numbers are only as good as the machine
//                            is quiet.
// The scaling counters need BM_LoneShard earlier in the same run (the mean of its repetitions so
// far); without it they are left out. Slurm's daemons are started once, by the first benchmark that
// needs them, and stopped by process id at exit; missing Slurm programs skip those benchmarks
// (SkipWithError naming them). Run, in a Release build:
//   build/tests/sweep_slurm_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "slurm_cluster.hpp"

namespace {

namespace test = softfinger::test;

constexpr long kTrials = 40;
constexpr const char* kSpec = R"(name: shard scaling benchmark
scenario: pivot
fingertip: [hemicylinder, hemisphere]
offset: {from: 0.005, to: 0.035, count: 20}
)";

// The benchmarks' scratch folder and cluster, kept over all benchmarks and repetitions so that the
// daemons start once; the cluster goes first at exit (it is declared after the folder).
struct BenchmarkSetting {
  test::TemporaryDirectory folder;
  std::unique_ptr<test::SlurmCluster> cluster;
  std::string cluster_error;  // why the cluster did not start; then no Slurm benchmark runs
  int runs = 0;
  double lone_rate_sum = 0.0;  // BM_LoneShard's shard_trials_per_minute, over its repetitions
  int lone_rate_count = 0;
};

BenchmarkSetting& setting() {
  static BenchmarkSetting instance;
  return instance;
}

// The cluster, started on first use; null (and the benchmark skipped) if it cannot start.
test::SlurmCluster* cluster(benchmark::State& state) {
  BenchmarkSetting& s = setting();
  if (!s.cluster && s.cluster_error.empty()) {
    if (const std::string missing = test::SlurmCluster::missing_programs(); !missing.empty()) {
      s.cluster_error = "Slurm is not installed here: no " + missing;
    } else {
      // In the scratch folder itself: munged wants every folder above its socket open to all.
      auto started = std::make_unique<test::SlurmCluster>(s.folder.path());
      try {
        started->start();
        s.cluster = std::move(started);
      } catch (const std::exception& e) {
        s.cluster_error = std::string("the Slurm cluster did not start: ") + e.what();
      }
    }
  }
  if (!s.cluster) state.SkipWithError(s.cluster_error.c_str());
  return s.cluster.get();
}

// A new folder for one run, with the spec in it: outputs of an earlier run would be resumed.
std::filesystem::path fresh_run_folder(const std::string& name) {
  BenchmarkSetting& s = setting();
  const std::filesystem::path folder = s.folder.path() / (name + "-" + std::to_string(++s.runs));
  std::filesystem::create_directory(folder);
  std::ofstream(folder / "pivot.yaml") << kSpec;
  return folder;
}

// The rows of a JSON lines output and the sum of their simulations' wall times.
struct ShardCompute {
  long rows = 0;
  double wall_s = 0.0;
};

ShardCompute shard_compute(const std::filesystem::path& jsonl) {
  ShardCompute compute;
  for (const std::string& line : test::lines_of(test::read_whole_file(jsonl))) {
    ++compute.rows;
    compute.wall_s += nlohmann::json::parse(line)["wall_s"].get<double>();
  }
  return compute;
}

// The longest chain of shard compute times when the shards start in array order, each on the
// first of `slots` CPUs to be free: the time the array needs with no scheduling overhead.
double longest_chain_s(const std::vector<double>& shard_s, long slots) {
  std::vector<double> slot_busy_until(static_cast<std::size_t>(slots), 0.0);
  for (const double seconds : shard_s) *std::min_element(slot_busy_until.begin(), slot_busy_until.end()) += seconds;
  return *std::max_element(slot_busy_until.begin(), slot_busy_until.end());
}

std::chrono::system_clock::time_point modification_time(const std::filesystem::path& file) {
  struct stat status {};
  if (::stat(file.c_str(), &status) != 0) throw std::runtime_error("no " + file.string());
  return std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::seconds(status.st_mtim.tv_sec) + std::chrono::nanoseconds(status.st_mtim.tv_nsec)));
}

double seconds_between(std::chrono::system_clock::time_point begin, std::chrono::system_clock::time_point end) {
  return std::chrono::duration<double>(end - begin).count();
}

double load_average() {
  double one_minute = 0.0;
  std::ifstream("/proc/loadavg") >> one_minute;
  return one_minute;
}

// One run's figures: its trials, wall time, the sum of its shards' compute times, and the longest
// chain of those on the shards that can run at once.
struct RunFigures {
  long trials = 0;
  double wall_s = 0.0;
  double compute_s = 0.0;
  double chain_s = 0.0;
  long parallel_shards = 1;
};

void set_counters(benchmark::State& state, const RunFigures& run) {
  state.SetIterationTime(run.wall_s);
  state.counters["trials"] = static_cast<double>(run.trials);
  state.counters["parallel_shards"] = static_cast<double>(run.parallel_shards);
  state.counters["startup_s"] = run.wall_s - run.chain_s;
  state.counters["load_average"] = load_average();
  if (run.trials == 0) return;
  state.counters["trials_per_minute"] = 60.0 * static_cast<double>(run.trials) / run.wall_s;
  state.counters["shard_trials_per_minute"] = 60.0 * static_cast<double>(run.trials) / run.compute_s;
}

// The array's rates against BM_LoneShard's compute rate (the mean of its repetitions so far).
void set_scaling_counters(benchmark::State& state, const RunFigures& run) {
  const BenchmarkSetting& s = setting();
  if (s.lone_rate_count == 0) return;
  const double lone_rate = s.lone_rate_sum / s.lone_rate_count;
  const double ideal_rate = static_cast<double>(run.parallel_shards) * lone_rate;
  const double trials = static_cast<double>(run.trials);
  state.counters["compute_scaling"] = 60.0 * trials / run.chain_s / ideal_rate;
  state.counters["wall_scaling"] = 60.0 * trials / run.wall_s / ideal_rate;
  state.counters["shard_rate_vs_lone"] = 60.0 * trials / run.compute_s / lone_rate;
}

RunFigures run_lone_shard() {
  const std::filesystem::path folder = fresh_run_folder("lone");
  const std::string prefix = (folder / "lone").string();
  const test::Clock::time_point begin = test::Clock::now();
  const test::CliResult run = test::run_softfinger({"sweep", "--spec", (folder / "pivot.yaml").string(), "--output",
                                                    prefix, "--shard", "1/1", "--jobs", "1", "--quiet"});
  RunFigures figures;
  figures.wall_s = test::seconds_since(begin);
  if (run.exit_code != 0) throw std::runtime_error("the local sweep failed: " + run.err);
  const ShardCompute compute = shard_compute(prefix + ".shard-1-of-1.jsonl");
  figures.trials = compute.rows;
  figures.compute_s = figures.chain_s = compute.wall_s;
  return figures;
}

void BM_LoneShard(benchmark::State& state) {
  for (auto _ : state) {
    try {
      const RunFigures run = run_lone_shard();
      set_counters(state, run);
      setting().lone_rate_sum += 60.0 * static_cast<double>(run.trials) / run.compute_s;
      ++setting().lone_rate_count;
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}
BENCHMARK(BM_LoneShard)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// Waits until `jobs` have left the queue. While `output` is not there the queue is asked only
// every 2 s (squeue is a process and a request to slurmctld, taken from the shards' CPUs); the
// wait's end is not the measurement, the output's modification time is.
void wait_for_jobs(test::SlurmCluster& slurm, const std::string& jobs, const std::filesystem::path& output) {
  int polls = 0;
  slurm.wait_until("end of jobs " + jobs, 1800, [&] {
    if (!std::filesystem::exists(output) && ++polls % 20 != 0) return false;
    const test::CliResult squeue = slurm.run({"squeue", "-h", "-j", jobs});
    return squeue.exit_code == 0 && squeue.out.empty();
  });
  slurm.forget_ended_jobs();
}

RunFigures run_slurm_array(test::SlurmCluster& slurm, long shards) {
  const std::filesystem::path folder = fresh_run_folder("array" + std::to_string(shards));
  const std::string prefix = (folder / "array").string();
  const auto submitted_at = std::chrono::system_clock::now();
  const test::CliResult submit = test::run_softfinger(
      {"sweep", "--spec", (folder / "pivot.yaml").string(), "--output", prefix, "--slurm", "--shards",
       std::to_string(shards), "--cpus-per-task", "1", "--time", "0:30:00", "--mem", "256M", "--submit"},
      slurm.environment());
  std::smatch ids;
  if (submit.exit_code != 0 ||
      !std::regex_search(submit.out, ids, std::regex(R"(array job (\d+) .* merge job (\d+) after it)")))
    throw std::runtime_error("sweep --slurm --submit failed: " + submit.err + submit.out);
  slurm.cancel_at_exit(ids[1].str());
  slurm.cancel_at_exit(ids[2].str());
  wait_for_jobs(slurm, ids[1].str() + "," + ids[2].str(), prefix + ".jsonl");

  RunFigures figures;
  figures.trials = shard_compute(prefix + ".jsonl").rows;
  if (figures.trials != kTrials)
    throw std::runtime_error("the merged output has " + std::to_string(figures.trials) + " rows\n" + slurm.logs());
  figures.wall_s = seconds_between(submitted_at,
                                   std::max(modification_time(prefix + ".csv"), modification_time(prefix + ".jsonl")));
  std::vector<double> shard_s;
  for (long shard = 1; shard <= shards; ++shard) {
    const std::string name = "array.shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".jsonl";
    shard_s.push_back(shard_compute(prefix + ".slurm/" + name).wall_s);
    figures.compute_s += shard_s.back();
  }
  figures.parallel_shards = std::min(shards, test::SlurmCluster::node_cpus());
  figures.chain_s = longest_chain_s(shard_s, figures.parallel_shards);
  return figures;
}

void BM_SlurmArray(benchmark::State& state) {
  test::SlurmCluster* slurm = cluster(state);
  if (slurm == nullptr) return;
  for (auto _ : state) {
    try {
      const RunFigures run = run_slurm_array(*slurm, state.range(0));
      set_counters(state, run);
      set_scaling_counters(state, run);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}
BENCHMARK(BM_SlurmArray)->ArgName("shards")->Arg(4)->Arg(2)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// sbatch --parsable of a one-line job with `options` added; its job id.
std::string submit_trivial_job(test::SlurmCluster& slurm, const std::filesystem::path& folder,
                               const std::vector<std::string>& options, const std::string& command) {
  std::vector<std::string> sbatch{"sbatch", "--parsable", "--cpus-per-task=1", "--mem=16M", "--time=0:05:00",
                                  "--chdir=" + folder.string(), "--output=" + (folder / "job-%A_%a.log").string(),
                                  "--wrap=" + command};
  sbatch.insert(sbatch.begin() + 2, options.begin(), options.end());
  const test::CliResult submitted = slurm.run(sbatch);
  const std::string id = submitted.out.substr(0, submitted.out.find_first_of(";\n"));
  if (submitted.exit_code != 0 || id.empty()) throw std::runtime_error("sbatch failed: " + submitted.err);
  slurm.cancel_at_exit(id);
  return id;
}

// An array of `tasks` jobs running `true` and a job after it touching a file, as the sweep's
// array and merge but with no work: the scheduler's start-up alone.
RunFigures run_trivial_array(test::SlurmCluster& slurm, long tasks) {
  const std::filesystem::path folder = fresh_run_folder("trivial" + std::to_string(tasks));
  const std::filesystem::path done = folder / "done";
  const auto submitted_at = std::chrono::system_clock::now();
  const std::string array = submit_trivial_job(slurm, folder, {"--array=1-" + std::to_string(tasks)}, "true");
  const std::string after = submit_trivial_job(slurm, folder, {"--dependency=afterok:" + array}, "touch " + done.string());
  wait_for_jobs(slurm, array + "," + after, done);
  if (!std::filesystem::exists(done)) throw std::runtime_error("the job after the array did not run\n" + slurm.logs());
  RunFigures figures;
  figures.wall_s = seconds_between(submitted_at, modification_time(done));
  figures.parallel_shards = std::min(tasks, test::SlurmCluster::node_cpus());
  return figures;
}

void BM_SchedulerStartup(benchmark::State& state) {
  test::SlurmCluster* slurm = cluster(state);
  if (slurm == nullptr) return;
  for (auto _ : state) {
    try {
      set_counters(state, run_trivial_array(*slurm, state.range(0)));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}
BENCHMARK(BM_SchedulerStartup)
    ->ArgName("shards")
    ->Arg(4)
    ->Arg(2)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
