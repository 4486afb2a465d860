#include "report_format.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

namespace softfinger::app {

void add_format_option(CLI::App& command, std::string& format, const std::vector<std::string>& formats) {
  command.add_option("--format", format, "Output format")->check(CLI::IsMember(formats))->capture_default_str();
}

void print_report(const std::string& format, const std::function<nlohmann::json()>& as_json,
                  const std::function<std::string()>& as_plain) {
  if (format == "json")
    std::cout << as_json().dump(2) << '\n';
  else
    std::cout << as_plain();
}

}  // namespace softfinger::app
