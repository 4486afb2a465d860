#pragma once
// `softfinger compare`: the hemicylinder against the hemisphere at equal radius,
// material (the gripper URDFs' fingertips, same silicone) and grip force, through the release,
// pivot and wrist-rotate scenarios (scenarios.hpp), predicted and measured side by side, and
// measured once more with Bullet's own friction (spinning friction lambda a mu at the
// scenario's grip force: the engine's contact against ours on the same scene); the
// normalised comparison of the paper (beta = 1, same a) next to the physical one (docs/model.md
// section 6: each shape's own a = c N^gamma, and the hemicylinder's beta = l / a); and the data
// of two figures:
//   torque capacity  per shape, the moment the pair holds against grip force with the bar's
//                    weight shared as tangential load, 2 lambda a mu N sqrt(1 - (W / (2 mu N))^2)
//                    (model curve), and the measured pivot onsets (N*, W e) at several offsets
//   slip angle       per shape, theta*(e) of wrist-rotate at the grip force (model curve) and the
//                    measured angles at several offsets
// Both figures draw each model curve on the paper's ellipse and on the integrated surface
// (docs/model.md section 10), and the text has a table of how far the ellipse moves each
// predicted onset.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "softfinger/sim/figures.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {

struct CompareOptions {
  std::filesystem::path urdf_dir;
  double grip_force = 4.0;  // N: wrist-rotate's set force and the physical comparison's
  double offset = 0.02;     // m: the bar of the pivot and wrist-rotate rows of the table
  // Offsets (m) of the measured points of the figures (the table's offset is added).
  std::vector<double> pivot_offsets = {0.01, 0.03};
  std::vector<double> wrist_offsets = {0.025, 0.03};
  // The scenarios' solver settings (ScenarioOptions).
  int solver_iterations = ScenarioOptions{}.solver_iterations;
  bool joint_coupling = ScenarioOptions{}.joint_coupling;
  // The fingertips' limit surface in the simulations (ellipse or integrated); empty: the URDFs'.
  // Both surfaces' predictions are reported either way.
  std::optional<models::LimitSurfaceKind> limit_surface;
  // The native columns (each table scenario once more with Bullet's own friction).
  bool native_columns = true;
  // Threads for the simulations (independent and each deterministic, so the result does not
  // depend on it); 0: one per hardware thread.
  int jobs = 0;
  // Called before each simulation with (index from 1, count, what), from the thread that runs it
  // (never two calls at once).
  std::function<void(int, int, const std::string&)> progress;
};

struct CompareEntry {
  std::optional<double> predicted, measured;  // empty: no onset predicted / found
  // The prediction on each limit surface (predicted is the one the fingertips slide on).
  std::optional<double> predicted_ellipse, predicted_integrated;
  // The same scenario with Bullet's own friction (ScenarioOptions::friction native); empty: no
  // onset found, or (native_slipped_at_start) the grasp was already slipping when the ramp began.
  std::optional<double> native;
  bool native_slipped_at_start = false;
};

struct ShapeComparison {
  models::FingertipShape shape;
  plugin::FingertipDescription fingertip;
  double contact_length = 0.0;
  CompareEntry release_force, pivot_force, wrist_angle;  // N, N, rad
  // Normalised (paper, beta = 1): lambda of the shape at beta = 1 and the quarter-ellipse area.
  double normalised_pitch = 0.0;
  // Physical, at CompareOptions::grip_force: a (m), beta, lambda, m_z,max (N m) of one patch.
  PatchCapacity physical;
};

struct CompareResult {
  CompareOptions options;
  double mass = 0.0;          // kg, the bar
  ShapeComparison shapes[2];  // hemicylinder, hemisphere
  FigureSpec torque_figure, angle_figure;
  int simulations = 0;
  double wall_s = 0.0;
};

// Runs every simulation (about 14, each a few seconds of simulated time).
CompareResult run_compare(const CompareOptions& options);

std::string compare_text(const CompareResult& result);
nlohmann::json compare_json(const CompareResult& result);

}  // namespace softfinger::sim
