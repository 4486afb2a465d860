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
//   BM_HoldWithExtraLinks/extra:N/dynamic:D/native:F  the hold scenario (load, grasp, then 1 s
//                         held) with the gripper of urdf/gripper_hemicylinder.urdf and N extra
//                         links: boxes touching their neighbours, fixed to the palm (D = 0) or
//                         each on a locked joint to the base (D = 1: dynamic links, N more joints
//                         for the solver); F = 1 with Bullet's own friction on the fingertips
//                         instead of the soft-finger patch, the same scene's baseline. The loader
//                         keeps a model's links apart by a collision-filter bit and the scene
//                         solves the world as one island, so the cost grows linearly with N.
//                         Counters wall_s and simulated_s per run; extra:0 is the baseline in the
//                         same run.
// Run: ./tests/scenario_bench  (Release build; the machine's other load shows in the numbers;
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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
    benchmark::DoNotOptimize(r.ratio);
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

// The gripper URDF with `extra` 10 mm boxes of 0.1 g in a row 0.3 m above the grip, each touching
// its neighbours, written once to a temporary file. Fixed to the palm (kinematic, moved with the
// wrist), or dynamic: each on a prismatic joint locked at 0 to the gripper's base, so that the
// links' pairs reach the broadphase and their joints the solver.
std::filesystem::path gripper_with_extra_links(int extra, bool dynamic) {
  namespace fs = std::filesystem;
  std::ifstream in(softfinger::sim::urdf_directory() / "gripper_hemicylinder.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string links;
  for (int i = 0; i < extra; ++i) {
    const std::string name = "extra_" + std::to_string(i);
    const std::string origin = "<origin xyz=\"" + std::to_string(0.01 * i - 0.005 * extra) + " 0 0.3\"/>";
    links += "  <link name=\"" + name + "\"><inertial><mass value=\"0.0001\"/><inertia ixx=\"1e-9\" ixy=\"0\" "
             "ixz=\"0\" iyy=\"1e-9\" iyz=\"0\" izz=\"1e-9\"/></inertial><collision><geometry><box "
             "size=\"0.01 0.01 0.01\"/></geometry></collision></link>\n";
    links += dynamic ? "  <joint name=\"" + name + "_joint\" type=\"prismatic\"><parent link=\"gripper_base\"/><child link=\"" +
                           name + "\"/>" + origin +
                           "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0\" effort=\"1\" velocity=\"1\"/></joint>\n"
                     : "  <joint name=\"" + name + "_joint\" type=\"fixed\"><parent link=\"palm\"/><child link=\"" + name +
                           "\"/>" + origin + "</joint>\n";
  }
  urdf.insert(urdf.rfind("</robot>"), links);
  const fs::path path = fs::temp_directory_path() /
                        ("softfinger-bench-gripper-" + std::to_string(extra) + (dynamic ? "-dynamic" : "") + ".urdf");
  std::ofstream(path) << urdf;
  return path;
}

void BM_HoldWithExtraLinks(benchmark::State& state) {
  softfinger::sim::ScenarioOptions o;
  o.scenario = softfinger::sim::Scenario::hold;
  o.shape = softfinger::models::FingertipShape::hemicylinder;
  o.urdf_dir = softfinger::sim::urdf_directory();
  o.gripper_urdf = gripper_with_extra_links(int(state.range(0)), state.range(1) != 0);
  if (state.range(2) != 0) {
    o.friction = softfinger::plugin::ContactFriction::native;
    o.native_rolling_friction = 1e-9;
  }
  double wall = 0.0, simulated = 0.0;
  long runs = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const softfinger::sim::ScenarioResult r = softfinger::sim::run_scenario(o);  // load, grasp, hold
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += r.sim_time_s;
    ++runs;
    if (r.slipped) state.SkipWithError("the grasp slipped");
  }
  state.counters["wall_s"] = wall / double(runs);
  state.counters["simulated_s"] = simulated / double(runs);
  std::filesystem::remove(o.gripper_urdf);
}
BENCHMARK(BM_HoldWithExtraLinks)
    ->ArgNames({"extra", "dynamic", "native"})
    ->Args({0, 0, 0})
    ->Args({1000, 0, 0})
    ->Args({250, 1, 0})
    ->Args({500, 1, 0})
    ->Args({1000, 1, 0})
    ->Args({1000, 1, 1})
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
