// The `softfinger` command. Subcommands register themselves (command_registry.hpp); this file
// only builds the app, parses and maps errors to exit codes (0 ok, 1 environment, 2 bad input).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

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

// A number a double cannot hold (1e400, a 5000-digit integer, 1e-400) would reach the commands
// as inf or 0 from the conversion, and an empty value as 0; "inf" itself is a valid k or COR
// distance. Both are refused here, once for every option, naming the option.
void refuse_values_a_double_cannot_hold(int argc, char** argv) {
  std::string option = "argument";
  for (int i = 1; i < argc; ++i) {
    std::string_view token = argv[i];
    std::string_view value = token;
    if (token.starts_with("--")) {
      const std::size_t equals = token.find('=');
      option = std::string(token.substr(0, equals));
      if (equals == std::string_view::npos) continue;
      value = token.substr(equals + 1);
    }
    if (value.empty()) throw std::invalid_argument(option + ": empty value");
    const std::string text(value);
    char* end = nullptr;
    errno = 0;
    std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') continue;  // not a number: the option checks it
    if (errno == ERANGE)
      throw std::invalid_argument(option + ": " + (text.size() > 40 ? text.substr(0, 40) + "..." : text) +
                                  " is outside the range of a double");
  }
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
    refuse_values_a_double_cannot_hold(argc, argv);
    app.parse(argc, argv);
    require_a_subcommand(app);
  });
}
