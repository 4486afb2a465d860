#pragma once
// Shared by the scenario tests: options for a scenario with the project's URDFs, a result's typed
// outcome and its measured onsets, and the oracle's inputs (the URDF files' own values and the
// options a test sets, never the loaded bodies or the result).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <variant>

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

// The outcome of the scenario that ran, as the alternative the test expects (throws if it is
// another scenario's).
template <class Outcome>
const Outcome& outcome_of(const sim::ScenarioResult& r) {
  const Outcome* outcome = std::get_if<Outcome>(&r.outcome);
  if (outcome == nullptr) throw std::logic_error("the result is of another scenario");
  return *outcome;
}

// The measured onset grip force of release or pivot (throws if the ramp found none).
inline double onset_force(const sim::ScenarioResult& r) {
  const sim::GripForceRampMeasurement& ramp = r.scenario == sim::Scenario::release
                                                  ? outcome_of<sim::ReleaseOutcome>(r).measured.ramp
                                                  : outcome_of<sim::PivotOutcome>(r).measured.ramp;
  if (!ramp.onset) throw std::out_of_range("no onset grip force measured");
  return ramp.onset->grip_force_N;
}

// The measured onset angle of wrist-rotate (throws if the bar did not slip).
inline double onset_angle(const sim::ScenarioResult& r) {
  const sim::WristRotateMeasurement& measured = outcome_of<sim::WristRotateOutcome>(r).measured;
  if (!measured.onset) throw std::out_of_range("no onset angle measured");
  return measured.onset->onset_angle_rad;
}

// The hold measurement of hold or lift.
inline const sim::HoldMeasurement& hold_measurement(const sim::ScenarioResult& r) {
  return r.scenario == sim::Scenario::lift ? outcome_of<sim::LiftOutcome>(r).measured.hold
                                           : outcome_of<sim::HoldOutcome>(r).measured;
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
