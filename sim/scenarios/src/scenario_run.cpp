// run_scenario and the report of `softfinger simulate` (scenarios.hpp).
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include "scenario_scene.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/fingertip_json.hpp"

namespace softfinger::sim {
namespace {

constexpr std::string_view kScenarioNames[] = {"hold", "release", "pivot", "wrist-rotate", "lift"};
constexpr std::string_view kObjectNames[] = {"box", "cylinder", "bar"};

}  // namespace

std::string_view to_string(Scenario scenario) { return kScenarioNames[int(scenario)]; }
std::string_view to_string(GraspObject object) { return kObjectNames[int(object)]; }

std::string_view to_string(PatchesAt at) {
  switch (at) {
    case PatchesAt::before_onset: return "before_onset";
    case PatchesAt::onset: return "onset";
    case PatchesAt::end: return "end";
  }
  return "?";
}

ScenarioPatch scenario_patch(const plugin::PatchReport& r) {
  ScenarioPatch p;
  p.shape = r.shape;
  p.half_width = r.half_width;
  p.semi_minor = r.semi_minor;
  p.half_length = r.half_length;
  p.beta = r.beta;
  p.pitch = r.pitch;
  for (int i = 0; i < 3; ++i) {
    p.centre[i] = double(r.centre[i]);
    p.major_axis[i] = double(r.major_axis[i]);
  }
  p.normal_force = r.normal_force;
  p.object_surface = r.object_surface;
  p.cut_by_edge = r.cut_by_edge;
  p.outside_model = r.outside_model;
  p.indentation = r.indentation;
  p.regions = r.regions;
  return p;
}

Scenario parse_scenario(std::string_view name, std::string_view option) {
  for (int i = 0; i < 5; ++i)
    if (name == kScenarioNames[i]) return Scenario(i);
  throw std::invalid_argument(std::string(option) + ": unknown scenario '" + std::string(name) +
                              "' (expected hold, release, pivot, wrist-rotate or lift)");
}

GraspObject parse_grasp_object(std::string_view name, std::string_view option) {
  for (int i = 0; i < 3; ++i)
    if (name == kObjectNames[i]) return GraspObject(i);
  throw std::invalid_argument(std::string(option) + ": unknown object '" + std::string(name) +
                              "' (expected box, cylinder or bar)");
}

ScenarioObject ScenarioObject::from_file(std::filesystem::path urdf_file) {
  ScenarioObject object;
  object.builtin_.reset();
  object.file_ = std::move(urdf_file);
  return object;
}

std::string to_string(const ScenarioObject& object) {
  return object.builtin() ? std::string(to_string(*object.builtin())) : object.file().string();
}

ScenarioObject parse_scenario_object(std::string_view text, std::string_view option,
                                     const std::filesystem::path& relative_to) {
  const bool file = text.ends_with(".urdf") || text.find('/') != std::string_view::npos;
  if (!file) {
    for (int i = 0; i < 3; ++i)
      if (text == kObjectNames[i]) return GraspObject(i);
    throw std::invalid_argument(std::string(option) + ": unknown object '" + std::string(text) +
                                "' (expected box, cylinder, bar or a URDF file ending in .urdf)");
  }
  std::filesystem::path path(text);
  if (path.is_relative() && !relative_to.empty()) path = relative_to / path;
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))
    throw std::invalid_argument(std::string(option) + ": " + path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status))
    throw std::invalid_argument(std::string(option) + ": " + path.string() + ": not a regular file");
  return ScenarioObject::from_file(path);
}

namespace detail {

double default_grip_force(Scenario scenario) {
  switch (scenario) {
    case Scenario::hold:
      return 5.0;
    case Scenario::release:
      return 5.0;
    case Scenario::pivot:
      return 20.0;  // the gripper's largest force: the ramp starts held
    case Scenario::wrist_rotate:
      return 8.0;
    case Scenario::lift:
      return 5.0;
  }
  return 5.0;
}

}  // namespace detail

ScenarioResult run_scenario(const ScenarioOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const detail::ResolvedScenario resolved = detail::resolve(options);
  detail::ScenarioScene scene(resolved);
  const double grip_force = resolved.grip_force;
  const double largest =
      scene.gripper().model().joint_effort_limit(GripperHandle::kLeftFingerJoint);
  if (!(grip_force <= largest))
    throw std::invalid_argument("--grip-force: must be <= " + exact_number(largest) +
                                " N, the gripper's <limit effort> (got " +
                                exact_number(grip_force) + ")");

  ScenarioResult result;
  result.scenario = options.scenario;
  result.object = resolved.object;
  result.gripper_urdf = resolved.gripper_urdf;
  result.object_urdf = resolved.object_urdf;
  result.grasped_link = scene.grasped_link();
  result.object_links = scene.object_links();
  result.grasped_width = scene.grasped_width();
  result.fingertip = scene.fingertip();
  result.contact_length = scene.contact_length();
  result.mass = scene.mass();
  result.offset = resolved.offset;
  result.grasp = options.grasp;
  result.centre_of_mass_x = resolved.centre_of_mass_x;
  result.centre_of_mass_z = resolved.centre_of_mass_z;
  result.grip_force = grip_force;
  result.wrist_angle_deg = options.wrist_angle_deg;
  result.solver_iterations = options.solver_iterations;
  result.time_step = options.time_step;
  result.warm_starting = options.warm_starting;
  result.randomize_order = options.randomize_order;
  result.split_impulse = options.split_impulse;
  // The coupling belongs to the soft finger: with Bullet's own friction nothing is coupled.
  result.joint_coupling = options.joint_coupling && options.friction == plugin::ContactFriction::soft;
  result.friction = options.friction;
  result.native_spinning_friction = scene.native_spinning_friction();
  result.native_rolling_friction = scene.native_rolling_friction();
  result.weight_direction = result.weight_direction_level = scene.gravity_in_patch(scene.wrist_pitch());
  switch (options.scenario) {
    case Scenario::hold:
      detail::run_hold(scene, grip_force, result);
      break;
    case Scenario::release:
      detail::run_release(scene, grip_force, result);
      break;
    case Scenario::pivot:
      detail::run_pivot(scene, grip_force, result);
      break;
    case Scenario::wrist_rotate:
      detail::run_wrist_rotate(scene, grip_force, result);
      break;
    case Scenario::lift:
      detail::run_lift(scene, grip_force, result);
      break;
  }
  // Without an onset (hold, lift, a ramp that held) the patches are the last step's.
  if (result.patches_at == PatchesAt::end) detail::record_patches(scene.patches(), PatchesAt::end, result);
  result.steps = scene.steps();
  result.steps_outside_model = scene.steps_outside_model();
  result.sim_time_s = scene.time();
  result.trace = std::move(scene.trace());
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

namespace {

nlohmann::json vector_json(const double (&v)[3]) {
  return nlohmann::json::array({json_number(v[0]), json_number(v[1]), json_number(v[2])});
}

// One fingertip's patch (ScenarioResult::patches): "side", "in_contact" and, in contact, what the
// patch assumed, under PatchReport's names.
nlohmann::json patch_json(const char* side, const std::optional<ScenarioPatch>& patch) {
  nlohmann::json out = {{"side", side}, {"in_contact", patch.has_value()}};
  if (!patch) return out;
  out["shape"] = std::string(models::to_string(patch->shape));
  out["half_width"] = json_number(patch->half_width);
  out["semi_minor"] = json_number(patch->semi_minor);
  out["half_length"] = json_number(patch->half_length);
  out["beta"] = json_number(patch->beta);
  out["pitch"] = json_number(patch->pitch);
  out["centre"] = vector_json(patch->centre);
  out["major_axis"] = vector_json(patch->major_axis);
  out["normal_force"] = json_number(patch->normal_force);
  out["object_surface"] = std::string(to_string(patch->object_surface));
  out["cut_by_edge"] = patch->cut_by_edge;
  out["outside_model"] = patch->outside_model;
  out["indentation"] = json_number(patch->indentation);
  out["regions"] = patch->regions;
  return out;
}

// The same as one line of text.
std::string patch_text(const ScenarioPatch& p) {
  std::string text = std::string(models::to_string(p.shape)) + ", a " + exact_number(p.half_width) + " m";
  if (p.shape == models::PatchShape::ellipse) text += ", b " + exact_number(p.semi_minor) + " m";
  if (p.shape == models::PatchShape::rectangle) text += ", l " + exact_number(p.half_length) + " m";
  text += ", beta " + exact_number(p.beta) + ", lambda " + exact_number(p.pitch) + ", centre (" +
          exact_number(p.centre[0]) + ", " + exact_number(p.centre[1]) + ", " + exact_number(p.centre[2]) +
          ") m, N " + exact_number(p.normal_force) + " N, " + std::string(to_string(p.object_surface)) + " surface";
  if (p.cut_by_edge) text += ", cut by an edge";
  if (p.outside_model) text += ", outside the model";
  if (p.regions > 1) text += ", the most loaded of " + std::to_string(p.regions) + " regions";
  return text;
}

// The fields of a prediction or measurement as a JSON object, under their report keys.
template <class Values>
nlohmann::json values_json(const Values& values) {
  nlohmann::json out = nlohmann::json::object();
  values.for_each_field([&](std::string_view key, double value) { out[std::string(key)] = json_number(value); });
  return out;
}

}  // namespace

namespace {

MainQuantity quantity(std::string_view key, std::string_view unit, std::optional<double> predicted) {
  MainQuantity q;
  q.key = key;
  q.unit = unit;
  q.predicted = predicted;
  return q;
}

MainQuantity utilisation_quantity(double predicted, double measured) {
  MainQuantity q = quantity("utilisation", "1", predicted);
  q.measured = measured;
  return q;
}

// release and pivot: the grip force ramp's onset.
template <class Prediction>
MainQuantity onset_force_quantity(const Prediction& predicted, const GripForceRampMeasurement& measured) {
  MainQuantity q = quantity("onset_grip_force", "N", predicted.onset_grip_force_N);
  if (measured.onset) q.measured = measured.onset->grip_force_N;
  q.predicted_ellipse = predicted.onset_grip_force_ellipse_N;
  q.predicted_integrated = predicted.onset_grip_force_integrated_N;
  q.slipped_at_start = measured.slipped_at_start_grip_force_N.has_value();
  return q;
}

MainQuantity main_quantity_of(const HoldOutcome& o) {
  return utilisation_quantity(o.predicted.utilisation, o.measured.utilisation);
}
MainQuantity main_quantity_of(const LiftOutcome& o) {
  return utilisation_quantity(o.predicted.utilisation, o.measured.hold.utilisation);
}
MainQuantity main_quantity_of(const ReleaseOutcome& o) { return onset_force_quantity(o.predicted, o.measured.ramp); }
MainQuantity main_quantity_of(const PivotOutcome& o) { return onset_force_quantity(o.predicted, o.measured.ramp); }
MainQuantity main_quantity_of(const WristRotateOutcome& o) {
  MainQuantity q = quantity("onset_angle_rad", "rad", o.predicted.onset_angle_rad);
  if (o.measured.onset) q.measured = o.measured.onset->onset_angle_rad;
  q.predicted_ellipse = o.predicted.onset_angle_ellipse_rad;
  q.predicted_integrated = o.predicted.onset_angle_integrated_rad;
  return q;
}

}  // namespace

MainQuantity main_quantity(const ScenarioOutcome& outcome) {
  return std::visit([](const auto& o) { return main_quantity_of(o); }, outcome);
}

nlohmann::json scenario_json(const ScenarioResult& r) {
  nlohmann::json out;
  out["scenario"] = std::string(to_string(r.scenario));
  out["fingertip"] = fingertip_json(r.fingertip);
  out["gripper_urdf"] = r.gripper_urdf.string();
  out["object_urdf"] = r.object_urdf.string();
  out["contact_length"] = json_number(r.contact_length);
  out["object"] = {{"name", to_string(r.object)},
                   {"mass", json_number(r.mass)},
                   {"offset", json_number(r.offset)},
                   {"grasped_link", r.grasped_link},
                   {"links", r.object_links},
                   {"grasped_width", json_number(r.grasped_width)}};
  out["grasp"] = {{"shift_x", json_number(r.grasp.shift_x)},
                  {"shift_z", json_number(r.grasp.shift_z)},
                  {"angle_deg", json_number(r.grasp.angle_deg)},
                  {"centre_of_mass_x", json_number(r.centre_of_mass_x)},
                  {"centre_of_mass_z", json_number(r.centre_of_mass_z)}};
  out["grip_force"] = json_number(r.grip_force);
  if (r.wrist_angle_deg) out["wrist_angle_deg"] = json_number(*r.wrist_angle_deg);
  out["iterations"] = r.solver_iterations;
  out["dt"] = json_number(r.time_step);
  out["friction"] = r.friction == plugin::ContactFriction::native ? "native" : "soft";
  if (r.friction == plugin::ContactFriction::native) {
    out["native_spinning_friction"] = json_number(r.native_spinning_friction);
    out["native_rolling_friction"] = json_number(r.native_rolling_friction);
  }
  out["solver"] = {{"iterations", r.solver_iterations},
                   {"dt", json_number(r.time_step)},
                   {"warm_starting", r.warm_starting},
                   {"split_impulse", r.split_impulse},
                   {"randomize_order", r.randomize_order},
                   {"joint_coupling", r.joint_coupling}};
  out["weight_direction_in_patch"] = {{"along_axis", json_number(r.weight_direction.along_axis)},
                                      {"across_axis", json_number(r.weight_direction.across_axis)}};
  // wrist-rotate: the weight's direction with the bar level, the other end of its prediction's turn.
  if (r.scenario == Scenario::wrist_rotate)
    out["weight_direction_in_patch_level"] = {{"along_axis", json_number(r.weight_direction_level.along_axis)},
                                              {"across_axis", json_number(r.weight_direction_level.across_axis)}};
  std::visit(
      [&](const auto& outcome) {
        out["predicted"] = values_json(outcome.predicted);
        out["measured"] = values_json(outcome.measured);
      },
      r.outcome);
  out["ratio"] = r.ratio ? json_number(*r.ratio) : nlohmann::json(nullptr);
  out["slipped"] = r.slipped;
  out["sim_time_s"] = json_number(r.sim_time_s);
  out["steps"] = r.steps;
  out["outside_model"] = r.steps_outside_model > 0;
  out["steps_outside_model"] = r.steps_outside_model;
  out["patches"] = nlohmann::json::array({patch_json("left", r.patches[0]), patch_json("right", r.patches[1])});
  out["patches_at"] = std::string(to_string(r.patches_at));
  out["patches_time_s"] = json_number(r.patches_time_s);
  out["wall_s"] = json_number(r.wall_s);
  return out;
}

std::string scenario_text(const ScenarioResult& r) {
  std::string text;
  const auto line = [&](const std::string& name, const std::string& value) {
    text += name + ": " + value + "\n";
  };
  line("scenario", std::string(to_string(r.scenario)));
  line("fingertip", std::string(models::to_string(r.fingertip.shape)));
  line("object", to_string(r.object) + ", mass " + exact_number(r.mass) + " kg, offset " +
                     exact_number(r.offset) + " m");
  line("grasped", "link " + r.grasped_link + " (of " + std::to_string(r.object_links) + "), width " +
                      exact_number(r.grasped_width) + " m across the grip");
  if (r.grasp.perturbed())
    line("grasp", "shifted " + exact_number(r.grasp.shift_x) + " m along x, " + exact_number(r.grasp.shift_z) +
                      " m along z, turned " + exact_number(r.grasp.angle_deg) +
                      " deg; centre of mass at x = " + exact_number(r.centre_of_mass_x) +
                      ", z = " + exact_number(r.centre_of_mass_z) + " m from the grip point");
  line("grip force (N)", exact_number(r.grip_force));
  if (r.wrist_angle_deg) line("wrist angle held (deg)", exact_number(*r.wrist_angle_deg));
  line("friction", r.friction == plugin::ContactFriction::native
                       ? "native (Bullet's own; spinning friction " +
                             exact_number(r.native_spinning_friction) + " m, rolling " +
                             exact_number(r.native_rolling_friction) + " m)"
                       : "soft (the plugin)");
  line("solver", std::to_string(r.solver_iterations) + " iterations, dt " +
                     exact_number(r.time_step) + " s, warm starting " +
                     (r.warm_starting ? "on" : "off") + ", split impulse " +
                     (r.split_impulse ? "on" : "off") +
                     (r.randomize_order ? ", randomized order" : "") +
                     (r.joint_coupling ? ", joint coupling on" : ""));
  std::visit(
      [&](const auto& outcome) {
        outcome.predicted.for_each_field(
            [&](std::string_view key, double value) { line("predicted " + std::string(key), exact_number(value)); });
        outcome.measured.for_each_field(
            [&](std::string_view key, double value) { line("measured " + std::string(key), exact_number(value)); });
      },
      r.outcome);
  line("ratio", r.ratio ? exact_number(*r.ratio) : "none");
  line("slipped", r.slipped ? "yes" : "no");
  line("sim time (s)", exact_number(r.sim_time_s));
  line("steps", std::to_string(r.steps));
  line("steps outside the model", std::to_string(r.steps_outside_model));
  line("patches at", std::string(r.patches_at == PatchesAt::before_onset ? "the last step before the onset"
                                 : r.patches_at == PatchesAt::onset      ? "the onset (moving from the start)"
                                                                         : "the end") +
                         ", t = " + exact_number(r.patches_time_s) + " s");
  for (int side = 0; side < 2; ++side)
    line(side == 0 ? "left patch" : "right patch", r.patches[side] ? patch_text(*r.patches[side]) : "none");
  line("wall (s)", exact_number(r.wall_s));
  return text;
}

}  // namespace softfinger::sim
