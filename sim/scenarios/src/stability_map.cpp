// Stability maps of a sweep's rows (stability_map.hpp): held and slipped trials over grip force
// and offset or wrist angle, with the model's boundary.
#include "softfinger/sim/stability_map.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/fingertip_json.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {
namespace {

constexpr std::array<std::string_view, 2> kShapes{"hemicylinder", "hemisphere"};
constexpr std::array<std::string_view, 2> kFrictions{"soft", "native"};
// Points of a boundary curve: smooth at figure resolution, and each a bisection of the model.
constexpr int kBoundarySamples = 61;
// Panel size (points or pixels), the key on the right of each plot (inside it would hide points).
constexpr int kPanelWidth = 680, kPanelHeight = 400;
// Palette indices (figures.cpp): bluish green, vermillion, black.
constexpr int kHeldColour = 2, kSlippedColour = 1, kBoundaryColour = 6;

// The inputs that make a map's panels and axes rather than its combination.
bool is_map_axis(std::string_view key, StabilityMapKind kind) {
  return key == "scenario" || key == "fingertip" || key == "friction" || key == "grip_force" || key == to_string(kind);
}

nlohmann::json combination_of(const nlohmann::json& inputs, StabilityMapKind kind) {
  nlohmann::json combination = nlohmann::json::object();
  for (const auto& item : inputs.items())
    if (!is_map_axis(item.key(), kind)) combination[item.key()] = item.value();
  return combination;
}

// Those of the keys, the absent ones null (the scenario's default).
nlohmann::json restricted(const nlohmann::json& inputs, const std::set<std::string>& keys) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& key : keys) out[key] = inputs.contains(key) ? inputs.at(key) : nlohmann::json(nullptr);
  return out;
}

// The keys whose value (or absence) differs between some of the inputs.
std::set<std::string> varying_keys(const std::vector<nlohmann::json>& inputs) {
  std::set<std::string> keys, varying;
  for (const nlohmann::json& in : inputs)
    for (const auto& item : in.items()) keys.insert(item.key());
  for (const std::string& key : keys) {
    const nlohmann::json first = restricted(inputs.front(), {key});
    if (std::any_of(inputs.begin(), inputs.end(), [&](const nlohmann::json& in) { return restricted(in, {key}) != first; }))
      varying.insert(key);
  }
  return varying;
}

std::string value_text(const nlohmann::json& value) {
  if (value.is_null()) return "default";
  return value.is_string() ? value.get<std::string>() : json_text(value);
}

// Letters, digits and . + - as they are; anything else (a path's '/', a space) '_'.
std::string file_name_part(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-';
    out += keep ? c : '_';
  }
  return out;
}

// Plain text inside gnuplot's enhanced text: _ ^ { } @ & ~ escaped, as "\\_" inside the double
// quotes the script puts titles in (figures.cpp).
std::string plain_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (std::string_view("_^{}@&~").find(c) != std::string_view::npos) out += "\\\\";
    out += c;
  }
  return out;
}

std::string combination_text(const nlohmann::json& combination) {
  std::string text;
  for (const auto& item : combination.items()) {
    if (!text.empty()) text += ", ";
    text += item.key() + " = " + value_text(item.value());
  }
  return text;
}

// What a map plots against the grip force: the offset in mm, the wrist angle in degrees.
double map_value(const SweepRow& row, StabilityMapKind kind) {
  if (kind == StabilityMapKind::offset) return 1000.0 * row.offset_m;
  return row.wrist_angle_deg ? *row.wrist_angle_deg : number_from_json(row.inputs.at("wrist_angle"));
}

// The row's predicted hold or slip: its report's predicted "slips" (hold; wrist-rotate at a wrist
// angle).
std::optional<bool> predicted_slip(const SweepRow& row) {
  const nlohmann::json& predicted = row.result.at("predicted");
  if (!predicted.contains("slips")) return std::nullopt;
  return number_from_json(predicted.at("slips")) != 0.0;
}

InPlaneDirection direction_from_json(const nlohmann::json& j) {
  return {number_from_json(j.at("along_axis")), number_from_json(j.at("across_axis"))};
}

// What a boundary is computed from: the panel's first row's report.
struct BoundaryInputs {
  plugin::FingertipDescription fingertip;
  double contact_length = 0.0;  // m
  double weight = 0.0;          // N
  double offset = 0.0;          // m (wrist-angle maps)
  InPlaneDirection hanging, level{0.0, 1.0};
};

BoundaryInputs boundary_inputs(const SweepRow& row) {
  BoundaryInputs in;
  in.fingertip = fingertip_from_json(row.result.at("fingertip"));
  in.contact_length = number_from_json(row.result.at("contact_length"));
  in.weight = row.mass_kg * kGravity;
  in.offset = row.offset_m;
  if (row.result.contains("weight_direction_in_patch"))
    in.hanging = direction_from_json(row.result.at("weight_direction_in_patch"));
  if (row.result.contains("weight_direction_in_patch_level"))
    in.level = direction_from_json(row.result.at("weight_direction_in_patch_level"));
  return in;
}

double sample(double low, double high, int i) {
  return low + (high - low) * double(i) / double(kBoundarySamples - 1);
}
// Denser at the low end, where theta*(N) rises steeply from the release force.
double sample_from_low_end(double low, double high, int i) {
  const double t = double(i) / double(kBoundarySamples - 1);
  return low + (high - low) * t * t;
}

// (N*(e), e in mm) for e over [low, high] (m): the hold's utilisation on the ellipse reaches 1.
// An offset that no grip force holds has no point.
PlotSeries offset_boundary(const BoundaryInputs& in, double low, double high) {
  PlotSeries series{"model N^*(e)", SeriesStyle::profile, kBoundaryColour, {}};
  const plugin::FingertipDescription ellipse = with_limit_surface(in.fingertip, models::LimitSurfaceKind::ellipse);
  for (int i = 0; i < kBoundarySamples; ++i) {
    const double e = sample(low, high, i);
    try {
      series.points.push_back({pivot_onset_force(ellipse, in.contact_length, in.weight, e), 1000.0 * e});
    } catch (const std::invalid_argument&) {
    }
  }
  return series;
}

// (N, theta*(N) in degrees) for N over [low, high]; where the grasp holds up to horizontal the
// curve ends at 90 degrees, at the grip force that holds the bar level.
PlotSeries wrist_angle_boundary(const BoundaryInputs& in, double low, double high) {
  PlotSeries series{"model {/Symbol q}^*(N)", SeriesStyle::profile, kBoundaryColour, {}};
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  for (int i = 0; i < kBoundarySamples; ++i) {
    const double force = sample_from_low_end(low, high, i);
    const std::optional<double> angle = wrist_rotate_onset_angle(in.fingertip, in.contact_length, in.weight,
                                                                 in.offset, force, in.hanging, in.level);
    if (angle) {
      series.points.push_back({force, kDegrees * *angle});
      continue;
    }
    try {
      series.points.push_back(
          {pivot_onset_force(in.fingertip, in.contact_length, in.weight, in.offset, in.level), 90.0});
    } catch (const std::invalid_argument&) {
    }
    break;
  }
  return series;
}

std::string friction_label(std::string_view friction) {
  return friction == "native" ? "Bullet's native friction" : "soft finger";
}

struct PanelTally {
  long trials = 0, against_prediction = 0;
};

PlotPanel map_panel(const std::vector<const SweepRow*>& rows, StabilityMapKind kind, std::string_view shape,
                    std::string_view friction, const std::array<double, 2>& x_range,
                    const std::array<double, 2>& y_range, PanelTally& tally) {
  PlotPanel panel;
  panel.x_label = "grip force  N (N)";
  panel.y_label = kind == StabilityMapKind::offset ? "offset  e (mm)" : "wrist angle from hanging  {/Symbol q} (deg)";
  panel.x_range = x_range;
  panel.y_range = y_range;
  panel.key_position = "outside right top vertical";
  const std::string where = std::string(shape) + ", " + friction_label(friction);
  if (rows.empty()) {
    panel.title = where + ": no trials";
    return panel;
  }
  PlotSeries held{"held", SeriesStyle::dots, kHeldColour, {}};
  PlotSeries slipped{"slipped", SeriesStyle::crosses, kSlippedColour, {}};
  long against = 0;
  for (const SweepRow* row : rows) {
    (row->slipped ? slipped : held).points.push_back({row->grip_force_N, map_value(*row, kind)});
    const std::optional<bool> predicted = predicted_slip(*row);
    if (predicted && *predicted != row->slipped) ++against;
  }
  const BoundaryInputs in = boundary_inputs(*rows.front());
  PlotSeries boundary;
  if (kind == StabilityMapKind::offset) {
    double low = 0.0, high = 0.0;  // the offsets, and 0
    for (const SweepRow* row : rows) {
      low = std::min(low, row->offset_m);
      high = std::max(high, row->offset_m);
    }
    boundary = offset_boundary(in, low, high);
  } else {
    // From the release force (theta* = 0 below it) or the smallest grip force to the largest.
    double low = release_onset_force(in.fingertip.mu, in.weight), high = low;
    for (const SweepRow* row : rows) {
      low = std::min(low, row->grip_force_N);
      high = std::max(high, row->grip_force_N);
    }
    boundary = wrist_angle_boundary(in, low, high);
  }
  held.title += " (" + std::to_string(held.points.size()) + ")";
  slipped.title += " (" + std::to_string(slipped.points.size()) + ")";
  for (PlotSeries* series : {&held, &slipped, &boundary})
    if (!series->points.empty()) panel.series.push_back(std::move(*series));
  panel.title = where + ": " + std::to_string(against) + " of " + std::to_string(rows.size()) +
                " against the model";
  tally.trials += static_cast<long>(rows.size());
  tally.against_prediction += against;
  return panel;
}

// The axes' ranges over every trial of the map: from a little below 0 (or a negative offset) to a
// little past the largest value; the boundary is clipped to them.
std::array<double, 2> force_range(const std::vector<const SweepRow*>& rows) {
  double largest = 0.0;
  for (const SweepRow* row : rows) largest = std::max(largest, row->grip_force_N);
  return {0.0, 1.1 * largest};
}

std::array<double, 2> value_range(const std::vector<const SweepRow*>& rows, StabilityMapKind kind) {
  double low = 0.0, high = 0.0;
  for (const SweepRow* row : rows) {
    low = std::min(low, map_value(*row, kind));
    high = std::max(high, map_value(*row, kind));
  }
  if (kind == StabilityMapKind::wrist_angle) high = std::max(high, 5.0);
  if (low == high) return {PlotPanel::kAuto, PlotPanel::kAuto};
  const double margin = 0.08 * (high - low);  // points on the axes' ends clear of the border
  return {low - margin, kind == StabilityMapKind::wrist_angle ? std::min(high + margin, 95.0) : high + margin};
}

std::string object_label(const std::vector<const SweepRow*>& rows) {
  const std::filesystem::path object = rows.front()->object;
  return object.has_parent_path() ? object.filename().string() : object.string();
}

// "Hold or slip over ... (<object>): <the combination and the inputs all its trials share>".
std::string map_title(const StabilityMapName& name, const std::vector<const SweepRow*>& rows) {
  std::string title = name.kind == StabilityMapKind::offset ? "Hold or slip over grip force and offset"
                                                            : "Hold or slip over grip force and wrist angle";
  if (!name.combination.contains("object") && !name.shared.contains("object"))
    title += " (" + plain_text(object_label(rows)) + ")";
  std::string settings = combination_text(name.combination);
  const std::string shared = combination_text(name.shared);
  if (!settings.empty() && !shared.empty()) settings += ", ";
  settings += shared;
  return settings.empty() ? title : title + ": " + plain_text(settings);
}

StabilityMap build_map(const StabilityMapName& name, const std::vector<const SweepRow*>& rows) {
  StabilityMap map;
  map.name = name;
  FigureSpec& figure = map.figure;
  figure.name = name.file_stem;
  figure.title = map_title(name, rows);
  std::vector<std::string_view> shapes, frictions;
  for (const std::string_view shape : kShapes)
    if (std::any_of(rows.begin(), rows.end(), [&](const SweepRow* r) { return r->fingertip == shape; }))
      shapes.push_back(shape);
  for (const std::string_view friction : kFrictions)
    if (std::any_of(rows.begin(), rows.end(), [&](const SweepRow* r) { return r->friction == friction; }))
      frictions.push_back(friction);
  const std::array<double, 2> x_range = force_range(rows), y_range = value_range(rows, name.kind);
  PanelTally tally;
  for (const std::string_view friction : frictions) {
    for (const std::string_view shape : shapes) {
      std::vector<const SweepRow*> cell;
      for (const SweepRow* row : rows)
        if (row->fingertip == shape && row->friction == friction) cell.push_back(row);
      figure.panels.push_back(map_panel(cell, name.kind, shape, friction, x_range, y_range, tally));
    }
  }
  figure.rows = static_cast<int>(frictions.size());
  figure.width = kPanelWidth * static_cast<int>(shapes.size());
  figure.height = kPanelHeight * static_cast<int>(frictions.size()) + 60;
  map.trials = tally.trials;
  map.against_prediction = tally.against_prediction;
  return map;
}

}  // namespace

std::string_view to_string(StabilityMapKind kind) {
  return kind == StabilityMapKind::offset ? "offset" : "wrist_angle";
}

std::optional<StabilityMapKind> stability_map_kind(const nlohmann::json& inputs) {
  const auto scenario = inputs.find("scenario");
  if (scenario == inputs.end() || !scenario->is_string()) return std::nullopt;
  if (*scenario == "hold") return StabilityMapKind::offset;
  if (*scenario == "wrist-rotate" && inputs.contains("wrist_angle")) return StabilityMapKind::wrist_angle;
  return std::nullopt;
}

std::vector<StabilityMapName> stability_map_names(const std::vector<nlohmann::json>& inputs) {
  // The other inputs of each kind's trials, and those of them that vary.
  std::map<int, std::vector<nlohmann::json>> others;
  for (const nlohmann::json& trial : inputs)
    if (const std::optional<StabilityMapKind> kind = stability_map_kind(trial))
      others[int(*kind)].push_back(combination_of(trial, *kind));
  // By kind, then by the combination's JSON text: the same order from a spec's trials as from
  // the rows of its run.
  std::map<std::pair<int, std::string>, StabilityMapName> found;
  for (const auto& [kind, trials] : others) {
    const std::set<std::string> varying = varying_keys(trials);
    std::set<std::string> constant;
    for (const auto& item : trials.front().items())
      if (!varying.contains(item.key())) constant.insert(item.key());
    for (const nlohmann::json& trial : trials) {
      StabilityMapName name;
      name.kind = StabilityMapKind(kind);
      name.combination = restricted(trial, varying);
      name.shared = restricted(trial, constant);
      found.emplace(std::make_pair(kind, json_text(name.combination)), std::move(name));
    }
  }
  std::vector<StabilityMapName> names;
  std::set<std::string> stems;
  for (auto& entry : found) {
    StabilityMapName& name = entry.second;
    std::string stem = "stability_map_" + std::string(to_string(name.kind));
    for (const auto& item : name.combination.items()) {
      stem += '_';
      stem += file_name_part(item.key() + "-" + value_text(item.value()));
    }
    std::string unique = stem;
    for (int n = 2; stems.contains(unique); ++n) unique = stem + "_" + std::to_string(n);
    stems.insert(unique);
    name.file_stem = unique;
    names.push_back(std::move(name));
  }
  return names;
}

std::vector<StabilityMap> build_stability_maps(const std::vector<SweepRow>& rows) {
  std::vector<nlohmann::json> inputs;
  for (const SweepRow& row : rows) inputs.push_back(row.inputs);
  const std::vector<StabilityMapName> names = stability_map_names(inputs);
  if (names.empty())
    throw std::invalid_argument(
        "--map: no trial to map (hold trials, or wrist-rotate trials with a wrist_angle)");
  std::vector<StabilityMap> maps;
  for (const StabilityMapName& name : names) {
    std::set<std::string> varying;
    for (const auto& item : name.combination.items()) varying.insert(item.key());
    std::vector<const SweepRow*> members;
    for (const SweepRow& row : rows) {
      if (stability_map_kind(row.inputs) == name.kind &&
          restricted(combination_of(row.inputs, name.kind), varying) == name.combination)
        members.push_back(&row);
    }
    try {
      maps.push_back(build_map(name, members));
    } catch (const std::exception& e) {
      throw std::invalid_argument("--map: " + name.file_stem + ": " + e.what());
    }
  }
  return maps;
}

}  // namespace softfinger::sim
