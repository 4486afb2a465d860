#pragma once
// The `--format` option of the report commands and its dispatch, written once: every command that
// prints a report offers the same option and prints JSON the same way.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace softfinger::app {

// Adds `--format` to the command: one of `formats` ({"text", "json"}, or {"csv", "json"}); the
// default is the variable's initial value.
void add_format_option(CLI::App& command, std::string& format, const std::vector<std::string>& formats);

// Prints the report to stdout in the chosen format: "json" as the indented document of
// `as_json`, any other as the text of `as_plain`. Each is only called when it is printed.
void print_report(const std::string& format, const std::function<nlohmann::json()>& as_json,
                  const std::function<std::string()>& as_plain);

}  // namespace softfinger::app
