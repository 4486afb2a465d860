// `softfinger compare`: hemicylinder against hemisphere through release, pivot and wrist-rotate
// (sim/compare.hpp): a table of predicted and measured onsets, the normalised and the physical
// comparison, and optionally the two figures drawn by gnuplot. Progress on stderr.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "solver_options.hpp"
#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/compare.hpp"
#include "softfinger/sim/figures.hpp"

namespace {

struct CompareCommandOptions {
  double grip_force = 4.0;
  double offset = 0.02;
  std::string format = "text";
  std::string figures;  // directory; empty: no figures
  std::string figure_format = "svg";
  softfinger::app::SolverOptions solver;  // --iterations, --joint-coupling
  int jobs = 0;
  std::string limit_surface;  // empty: the URDFs'
  bool table_only = false;    // no figure offsets: the table's simulations only
};

void run(const CompareCommandOptions& options) {
  namespace fs = std::filesystem;
  using namespace softfinger::sim;
  if (!options.figures.empty() && !fs::is_directory(options.figures))
    throw std::invalid_argument("--figures: not a directory: " + options.figures);
  const std::string extension = "." + options.figure_format;
  const fs::path torque_path = fs::path(options.figures) / ("torque_capacity" + extension);
  const fs::path angle_path = fs::path(options.figures) / ("slip_angle" + extension);
  // The figure files are checked before the first simulation (a directory or device of that name
  // is refused, not replaced).
  if (!options.figures.empty()) {
    require_replaceable_file(torque_path, "--figures");
    require_replaceable_file(angle_path, "--figures");
  }
  CompareOptions o;
  o.urdf_dir = softfinger::sim::urdf_directory();
  o.grip_force = options.grip_force;
  o.offset = options.offset;
  o.solver_iterations = options.solver.iterations;
  o.joint_coupling = options.solver.joint_coupling == "on";
  o.jobs = options.jobs;
  if (options.table_only) {
    o.pivot_offsets.clear();
    o.wrist_offsets.clear();
  }
  if (!options.limit_surface.empty())
    o.limit_surface = softfinger::models::parse_limit_surface(options.limit_surface);
  // On a terminal one line rewritten in place; into a file or pipe one line per simulation.
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  o.progress = [terminal](int done, int total, const std::string& what) {
    if (terminal)
      std::cerr << "\rcompare: " << done << "/" << total << " " << what << "\x1b[K" << std::flush;
    else
      std::cerr << "compare: " << done << "/" << total << " " << what << '\n';
  };
  const CompareResult result = run_compare(o);
  if (terminal) std::cerr << "\rcompare: " << result.simulations << " simulations done\x1b[K\n";
  // The table first: the simulations' result is printed even if gnuplot then fails.
  softfinger::app::print_report(options.format, [&] { return compare_json(result); },
                                [&] { return compare_text(result); });
  std::cout.flush();
  // Both figures or neither: an existing pair survives a failure.
  if (!options.figures.empty())
    render_figures({{&result.torque_figure, torque_path}, {&result.angle_figure, angle_path}}, "--figures");
}

void setup_compare(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "compare", "Hemicylinder against hemisphere: release, pivot and wrist-rotate onsets");
  auto options = std::make_shared<CompareCommandOptions>();
  command
      ->add_option("--grip-force", options->grip_force,
                   "Grip force of wrist-rotate and of the physical comparison (N)")
      ->capture_default_str();
  command->add_option("--offset", options->offset, "Bar centre-of-mass offset of the table (m)")
      ->capture_default_str();
  softfinger::app::add_solver_options(*command, options->solver);
  softfinger::app::add_limit_surface_option(*command, options->limit_surface);
  command
      ->add_option("--jobs", options->jobs,
                   "Simulations run at once, 1 to 256 (0: one per hardware thread; the results do "
                   "not depend on it)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  command->add_flag("--table-only", options->table_only,
                    "Run only the table's simulations, not the figures' other offsets (the figures "
                    "then show one measured point per shape)");
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  command->add_option("--figures", options->figures,
                      "Directory to write torque_capacity and slip_angle figures (gnuplot)");
  command->add_option("--figure-format", options->figure_format, "Figure image format")
      ->check(CLI::IsMember({"svg", "png"}))
      ->capture_default_str();
  softfinger::app::on_run(*command, [options] { run(*options); });
}

const softfinger::app::CommandRegistration registration{"compare", setup_compare};

}  // namespace
