// `softfinger sweep`: the trials of a spec file (sim/scenarios/include/softfinger/sim/sweep.hpp),
// every input and output of each as a CSV row and a JSON line; resumable, on --jobs threads.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/sweep.hpp"

namespace {

struct SweepCommandOptions {
  std::string spec;
  std::string output;  // prefix; empty: the spec's path without its extension
  int jobs = 1;
  bool quiet = false;
};

void run(const SweepCommandOptions& options) {
  using namespace softfinger;
  // Every trial is read and checked before the first one runs.
  const sim::SweepSpec spec = sim::read_sweep_spec(options.spec, sim::urdf_directory());
  sim::check_sweep(spec);
  std::filesystem::path prefix = options.output;
  if (prefix.empty()) prefix = std::filesystem::path(options.spec).replace_extension();
  sim::SweepRunOptions run;
  run.csv = prefix.string() + ".csv";
  run.jsonl = prefix.string() + ".jsonl";
  run.jobs = options.jobs;
  if (!options.quiet) {
    run.progress = &std::cerr;
    run.progress_is_terminal = ::isatty(STDERR_FILENO) == 1;
  }
  const sim::SweepSummary summary = sim::run_sweep(spec, run);
  std::cout << summary.trials << " trials (" << summary.run << " run, " << summary.resumed
            << " already done), " << summary.slipped << " slipped, in " << sim::fixed_number(summary.wall_s, 1)
            << " s: " << run.csv.string() << ", " << run.jsonl.string() << "\n";
}

void setup_sweep(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "sweep", "Run every combination of a spec's scenario options: one CSV row and JSON line per trial");
  auto options = std::make_shared<SweepCommandOptions>();
  command->add_option("--spec", options->spec, "Sweep spec, JSON or YAML (.yaml, .yml); see the README")
      ->required();
  command->add_option("--output", options->output,
                      "Output prefix: writes PREFIX.csv and PREFIX.jsonl (default: the spec's path without "
                      "its extension); rows already there are kept and not run again");
  command->add_option("--jobs", options->jobs, "Threads, >= 1")->check(CLI::PositiveNumber)->capture_default_str();
  command->add_flag("--quiet", options->quiet, "No progress on stderr");
  softfinger::app::on_run(*command, [options] { run(*options); });
}

const softfinger::app::CommandRegistration registration{"sweep", setup_sweep};

}  // namespace
