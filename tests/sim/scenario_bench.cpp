// Performance of the grasp scenarios, measured, never asserted:
//   BM_Hold/iterations:N/coupling:C/native:F  the hold scenario at dt = 1 ms; counters
//                         real_time_factor (simulated seconds per wall second) and us_per_step.
//                         N = 10, C = 1, F = 0 is what the scenarios use (Bullet's default
//                         iterations, the solver's joint coupling). F = 1 is the same scene with
//                         Bullet's own friction (spinning friction lambda a mu, rolling friction
//                         1e-9 so that the grasp holds and the two runs step the same contacts):
//                         the baseline in the same run for soft / native. N = 100 without the
//                         coupling is the setting the coupling replaces.
//   BM_Compare/iterations:N/coupling:C/native_columns:K  the wall time of `softfinger compare`'s
//                         computation. (100, 0, 0) is compare as it was before Bullet's default
//                         iterations (14 simulations at 100 iterations, patches solved alone);
//                         (10, 1, 1) is compare now (20 simulations with the native columns);
//                         (10, 1, 0) the same work as the first. Counter simulations.
// Run: ./tests/scenario_bench  (Release build; the machine's other load shows in the numbers;
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "softfinger/sim/compare.hpp"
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
  int simulations = 0;
  for (auto _ : state) {
    const softfinger::sim::CompareResult r = softfinger::sim::run_compare(o);
    simulations = r.simulations;
  }
  state.counters["simulations"] = simulations;
}
BENCHMARK(BM_Compare)
    ->ArgNames({"iterations", "coupling", "native_columns"})
    ->Args({100, 0, 0})
    ->Args({10, 1, 0})
    ->Args({10, 1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
