#pragma once
// Shared by the scenario tests: options for a scenario with the project's URDFs, the value of a
// named entry of a result's predicted / measured lists, and the oracle's inputs (the URDF files'
// own values and the options a test sets, never the loaded bodies or the result).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "oracle/soft_finger_oracle.hpp"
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

// The fingertip as the gripper URDF states it, with the options' overrides of mu and k.
inline oracle::Fingertip oracle_fingertip(const sim::ScenarioOptions& o) {
  const std::filesystem::path file =
      o.gripper_urdf.empty()
          ? o.urdf_dir / ("gripper_" + std::string(models::to_string(o.shape)) + ".urdf")
          : o.gripper_urdf;
  oracle::Fingertip f = oracle::fingertip_from_urdf(file);
  if (o.mu) f.mu = *o.mu;
  if (o.k) f.k = *o.k;
  return f;
}

// The object's mass: the options' mass, else the object URDF's (box.urdf for hold, release and
// lift, bar.urdf for pivot and wrist-rotate: the scenarios' documented defaults).
inline double oracle_mass(const sim::ScenarioOptions& o) {
  const bool bar = o.scenario == sim::Scenario::pivot || o.scenario == sim::Scenario::wrist_rotate;
  return o.mass ? *o.mass : oracle::mass_from_urdf(o.urdf_dir / (bar ? "bar.urdf" : "box.urdf"));
}

inline constexpr models::FingertipShape kShapes[] = {models::FingertipShape::hemicylinder,
                                                     models::FingertipShape::hemisphere};

}  // namespace softfinger::test
