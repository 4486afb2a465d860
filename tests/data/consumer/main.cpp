// Through the installed package: the Hertz hemisphere's characteristic pitch (softfinger::models),
// then a hold scenario with the installed URDFs (softfinger::sim, on softfinger::plugin).
#include <cstdio>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/scenarios.hpp"

int main() {
  std::printf("%.6f\n", softfinger::models::disc_pitch(2.0));
  softfinger::sim::ScenarioOptions options;
  options.scenario = softfinger::sim::Scenario::hold;
  options.shape = softfinger::models::FingertipShape::hemisphere;
  options.urdf_dir = CONSUMER_URDF_DIR;
  const softfinger::sim::ScenarioResult result = softfinger::sim::run_scenario(options);
  std::printf("hold: slipped %s, %s\n", result.slipped ? "yes" : "no", result.gripper_urdf.c_str());
  return result.slipped ? 1 : 0;
}
