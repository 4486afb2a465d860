// `softfinger tables [--format text|json]`: the paper's Tables I-III recomputed next to the
// printed values (paper_tables.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "softfinger/sim/paper_tables.hpp"

namespace {

struct TablesOptions {
  std::string format = "text";
};

void run_tables(const TablesOptions& options) {
  const softfinger::sim::PaperTables tables = softfinger::sim::compute_paper_tables();
  softfinger::app::print_report(options.format, [&] { return softfinger::sim::to_json(tables); },
                                [&] { return softfinger::sim::to_text(tables); });
}

void setup_tables(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "tables", "The paper's Tables I, II and III recomputed next to the printed values");
  auto options = std::make_shared<TablesOptions>();
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  softfinger::app::on_run(*command, [options] { run_tables(*options); });
}

const softfinger::app::CommandRegistration registration{"tables", setup_tables};

}  // namespace
