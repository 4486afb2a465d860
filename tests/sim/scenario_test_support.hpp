#pragma once
// Shared by the scenario tests: options for a scenario with the project's URDFs, and the value
// of a named entry of a result's predicted / measured lists.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "softfinger/sim/scenarios.hpp"

namespace softfinger::test {

inline sim::ScenarioOptions scenario(sim::Scenario kind, models::FingertipShape shape) {
  sim::ScenarioOptions o;
  o.scenario = kind;
  o.shape = shape;
  o.urdf_dir = SOFTFINGER_URDF_DIR;
  return o;
}

inline double value(const sim::NamedValues& values, const std::string& name) {
  for (const auto& [key, v] : values)
    if (key == name) return v;
  throw std::out_of_range("no value '" + name + "'");
}

inline constexpr models::FingertipShape kShapes[] = {models::FingertipShape::hemicylinder,
                                                     models::FingertipShape::hemisphere};

}  // namespace softfinger::test
