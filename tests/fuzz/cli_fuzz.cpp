// libFuzzer target: the `softfinger` command line (sim/app), from the argument list to the exit
// code. The input is the argument list after the program name, one argument per line (so an
// argument cannot hold a line break; nothing the command reads needs one).
//
// Commands that only compute from their numbers (tables, pitch, limit-surface, contact-size, and
// --help) run as a user runs them, through the command's own main() (compiled in under another
// name, see CMakeLists.txt): the check of values a double cannot hold, CLI11's parsing and range
// checks, the command's own checks and its output, the mapping of errors to exit codes. Commands
// that simulate for a second or more, write files or start gnuplot (simulate, compare, pinch,
// figure, sweep) are parsed with the same options and checks, but their actions do not run:
// fuzzing them would spend the run in Bullet, and their files would land outside a temporary
// directory. (sweep's spec file has a target of its own, sweep_spec_fuzz.)
// Output goes to a null stream. An exit code is the command's answer; a crash, a leak, undefined
// behaviour or an exception that escapes is a finding.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "command_registry.hpp"

// sim/app/main.cpp's main(), renamed by a definition on that file alone.
int softfinger_command_main(int argc, char** argv);

namespace {

constexpr std::array<std::string_view, 5> kCommandsNotRun = {"simulate", "compare", "pinch", "figure", "sweep"};

// One argument per line; a last line without a line break counts too, so "a\nb" and "a\nb\n"
// are the same two arguments and "\n" is one empty argument.
std::vector<std::string> arguments_of(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> arguments{"softfinger"};
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    arguments.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return arguments;
}

// argv as main() receives it: pointers into `arguments`, then a null pointer.
std::vector<char*> argv_of(std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

// An argument that names a command not run. CLI11 matches subcommand names exactly, so any other
// spelling is not that command.
bool names_a_command_not_run(const std::vector<std::string>& arguments) {
  return std::any_of(arguments.begin() + 1, arguments.end(), [](const std::string& a) {
    return std::find(kCommandsNotRun.begin(), kCommandsNotRun.end(), a) != kCommandsNotRun.end();
  });
}

// Thrown once the command line is parsed and checked, before any command's action runs.
struct ParsedWithoutRunning {};

// The whole app as main() builds it, stopped after parsing: CLI11 runs the app's own
// parse-complete callback after every option is converted and checked, and before the callbacks
// (actions) of the commands. Everything else goes through main()'s mapping to an exit code.
void parse_without_running(std::vector<char*>& argv) {
  CLI::App app{"softfinger", "softfinger"};
  app.require_subcommand(0, 1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand and exit");
  app.parse_complete_callback([] { throw ParsedWithoutRunning{}; });
  try {
    softfinger::app::run_with_exit_codes(app, [&] {
      softfinger::app::setup_registered_commands(app);
      app.parse(static_cast<int>(argv.size() - 1), argv.data());
    });
  } catch (const ParsedWithoutRunning&) {
  }
}

// Swallows everything written to it.
class NullBuffer final : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// std::cout and std::cerr into a NullBuffer while it lives (libFuzzer and the sanitizers write
// to the file descriptor, not through these streams, so their reports still appear).
class SilencedOutput {
 public:
  SilencedOutput() : out_(std::cout.rdbuf(&null_)), err_(std::cerr.rdbuf(&null_)) {}
  ~SilencedOutput() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
    std::cout.clear();
    std::cerr.clear();
  }
  SilencedOutput(const SilencedOutput&) = delete;
  SilencedOutput& operator=(const SilencedOutput&) = delete;

 private:
  NullBuffer null_;
  std::streambuf* out_;
  std::streambuf* err_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> arguments = arguments_of(data, size);
  std::vector<char*> argv = argv_of(arguments);
  const SilencedOutput silenced;
  if (names_a_command_not_run(arguments))
    parse_without_running(argv);
  else
    softfinger_command_main(static_cast<int>(argv.size() - 1), argv.data());
  return 0;
}
