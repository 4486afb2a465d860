#pragma once
// Reading a sweep's outputs in tests and benchmarks: their lines, and their bytes with the wall
// times (the one thing that differs between runs of the same trials) masked.
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace softfinger::test {

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The bytes of an output with each wall time replaced by "W": the CSV's last cell, every
// "wall_s" of the JSON lines.
inline std::string bytes_without_wall_times(const std::string& text, bool csv) {
  if (csv) {
    std::string out;
    for (const std::string& line : lines_of(text)) out += line.substr(0, line.rfind(',')) + ",W\n";
    return out;
  }
  static const std::regex wall_time(R"("wall_s":[^,}]*)");
  return std::regex_replace(text, wall_time, "\"wall_s\":W");
}

}  // namespace softfinger::test
