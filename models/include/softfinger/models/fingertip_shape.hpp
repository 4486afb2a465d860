#pragma once
// Fingertip shapes of MODEL.md section 1 and the contact patch each one makes.
//   hemicylinder -> rectangular patch, half-width a across the axis, half-length l along it
//   hemisphere   -> circular patch of radius a
#include <string>
#include <string_view>

namespace softfinger::models {

enum class FingertipShape { hemicylinder, hemisphere };

// "hemicylinder" or "hemisphere".
std::string_view to_string(FingertipShape shape);

// Parses the name above; throws std::invalid_argument naming the value otherwise.
FingertipShape parse_fingertip_shape(std::string_view name);

// Checks used at every public boundary; each throws std::invalid_argument
// "<what>: <reason> (got <value>)" so the CLI can print the same line.
void require_shape_factor(double k, std::string_view what = "k");      // 0 < k <= inf, not NaN
void require_positive(double value, std::string_view what);             // > 0, finite
void require_non_negative(double value, std::string_view what);         // >= 0, finite

}  // namespace softfinger::models
