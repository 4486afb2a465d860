// The grasp scenarios across Bullet's solver settings: every scenario, both fingertips, at each
// iteration count and time step, with Bullet's defaults and with one setting changed at a time
// (warm starting off, SOLVER_RANDMIZE_ORDER on, split impulse off). One row per run: the
// scenario's measured / predicted ratio against its tolerance (release and pivot 1 %, the others
// 2 %) and, for hold, the largest velocity of the object relative to the fingertips once the
// grasp has settled (limits 1e-3 rad/s and 1e-4 m/s).
//
// The whole matrix (480 runs) takes about two minutes on two threads and runs by hand; ctest runs
// 10 iterations at dt 1/240 s with every variant (tests/CMakeLists.txt). Run:
//   build/tests/settings_matrix [--jobs 2] [--joint-coupling off] [--scenario hold ...]
// Exit code 1 if any run is outside its tolerance.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <variant>
#include <thread>
#include <vector>

#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace {

using softfinger::models::FingertipShape;
using softfinger::sim::Scenario;

struct Variant {
  std::string name;
  bool warm_starting = true, randomize_order = false, split_impulse = true;
};

struct Run {
  softfinger::sim::ScenarioOptions options;
  std::string variant;
  // Filled by the run.
  std::string outcome;
  bool pass = false;
};

double tolerance(Scenario s) {
  return s == Scenario::release || s == Scenario::pivot ? 0.01 : 0.02;
}

void execute(Run& run) {
  char line[256];
  try {
    const softfinger::sim::ScenarioResult r = softfinger::sim::run_scenario(run.options);
    const double ratio = r.ratio.value_or(NAN);
    const double error = ratio - 1.0;
    run.pass = std::abs(error) <= tolerance(run.options.scenario);
    if (run.options.scenario == Scenario::hold) {
      const auto& held = std::get<softfinger::sim::HoldOutcome>(r.outcome).measured;
      const double spin = held.largest_relative_spin_rad_per_s;
      const double speed = held.largest_relative_speed_m_per_s;
      run.pass = run.pass && spin < 1e-3 && speed < 1e-4;
      std::snprintf(line, sizeof line, "%+9.5f %%  spin %.2e rad/s  speed %.2e m/s  %.1f s",
                    100.0 * error, spin, speed, r.wall_s);
    } else {
      std::snprintf(line, sizeof line, "%+9.5f %%  %.1f s", 100.0 * error, r.wall_s);
    }
    run.outcome = line;
  } catch (const std::exception& e) {
    run.outcome = std::string("error: ") + e.what();
    run.pass = false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Grasp scenarios across Bullet's solver settings"};
  std::vector<std::string> scenarios = {"hold", "release", "pivot", "wrist-rotate", "lift"};
  std::vector<std::string> fingertips = {"hemicylinder", "hemisphere"};
  std::vector<int> iterations = {10, 20, 50, 100};
  std::vector<double> rates = {240, 500, 1000};
  std::vector<std::string> variants = {"default", "no-warm-start", "randomize-order",
                                       "no-split-impulse"};
  int jobs = 2;
  app.add_option("--scenario", scenarios, "Scenarios")->capture_default_str();
  app.add_option("--fingertip", fingertips, "Fingertip shapes")->capture_default_str();
  app.add_option("--iterations", iterations, "Solver iterations")->capture_default_str();
  app.add_option("--rate", rates, "Steps per second (dt = 1 / rate)")->capture_default_str();
  app.add_option("--variant", variants, "default, no-warm-start, randomize-order, no-split-impulse")
      ->capture_default_str();
  std::string joint_coupling = "on";
  app.add_option("--joint-coupling", joint_coupling, "SoftFingerSolver::set_joint_coupling")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--jobs", jobs, "Threads")->check(CLI::PositiveNumber)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<Run> runs;
  for (const std::string& variant_name : variants) {
    Variant v{variant_name};
    if (variant_name == "no-warm-start") v.warm_starting = false;
    else if (variant_name == "randomize-order") v.randomize_order = true;
    else if (variant_name == "no-split-impulse") v.split_impulse = false;
    else if (variant_name != "default") {
      std::fprintf(stderr, "--variant: unknown '%s'\n", variant_name.c_str());
      return 2;
    }
    for (const int n : iterations)
      for (const double rate : rates)
        for (const std::string& scenario : scenarios)
          for (const std::string& fingertip : fingertips) {
            Run run;
            run.variant = variant_name;
            auto& o = run.options;
            o.scenario = softfinger::sim::parse_scenario(scenario, "--scenario");
            o.shape = fingertip == "hemisphere" ? FingertipShape::hemisphere
                                                : FingertipShape::hemicylinder;
            o.urdf_dir = softfinger::sim::urdf_directory();
            // At the default 8 N the hemicylinder holds the bar up to horizontal (no onset).
            if (o.scenario == Scenario::wrist_rotate && o.shape == FingertipShape::hemicylinder)
              o.grip_force = 4.0;
            o.solver_iterations = n;
            o.time_step = 1.0 / rate;
            o.warm_starting = v.warm_starting;
            o.randomize_order = v.randomize_order;
            o.split_impulse = v.split_impulse;
            o.joint_coupling = joint_coupling == "on";
            runs.push_back(run);
          }
  }

  std::atomic<size_t> next{0};
  std::mutex print;
  const auto worker = [&] {
    for (size_t i; (i = next++) < runs.size();) {
      execute(runs[i]);
      const auto& o = runs[i].options;
      std::lock_guard lock(print);
      std::printf("%-13s %-12s %-16s it %3d  dt 1/%-4.0f  %s  %s\n",
                  std::string(softfinger::sim::to_string(o.scenario)).c_str(),
                  std::string(softfinger::models::to_string(o.shape)).c_str(),
                  runs[i].variant.c_str(), o.solver_iterations, 1.0 / o.time_step,
                  runs[i].pass ? "ok  " : "FAIL", runs[i].outcome.c_str());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  const auto failed = std::count_if(runs.begin(), runs.end(), [](const Run& r) { return !r.pass; });
  std::printf("%zu runs, %ld outside tolerance\n", runs.size(), long(failed));
  return failed == 0 ? 0 : 1;
}
