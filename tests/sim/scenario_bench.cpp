// Performance of the grasp scenarios, measured, never asserted:
//   BM_Hold/iterations:N/coupling:C/native:F  the hold scenario at dt = 1 ms; counters
//                         real_time_factor (simulated seconds per wall second) and us_per_step.
//                         N = 10, C = 1, F = 0 is what the scenarios use (Bullet's default
//                         iterations, the solver's joint coupling). F = 1 is the same scene with
//                         Bullet's own friction (spinning friction lambda a mu, rolling friction
//                         1e-9 so that the grasp holds and the two runs step the same contacts):
//                         the baseline in the same run for soft / native. N = 100 without the
//                         coupling is the setting the coupling replaces.
//   BM_Compare/iterations:N/coupling:C/native_columns:K/jobs:J  the wall time of `softfinger
//                         compare`'s computation. (100, 0, 0, 1) is compare as it was before
//                         Bullet's default iterations (14 simulations one after the other at 100
//                         iterations, patches solved alone); (10, 1, 1, 0) is compare now (20
//                         simulations with the native columns, one thread per hardware thread);
//                         (10, 1, 0, 1) the first's work at the new settings on one thread.
//                         Counter simulations.
//   BM_PinchRun/native:F  `softfinger pinch` as a user runs it (sim::run_pinch: settle, load ramp
//                         to slip, sliding, creep hold at 0.9), hemicylinder, 5 N, at Bullet's 10
//                         iterations; us_per_step = wall / steps of the run, so soft and native
//                         are compared per step although native slips at once and runs fewer
//                         steps. One untimed run first builds the pitch table (a one-time 25 ms).
// Run: ./tests/scenario_bench  (Release build; the machine's other load shows in the numbers;
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include <chrono>

#include "softfinger/sim/compare.hpp"
#include "softfinger/sim/pinch_scene.hpp"
#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace {

void BM_Hold(benchmark::State& state) {
  softfinger::sim::ScenarioOptions o;
  o.scenario = softfinger::sim::Scenario::hold;
  o.shape = softfinger::models::FingertipShape::hemicylinder;
  o.urdf_dir = softfinger::sim::urdf_directory();
  o.solver_iterations = int(state.range(0));
  o.joint_coupling = state.range(1) != 0;
  if (state.range(2) != 0) {
    o.friction = softfinger::plugin::ContactFriction::native;
    o.native_rolling_friction = 1e-9;
  }
  double simulated = 0.0, wall = 0.0;
  long steps = 0;
  for (auto _ : state) {
    const softfinger::sim::ScenarioResult r = softfinger::sim::run_scenario(o);
    simulated += r.sim_time_s;
    wall += r.wall_s;
    steps += r.steps;
    benchmark::DoNotOptimize(r.measured.data());
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["us_per_step"] = 1e6 * wall / double(steps);
}
BENCHMARK(BM_Hold)
    ->ArgNames({"iterations", "coupling", "native"})
    ->Args({100, 0, 0})
    ->Args({10, 0, 0})
    ->Args({10, 1, 0})
    ->Args({10, 0, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Compare(benchmark::State& state) {
  softfinger::sim::CompareOptions o;
  o.urdf_dir = softfinger::sim::urdf_directory();
  o.solver_iterations = int(state.range(0));
  o.joint_coupling = state.range(1) != 0;
  o.native_columns = state.range(2) != 0;
  o.jobs = int(state.range(3));
  int simulations = 0;
  for (auto _ : state) {
    const softfinger::sim::CompareResult r = softfinger::sim::run_compare(o);
    simulations = r.simulations;
  }
  state.counters["simulations"] = simulations;
}
BENCHMARK(BM_Compare)
    ->ArgNames({"iterations", "coupling", "native_columns", "jobs"})
    ->Args({100, 0, 0, 1})
    ->Args({10, 1, 0, 1})
    ->Args({10, 1, 1, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_PinchRun(benchmark::State& state) {
  softfinger::sim::PinchSceneOptions o;
  o.fingertip.shape = softfinger::models::FingertipShape::hemicylinder;
  o.friction = state.range(0) != 0 ? softfinger::sim::PinchFriction::native
                                   : softfinger::sim::PinchFriction::soft;
  o.solver_iterations = 10;
  softfinger::sim::run_pinch(o);  // warm-up: the shared pitch table
  double wall = 0.0;
  long steps = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const softfinger::sim::PinchResult r = softfinger::sim::run_pinch(o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    steps += r.steps;
    benchmark::DoNotOptimize(r.slip_load_fraction);
  }
  state.counters["us_per_step"] = 1e6 * wall / double(steps);
  state.counters["steps_per_run"] = double(steps) / double(state.iterations());
}
BENCHMARK(BM_PinchRun)->ArgNames({"native"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
