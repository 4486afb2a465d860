#pragma once
// How numbers and model names are written by the `softfinger` command (text, CSV, JSON), and
// the argument checks its subcommands share. One place so every command agrees.
//
// Non-finite numbers. JSON has no infinity, yet the contract has two: k = inf (the uniform
// profile) and d = inf (the COR at infinity, pure translation). Both are written as the JSON
// string "inf" (and "-inf"), in CSV and text as inf. A string rather than null, because null
// reads as "missing" while "inf" says what it is; a reader that wants a number maps "inf" to
// float("inf"). NaN is never written: every value is checked before it gets here.
// Finite numbers are written with 17 significant digits (round-trip exact), so a consumer can
// compare them with the library's values to the last bit.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::sim {

// A finite value as a JSON number, +-inf as the string "inf" / "-inf"; throws
// std::runtime_error on NaN (a failed computation: never written, never silent).
nlohmann::json json_number(double value);
// The inverse, for tests and consumers: a JSON number, or "inf" / "-inf".
double number_from_json(const nlohmann::json& value);

// JSON text on one line, as nlohmann::json::dump() but with bytes that are not UTF-8 replaced by
// U+FFFD instead of throwing (text from a user's file, in a message or an output line).
std::string json_text(const nlohmann::json& value);

// Shortest round-trip text ("%.17g"), "inf" / "-inf" for infinities (CSV and plain text).
std::string exact_number(double value);
// Fixed-point with `decimals` digits, for aligned text tables; "inf" for infinity.
std::string fixed_number(double value, int decimals);

// Parses a fingertip shape given to option `option` ("--shape") with
// models::parse_fingertip_shape; its std::invalid_argument is rethrown naming the option:
// "<option>: unknown shape '<name>' (expected hemicylinder or hemisphere)".
models::FingertipShape parse_shape_option(std::string_view name, std::string_view option);

// "x" or "y" given to `option`; throws std::invalid_argument naming the option otherwise.
models::CorAxis parse_axis_option(std::string_view name, std::string_view option);
std::string_view to_string(models::CorAxis axis);

// A COR distance in units of a: >= 0 or +inf; throws std::invalid_argument naming `option`.
void require_cor_distance(double d, std::string_view option);

// A titled plain-text table: the title, a header row, a rule, then the rows, every column
// right-aligned to its widest cell and separated by two spaces. Rows shorter than the header
// are padded with empty cells.
// An output file a command may replace (it writes a temporary file beside it and renames it
// over): absent, or a regular file (symlinks followed). Anything else, a device such as
// /dev/null, a FIFO, a directory or a symlink to one of those, would be replaced by a regular
// file: throws std::invalid_argument "<option>: <path> is a <kind>, not a regular file".
void require_replaceable_file(const std::filesystem::path& path, std::string_view option);

// An output file written whole or not at all. The constructor checks the target
// (require_replaceable_file) and picks a temporary file in the folder of the file it will replace
// (a symlink's target, so that the link survives); write to temporary(), then commit() renames it
// over the target. A ReplacingFile destroyed without commit() removes its temporary file, so a
// failure at any point leaves an existing target as it was. Errors name `option` and the target:
// std::invalid_argument for a target that is not replaceable, std::runtime_error for one that
// cannot be written (its folder missing or not writable).
class ReplacingFile {
 public:
  ReplacingFile(const std::filesystem::path& target, std::string_view option);
  ~ReplacingFile();
  ReplacingFile(const ReplacingFile&) = delete;
  ReplacingFile& operator=(const ReplacingFile&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  // Throws std::runtime_error if the temporary file is missing or the rename fails.
  void commit();

 private:
  std::filesystem::path target_, replaced_, temporary_;
  std::string option_;
  bool committed_ = false;
};

std::string format_text_table(std::string_view title, const std::vector<std::string>& header,
                              const std::vector<std::vector<std::string>>& rows);

}  // namespace softfinger::sim
