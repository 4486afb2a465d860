#pragma once
// Fingertip shapes of docs/model.md section 1 and the contact patch each one makes.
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
// Supported ranges. k: 0.1 <= k <= inf (smaller k concentrates the pressure on the centre line
// beyond double precision); beta = l/a of the rectangle: [1e-3, 1e3].
inline constexpr double kMinShapeFactor = 0.1;
inline constexpr double kMinAspectRatio = 1e-3;
inline constexpr double kMaxAspectRatio = 1e3;
void require_shape_factor(double k, std::string_view what = "k");      // in [0.1, inf], not NaN
bool is_shape_factor(double k);  // the same rule without the exception
void require_aspect_ratio(double beta, std::string_view what = "beta");  // in [1e-3, 1e3]
void require_positive(double value, std::string_view what);             // > 0, finite
void require_non_negative(double value, std::string_view what);         // >= 0, finite
// Coulomb friction coefficient mu: 0 <= mu <= 10. Soft fingertips reach 2 to 4 on clean, dry
// surfaces; a larger mu is a unit or input error, not a material.
inline constexpr double kMaxFrictionCoefficient = 10.0;
void require_friction_coefficient(double mu, std::string_view what = "mu");

}  // namespace softfinger::models
