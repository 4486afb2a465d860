#include "softfinger/sim/cli_format.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace softfinger::sim {

nlohmann::json json_number(double value) {
  // A runtime_error (exit code 1): a computation failed for inputs that passed every check.
  if (std::isnan(value)) throw std::runtime_error("a computed value is NaN; nothing written");
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value == 0.0 ? 0.0 : value;  // -0 (a zero magnitude from the integration) as 0
}

double number_from_json(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value == "inf") return INFINITY;
  if (value == "-inf") return -INFINITY;
  throw std::invalid_argument("number_from_json: not a number or \"inf\": " + json_text(value));
}

std::string json_text(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string exact_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value == 0.0 ? 0.0 : value);  // no "-0"
  return buffer;
}

std::string fixed_number(double value, int decimals) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value == 0.0 ? 0.0 : value);
  return buffer;
}

models::FingertipShape parse_shape_option(std::string_view name, std::string_view option) {
  try {
    return models::parse_fingertip_shape(name);
  } catch (const std::invalid_argument& e) {
    // The models' message names its own parameter ("shape: ..."); say which option it was.
    const std::string message = e.what();
    const std::size_t colon = message.find(": ");
    const std::string reason = colon == std::string::npos ? message : message.substr(colon + 2);
    throw std::invalid_argument(std::string(option) + ": " + reason);
  }
}

models::CorAxis parse_axis_option(std::string_view name, std::string_view option) {
  if (name == "x") return models::CorAxis::x;
  if (name == "y") return models::CorAxis::y;
  throw std::invalid_argument(std::string(option) + ": unknown COR axis '" + std::string(name) +
                              "' (expected x or y)");
}

std::string_view to_string(models::CorAxis axis) { return axis == models::CorAxis::x ? "x" : "y"; }

void require_cor_distance(double d, std::string_view option) {
  if (d >= 0.0) return;  // includes +inf (pure translation); NaN and negatives fall through
  throw std::invalid_argument(std::string(option) + ": COR distance must be >= 0 or inf (got " +
                              exact_number(d) + ")");
}

std::string format_text_table(std::string_view title, const std::vector<std::string>& header,
                              const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) widths[c] = header[c].size();
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c) {
      widths[c] = std::max(widths[c], row[c].size());
    }
  }
  std::ostringstream out;
  const auto write_row = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < widths.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : std::string();
      if (c > 0) out << "  ";
      out << std::string(widths[c] - std::min(widths[c], cell.size()), ' ') << cell;
    }
    out << '\n';
  };
  out << title << '\n';
  write_row(header);
  std::size_t total = 0;
  for (std::size_t w : widths) total += w;
  out << std::string(total + 2 * (widths.empty() ? 0 : widths.size() - 1), '-') << '\n';
  for (const auto& row : rows) write_row(row);
  return out.str();
}

void require_replaceable_file(const std::filesystem::path& path, std::string_view option) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);  // follows symlinks
  if (status.type() == fs::file_type::not_found || status.type() == fs::file_type::regular) return;
  const char* kind = "special file";
  switch (status.type()) {
    case fs::file_type::directory: kind = "directory"; break;
    case fs::file_type::character: kind = "character device"; break;
    case fs::file_type::block: kind = "block device"; break;
    case fs::file_type::fifo: kind = "FIFO"; break;
    case fs::file_type::socket: kind = "socket"; break;
    default: break;
  }
  if (error) kind = "path that cannot be inspected";
  throw std::invalid_argument(std::string(option) + ": " + path.string() + " is a " + kind +
                              ", not a regular file");
}

ReplacingFile::ReplacingFile(const std::filesystem::path& target, std::string_view option)
    : target_(target), option_(option) {
  namespace fs = std::filesystem;
  require_replaceable_file(target, option);
  std::error_code error;
  // A symlink to a regular file: replace the file it points to, and keep the link.
  replaced_ = fs::is_symlink(fs::symlink_status(target, error)) ? fs::canonical(target, error) : target;
  if (error) replaced_ = target;
  const fs::path folder = replaced_.parent_path().empty() ? fs::path(".") : replaced_.parent_path();
  if (!fs::is_directory(folder, error))
    throw std::runtime_error(option_ + ": cannot write " + target_.string() + ": no folder " + folder.string());
  // Hidden, and unique to this process: ".<name>.tmp-<pid>".
  std::string name = ".";
  name += replaced_.filename().string();
  name += ".tmp-";
  name += std::to_string(static_cast<long>(::getpid()));
  temporary_ = folder / name;
}

ReplacingFile::~ReplacingFile() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void ReplacingFile::commit() {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_regular_file(temporary_, error))
    throw std::runtime_error(option_ + ": cannot write " + target_.string() + ": nothing was written");
  fs::rename(temporary_, replaced_, error);
  if (error) throw std::runtime_error(option_ + ": cannot write " + target_.string() + ": " + error.message());
  committed_ = true;
}

}  // namespace softfinger::sim
