#include "softfinger/sim/fingertip_json.hpp"

#include <stdexcept>
#include <string>

#include "softfinger/sim/cli_format.hpp"

namespace softfinger::sim {

nlohmann::json fingertip_json(const plugin::FingertipDescription& f) {
  const models::ContactSizeLaw law = plugin::contact_size_law(f);  // validates
  const bool cylinder = f.shape == models::FingertipShape::hemicylinder;
  nlohmann::json out;
  out["shape"] = std::string(models::to_string(f.shape));
  out["radius"] = json_number(f.radius);
  out["length"] = cylinder ? json_number(f.length) : nlohmann::json(nullptr);
  out["mu"] = json_number(f.mu);
  out["k"] = json_number(f.k);
  out["c"] = json_number(law.c);
  out["gamma"] = json_number(law.gamma);
  out["limit_surface"] = std::string(models::to_string(f.limit_surface));
  return out;
}

plugin::FingertipDescription fingertip_from_json(const nlohmann::json& j) {
  plugin::FingertipDescription f;
  try {
    f.shape = models::parse_fingertip_shape(j.at("shape").get<std::string>());
    f.radius = number_from_json(j.at("radius"));
    if (f.shape == models::FingertipShape::hemicylinder) f.length = number_from_json(j.at("length"));
    f.mu = number_from_json(j.at("mu"));
    f.k = number_from_json(j.at("k"));
    f.contact_size = models::ContactSizeSpec::fit(number_from_json(j.at("c")), number_from_json(j.at("gamma")));
    if (j.contains("limit_surface")) f.limit_surface = models::parse_limit_surface(j.at("limit_surface").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a fingertip object: ") + e.what());
  }
  plugin::validate(f);
  return f;
}

}  // namespace softfinger::sim
