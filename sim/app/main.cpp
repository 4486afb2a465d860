// The `softfinger` command. Subcommands register themselves (command_registry.hpp); this file
// only builds the app, parses and maps errors to exit codes (0 ok, 1 environment, 2 bad input).
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"

namespace {

// Checked after parsing rather than with require_subcommand(1), which CLI11 checks before
// unexpected arguments: a misspelt command would be reported as "a subcommand is required"
// instead of naming the misspelling.
void require_a_subcommand(const CLI::App& app) {
  if (!app.get_subcommands().empty()) return;
  std::string names;
  for (const auto& command : softfinger::app::registered_commands()) {
    names += (names.empty() ? "" : ", ") + command.name;
  }
  throw std::invalid_argument("SUBCOMMAND: a subcommand is required (one of: " + names +
                              "; see --help)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"softfinger: soft-finger contact models (Bakhy 2014), limit surfaces and figures",
               "softfinger"};
  app.require_subcommand(0, 1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand and exit");
  app.footer(
      "Units: COR distances d in units of a (half-width or disc radius), forces / (mu N),\n"
      "moments / (a mu N); contact-size in SI. JSON writes infinity (k = inf, d = inf) as the\n"
      "string \"inf\", CSV and text as inf. Exit codes: 0 ok, 1 missing tool or I/O error,\n"
      "2 bad input (one line on stderr naming the argument).");
  return softfinger::app::run_with_exit_codes(app, [&] {
    softfinger::app::setup_registered_commands(app);
    app.parse(argc, argv);
    require_a_subcommand(app);
  });
}
