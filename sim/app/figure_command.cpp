// `softfinger figure NAME --out FILE.svg|FILE.png`: one of the paper's figures recomputed and
// drawn by gnuplot (figures.hpp lists them).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/figures.hpp"

namespace {

struct FigureOptions {
  std::string name;
  std::string out;
};

void run_figure(const FigureOptions& options) {
  using namespace softfinger::sim;
  // Check both arguments before the (seconds-long) computation.
  image_format_for(options.out);
  require_replaceable_file(options.out, "--out");
  const FigureSpec figure = build_figure(options.name);
  render_figure(figure, options.out);
  std::cout << options.out << '\n';
}

void setup_figure(CLI::App& parent) {
  std::string names;
  for (const std::string& name : softfinger::sim::figure_names()) {
    names += (names.empty() ? "" : ", ") + name;
  }
  auto* command =
      parent.add_subcommand("figure", "Draw one of the paper's figures with gnuplot: " + names);
  auto options = std::make_shared<FigureOptions>();
  command->add_option("NAME", options->name, "Figure: " + names)->required();
  command->add_option("--out", options->out, "Output image, .svg or .png")->required();
  softfinger::app::on_run(*command, [options] { run_figure(*options); });
}

const softfinger::app::CommandRegistration registration{"figure", setup_figure};

}  // namespace
