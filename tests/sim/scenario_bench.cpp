// Performance of the grasp scenarios, measured, never asserted:
//   BM_Hold/iterations:N/coupling:C  the hold scenario at dt = 1 ms; counter real_time_factor
//                         = simulated seconds per wall second. N = 10 with C = 1 is what the
//                         scenarios use (Bullet's default iterations, the solver's joint
//                         coupling); N = 10 without the coupling is the baseline in the same run,
//                         and N = 100 without it the setting the coupling replaces.
//   BM_Compare/iterations:N/coupling:C  the wall time of `softfinger compare`'s computation
//                         (target < 60 s on one core) at the scenarios' 100 iterations and at 10
//                         with the joint coupling; counter simulations.
// Run: ./tests/scenario_bench  (Release build; the machine's other load shows in the numbers).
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
    ->ArgNames({"iterations", "coupling"})
    ->Args({100, 0})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Compare(benchmark::State& state) {
  softfinger::sim::CompareOptions o;
  o.urdf_dir = softfinger::sim::urdf_directory();
  o.solver_iterations = int(state.range(0));
  o.joint_coupling = state.range(1) != 0;
  int simulations = 0;
  for (auto _ : state) {
    const softfinger::sim::CompareResult r = softfinger::sim::run_compare(o);
    simulations = r.simulations;
  }
  state.counters["simulations"] = simulations;
}
BENCHMARK(BM_Compare)
    ->ArgNames({"iterations", "coupling"})
    ->Args({100, 0})
    ->Args({10, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
