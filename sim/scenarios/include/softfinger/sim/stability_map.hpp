#pragma once
// Stability maps of a sweep (`softfinger sweep --map DIR`): whether each trial held or slipped,
// over the grip force and one other quantity, with the model's predicted boundary drawn over the
// simulated trials (docs/model.md section 6, "Stability maps").
//
//   offset       hold trials (the bar or a URDF object file): grip force N x offset e. The
//                boundary: for each e the grip force N*(e) at which the hold's predicted
//                utilisation reaches 1 (on the ellipse, as the hold predicts: each patch carries
//                W / 2 and W |e| / 2), the pivot's law (pivot_onset_force on the ellipse).
//   wrist_angle  wrist-rotate trials held at a wrist angle (the sweep axis wrist_angle,
//                `simulate --wrist-angle`): grip force N x wrist angle theta. The boundary: the
//                wrist-rotate prediction theta*(N) on the fingertip's own limit surface
//                (wrist_rotate_onset_angle), up to horizontal (90 degrees), where it ends at the
//                grip force that holds the bar level.
// Other trials (release, pivot, lift, wrist-rotate turning on to horizontal) are in no map.
//
// One figure per kind and per combination of the other inputs that vary among its trials: the
// keys of a trial's inputs but scenario, fingertip, friction, grip_force and the map's own axis
// (so mu, mass, k, object, dt, ... and, in a wrist-angle map, offset), each taking more than one
// value (or being left out by some trials) among the kind's trials. A combination is in the
// figure's file name and title; the inputs all of them share are in the title only. In a figure one panel per fingertip shape side by side (hemicylinder,
// hemisphere), and a row of panels per friction (soft, then native) when the sweep has both;
// held trials are dots, slipped ones crosses (the row's `slipped`), the boundary a line. Each
// panel's boundary comes from its first row's report (the fingertip, contact length, mass, offset
// and weight directions of `result`) through the scenario predictions (scenarios.hpp), so a map
// of a merged output is the one of a local run. Native friction's boundary is the same model's:
// the map shows how far Bullet's friction is from it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softfinger/sim/figures.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::sim {

enum class StabilityMapKind { offset, wrist_angle };
std::string_view to_string(StabilityMapKind kind);  // "offset", "wrist_angle": the axis's key

// The map a trial belongs to, from its inputs (SweepTrial::inputs, SweepRow::inputs); none for a
// trial that is in no map.
std::optional<StabilityMapKind> stability_map_kind(const nlohmann::json& inputs);

struct StabilityMapName {
  StabilityMapKind kind = StabilityMapKind::offset;
  // The values of the other inputs that vary among the kind's trials (null: left out, the
  // scenario's default), and of those that do not.
  nlohmann::json combination = nlohmann::json::object(), shared = nlohmann::json::object();
  std::string file_stem;  // stability_map_<kind>[_<key>-<value>...] by the combination, unique
};
// The maps the trials of these inputs make, by kind (offset first), then by combination.
std::vector<StabilityMapName> stability_map_names(const std::vector<nlohmann::json>& inputs);

struct StabilityMap {
  StabilityMapName name;
  FigureSpec figure;            // panels of series: held (dots), slipped (crosses), boundary (profile)
  long trials = 0;
  long against_prediction = 0;  // trials that held where the model says slip, or the other way
};
// The maps of the rows, in the order of stability_map_names. Throws std::invalid_argument
// "--map: ..." when no row is in a map.
std::vector<StabilityMap> build_stability_maps(const std::vector<SweepRow>& rows);

}  // namespace softfinger::sim
