#include "softfinger/sim/fingertip_json.hpp"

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

}  // namespace softfinger::sim
