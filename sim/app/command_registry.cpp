#include "command_registry.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <set>
#include <stdexcept>
#include <utility>

namespace softfinger::app {
namespace {

// A function-local static: registrations run during static initialisation of other
// translation units, possibly before a namespace-scope vector here would be constructed.
std::vector<RegisteredCommand>& registry() {
  static std::vector<RegisteredCommand> commands;
  return commands;
}

// The error contract is ONE line on stderr: fold any embedded newlines (CLI11 messages can
// carry them) into spaces.
void print_one_line(const std::string& message) {
  std::string line = message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::cerr << "softfinger: " << line << '\n';
}

}  // namespace

CommandRegistration::CommandRegistration(const char* name, CommandSetup setup) {
  registry().push_back(RegisteredCommand{name, setup});
}

std::vector<RegisteredCommand> registered_commands() {
  std::vector<RegisteredCommand> sorted = registry();
  std::sort(sorted.begin(), sorted.end(),
            [](const RegisteredCommand& a, const RegisteredCommand& b) { return a.name < b.name; });
  return sorted;
}

void on_run(CLI::App& command, std::function<void()> action) {
  command.callback(std::move(action));
}

void setup_registered_commands(CLI::App& app) {
  std::set<std::string> seen;
  for (const RegisteredCommand& command : registered_commands()) {
    if (!seen.insert(command.name).second) {
      throw std::logic_error("command registered twice: " + command.name);
    }
    command.setup(app);
  }
}

int run_with_exit_codes(CLI::App& app, const std::function<void()>& body) {
  try {
    body();
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // --help / --help-all / --version are "errors" with exit code 0: let CLI11 print them.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    print_one_line(e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    print_one_line(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    print_one_line(e.what());
    return kExitFailure;
  }
}

}  // namespace softfinger::app
