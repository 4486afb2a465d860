#pragma once
// The fingertip object every `softfinger` command that reports a fingertip writes:
//
//   {"shape": "hemicylinder" | "hemisphere", "radius": R (m), "length": L (m, null for a
//    hemisphere), "mu": mu, "k": k (number or "inf"), "c": c (m / N^gamma), "gamma": gamma}
//
// c and gamma are those of the contact-size law actually used (from a fit, or Hertz from E and
// nu, docs/model.md section 3). Numbers as in cli_format.hpp (17 significant digits, inf as "inf").
#include <nlohmann/json.hpp>

#include "softfinger/plugin/fingertip.hpp"

namespace softfinger::sim {

// Validates the description (std::invalid_argument naming the field).
nlohmann::json fingertip_json(const plugin::FingertipDescription& fingertip);
// Back from that object: a description whose contact size is the fit (c, gamma) it reports (the
// same law a = c N^gamma as the original's, Hertz or not), its axis the default; "limit_surface"
// ellipse if absent. Throws std::invalid_argument on an object that is not one, or not valid.
plugin::FingertipDescription fingertip_from_json(const nlohmann::json& fingertip);

}  // namespace softfinger::sim
