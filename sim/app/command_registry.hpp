#pragma once
// Self-registration of `softfinger` subcommands, so a new command is one new file in sim/app/
// and main.cpp never changes.
//
// Adding a command (sim/app/pinch_command.cpp):
//
//   #include <CLI/CLI.hpp>
//   #include "command_registry.hpp"
//   namespace {
//   void setup_pinch(CLI::App& parent) {
//     auto* command = parent.add_subcommand("pinch", "Simulate a pinch grasp");
//     auto options = std::make_shared<PinchOptions>();      // outlives setup: CLI11 keeps
//     command->add_option("--force", options->force, ...);   // pointers into it
//     softfinger::app::on_run(*command, [options] { run_pinch(*options); });
//   }
//   const softfinger::app::CommandRegistration registration{"pinch", setup_pinch};
//   }  // namespace
//
// Error contract (common.md): an action reports bad input by throwing std::invalid_argument
// with a one-line message naming the argument (the models' require_* checks do exactly that;
// pass them the option's name, e.g. require_positive(force, "--force")). main() maps it, and
// every CLI11 parse error, to exit code 2 with that one line on stderr. A missing external
// tool (gnuplot: sim::ExternalToolError) or an I/O failure is any other std::exception
// (std::runtime_error): exit code 1, one line.
// --help prints the help and exits 0.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace softfinger::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // environment: a missing tool, an unwritable file
inline constexpr int kExitBadInput = 2;  // the user's arguments

// Adds one subcommand (and its options) to the top-level app.
using CommandSetup = void (*)(CLI::App& parent);

// A namespace-scope `const CommandRegistration r{"name", setup};` in the command's .cpp file
// registers it before main() runs. Names must be unique (checked in main, not here: a throw
// during static initialisation would terminate without a message).
struct CommandRegistration {
  CommandRegistration(const char* name, CommandSetup setup);
};

struct RegisteredCommand {
  std::string name;
  CommandSetup setup;
};

// Every registered command, sorted by name (the static initialisation order across files is
// unspecified; sorting makes --help and the setup order deterministic).
std::vector<RegisteredCommand> registered_commands();

// Sets the subcommand's action; it runs after parsing, inside run_with_exit_codes.
void on_run(CLI::App& command, std::function<void()> action);

// Runs `body` (typically parse + dispatch) and maps what it throws to an exit code, printing
// at most one line on stderr: CLI11 help/version -> 0 (help on stdout), CLI11 parse errors and
// std::invalid_argument -> 2, any other std::exception -> 1.
int run_with_exit_codes(CLI::App& app, const std::function<void()>& body);

// Builds the whole `softfinger` app from the registry (used by main and handy for tests that
// want the real option set).
void setup_registered_commands(CLI::App& app);

}  // namespace softfinger::app
