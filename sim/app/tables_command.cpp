// `softfinger tables [--format text|json]`: the paper's Tables I-III recomputed next to the
// printed values (paper_tables.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "softfinger/sim/paper_tables.hpp"

namespace {

struct TablesOptions {
  std::string format = "text";
};

void run_tables(const TablesOptions& options) {
  const softfinger::sim::PaperTables tables = softfinger::sim::compute_paper_tables();
  if (options.format == "json") {
    std::cout << softfinger::sim::to_json(tables).dump(2) << '\n';
  } else {
    std::cout << softfinger::sim::to_text(tables);
  }
}

void setup_tables(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "tables", "The paper's Tables I, II and III recomputed next to the printed values");
  auto options = std::make_shared<TablesOptions>();
  command->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  softfinger::app::on_run(*command, [options] { run_tables(*options); });
}

const softfinger::app::CommandRegistration registration{"tables", setup_tables};

}  // namespace
