#pragma once
// What each gripper scenario (scenarios.hpp) predicts and measures, as typed structs: one pair per
// scenario, each field named with its unit (SI: N, m, rad, s; utilisations are fractions of the
// capacity). Code reads the fields; the reports (text, JSON, CSV, sweep rows) are written from
// them through each struct's for_each_field, which lists the fields present under their report
// keys, in report order. The keys are the command line's JSON contract.
//
// Optional fields are the ones a run may not reach: no onset found, an onset above the starting
// force, a prediction that does not exist (a grasp that holds up to horizontal).
#include <optional>
#include <string_view>
#include <variant>

namespace softfinger::sim {

// Calls visit(key, value) for an optional field that is present.
template <class Visitor>
void visit_optional(Visitor& visit, std::string_view key, const std::optional<double>& value) {
  if (value) visit(key, *value);
}

// The grip force ramp's onset (release, pivot): where the object started to move out of the grasp.
struct GripForceOnset {
  double grip_force_N = 0.0;                  // the ramped setpoint at the start of the motion
  double patch_normal_force_N = 0.0;          // the patches' mean normal force just before it
  double utilisation_before_onset = 0.0;      // the solver's patch utilisation just before it
  double onset_time_s = 0.0;
};

// The ramp's outcome. At most one of the two is set; neither when the grasp held to the floor.
struct GripForceRampMeasurement {
  std::optional<GripForceOnset> onset;
  std::optional<double> slipped_at_start_grip_force_N;  // slipping at the starting force already

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit_optional(visit, "slipped_at_start_grip_force", slipped_at_start_grip_force_N);
    if (!onset) return;
    visit("onset_grip_force", onset->grip_force_N);
    visit("patch_normal_force", onset->patch_normal_force_N);
    visit("utilisation_before_onset", onset->utilisation_before_onset);
    visit("onset_time_s", onset->onset_time_s);
  }
};

// ---- hold ---------------------------------------------------------------------------------------
struct HoldPrediction {
  double utilisation = 0.0;  // of each patch, on the ellipse
  bool slips = false;        // utilisation > 1
  double release_onset_grip_force_N = 0.0;

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit("utilisation", utilisation);
    visit("slips", slips ? 1.0 : 0.0);  // reported as 1 or 0
    visit("release_onset_grip_force", release_onset_grip_force_N);
  }
};

// Also the hold part of lift.
struct HoldMeasurement {
  double utilisation = 0.0;  // mean patch utilisation the solver reports over the second half
  double slide_m = 0.0;      // how far the object moved in the grasp
  double turn_rad = 0.0;     // and turned
  // The largest relative motion of the object in either fingertip over the second half: a settled
  // grasp shows none (a limit cycle or creep would).
  double largest_relative_speed_m_per_s = 0.0;
  double largest_relative_spin_rad_per_s = 0.0;

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit("utilisation", utilisation);
    visit("slide_m", slide_m);
    visit("turn_rad", turn_rad);
    visit("largest_relative_speed_m_per_s", largest_relative_speed_m_per_s);
    visit("largest_relative_spin_rad_per_s", largest_relative_spin_rad_per_s);
  }
};

// ---- release ------------------------------------------------------------------------------------
struct ReleasePrediction {
  // m g / (2 mu), the same on both surfaces; pivot's N* where a perturbed grasp adds a moment
  double onset_grip_force_N = 0.0;
  double half_width_m = 0.0;        // a at the onset force
  double beta = 1.0;
  double onset_grip_force_ellipse_N = 0.0;
  double onset_grip_force_integrated_N = 0.0;

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit("onset_grip_force", onset_grip_force_N);
    visit("half_width", half_width_m);
    visit("beta", beta);
    visit("onset_grip_force_ellipse", onset_grip_force_ellipse_N);
    visit("onset_grip_force_integrated", onset_grip_force_integrated_N);
  }
};

struct ReleaseMeasurement {
  GripForceRampMeasurement ramp;
  double slide_m = 0.0;  // after the slide that follows the onset

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    ramp.for_each_field(visit);
    visit("slide_m", slide_m);
  }
};

// ---- pivot --------------------------------------------------------------------------------------
struct PivotPrediction {
  double onset_grip_force_N = 0.0;  // on the fingertip's own limit surface
  double half_width_m = 0.0;        // a, beta and lambda at the onset force
  double beta = 1.0;
  double pitch = 0.0;
  double moment_capacity_pair_N_m = 0.0;  // 2 lambda a mu N at the onset force
  double release_onset_grip_force_N = 0.0;
  double onset_grip_force_ellipse_N = 0.0;
  double onset_grip_force_integrated_N = 0.0;
  double load_angle_from_axis_rad = 0.0;  // the weight's direction in the patch

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit("onset_grip_force", onset_grip_force_N);
    visit("half_width", half_width_m);
    visit("beta", beta);
    visit("pitch", pitch);
    visit("moment_capacity_pair", moment_capacity_pair_N_m);
    visit("release_onset_grip_force", release_onset_grip_force_N);
    visit("onset_grip_force_ellipse", onset_grip_force_ellipse_N);
    visit("onset_grip_force_integrated", onset_grip_force_integrated_N);
    visit("load_angle_from_axis_rad", load_angle_from_axis_rad);
  }
};

struct PivotMeasurement {
  GripForceRampMeasurement ramp;
  double turn_rad = 0.0;  // the bar's turn in the grasp at the end

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    ramp.for_each_field(visit);
    visit("turn_rad", turn_rad);
  }
};

// ---- wrist-rotate -------------------------------------------------------------------------------
struct WristRotatePrediction {
  // theta* from hanging on the fingertip's own surface and on each; absent if the grasp holds up
  // to horizontal. The bar's own angle: with a grasp turned by phi, the wrist's theta* - phi.
  std::optional<double> onset_angle_rad;
  double half_width_m = 0.0;  // a, beta and lambda at the set grip force
  double beta = 1.0;
  double pitch = 0.0;
  double moment_capacity_pair_N_m = 0.0;
  std::optional<double> onset_angle_ellipse_rad;
  std::optional<double> onset_angle_integrated_rad;
  double load_angle_from_axis_hanging_rad = 0.0;
  // Held at a wrist angle (ScenarioOptions::wrist_angle_deg): whether it is above theta* (a
  // theta* of 0, no grip on the weight at all, slips at any angle).
  std::optional<bool> slips;

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit_optional(visit, "onset_angle_rad", onset_angle_rad);
    visit("half_width", half_width_m);
    visit("beta", beta);
    visit("pitch", pitch);
    visit("moment_capacity_pair", moment_capacity_pair_N_m);
    visit_optional(visit, "onset_angle_rad_ellipse", onset_angle_ellipse_rad);
    visit_optional(visit, "onset_angle_rad_integrated", onset_angle_integrated_rad);
    visit("load_angle_from_axis_hanging_rad", load_angle_from_axis_hanging_rad);
    if (slips) visit("slips", *slips ? 1.0 : 0.0);  // reported as 1 or 0
  }
};

struct WristRotateOnset {
  // The bar's own angle from hanging at slip (signed with a perturbed grasp: scenario_wrist_rotate.cpp)
  double onset_angle_rad = 0.0;
  double bar_angle_at_start_rad = 0.0;           // its angle before the wrist turned
  double wrist_angle_at_motion_start_rad = 0.0;  // the wrist's turn at the start of the motion
  double onset_time_s = 0.0;
};

struct WristRotateMeasurement {
  std::optional<WristRotateOnset> onset;  // absent if the bar did not slip
  double final_angle_rad = 0.0;           // the wrist's turn at the end
  double turn_rad = 0.0;                  // the bar's turn in the grasp at the end

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    if (onset) {
      visit("onset_angle_rad", onset->onset_angle_rad);
      visit("bar_angle_at_start_rad", onset->bar_angle_at_start_rad);
      visit("wrist_angle_at_motion_start_rad", onset->wrist_angle_at_motion_start_rad);
      visit("onset_time_s", onset->onset_time_s);
    }
    visit("final_angle_rad", final_angle_rad);
    visit("turn_rad", turn_rad);
  }
};

// ---- lift ---------------------------------------------------------------------------------------
struct LiftPrediction {
  double utilisation = 0.0;          // W / (2 mu N) in the hold after the lift
  double required_grip_force_N = 0.0;  // m (g + a_max) / (2 mu)
  double lift_m = 0.0;               // the planned lift

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    visit("utilisation", utilisation);
    visit("required_grip_force", required_grip_force_N);
    visit("lift_m", lift_m);
  }
};

struct LiftMeasurement {
  HoldMeasurement hold;  // the hold after the lift
  double lift_m = 0.0;   // how far the object rose

  template <class Visitor>
  void for_each_field(Visitor&& visit) const {
    hold.for_each_field(visit);
    visit("lift_m", lift_m);
  }
};

// One scenario's prediction and measurement.
template <class Prediction, class Measurement>
struct Outcome {
  Prediction predicted;
  Measurement measured;
};
using HoldOutcome = Outcome<HoldPrediction, HoldMeasurement>;
using ReleaseOutcome = Outcome<ReleasePrediction, ReleaseMeasurement>;
using PivotOutcome = Outcome<PivotPrediction, PivotMeasurement>;
using WristRotateOutcome = Outcome<WristRotatePrediction, WristRotateMeasurement>;
using LiftOutcome = Outcome<LiftPrediction, LiftMeasurement>;
using ScenarioOutcome = std::variant<HoldOutcome, ReleaseOutcome, PivotOutcome, WristRotateOutcome, LiftOutcome>;

// The scenario's main quantity (what its ratio compares): the onset grip force (release, pivot),
// the onset angle (wrist-rotate) or the patch utilisation (hold, lift). measured is empty when
// the run did not measure it (no onset found, or slipping at the start).
struct MainQuantity {
  std::string_view key;   // its report key: "onset_grip_force", "onset_angle_rad", "utilisation"
  std::string_view unit;  // "N", "rad", "1"
  std::optional<double> predicted;  // on the fingertip's own limit surface
  std::optional<double> measured;
  // The prediction on each limit surface (release, pivot, wrist-rotate; empty for hold and lift).
  std::optional<double> predicted_ellipse, predicted_integrated;
  bool slipped_at_start = false;  // a grip force ramp that found the grasp slipping at its start
};
MainQuantity main_quantity(const ScenarioOutcome& outcome);

}  // namespace softfinger::sim
