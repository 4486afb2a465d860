// The sweep spec (sweep.hpp): read as JSON or YAML, checked key by key, expanded into trials.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "scenario_scene.hpp"
#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/sweep.hpp"
#include "softfinger/sim/urdf_loader.hpp"

#include <btBulletDynamicsCommon.h>

namespace softfinger::sim {
namespace {

// The axes in expansion order (the last varies fastest), and whether each takes numbers.
struct Axis {
  std::string_view key;
  bool numeric;
};
constexpr std::array<Axis, 13> kAxes{{{"scenario", false},
                                      {"fingertip", false},
                                      {"object", false},
                                      {"friction", false},
                                      {"limit_surface", false},
                                      {"iterations", true},
                                      {"dt", true},
                                      {"mu", true},
                                      {"k", true},
                                      {"mass", true},
                                      {"offset", true},
                                      {"wrist_angle", true},
                                      {"grip_force", true}}};
constexpr std::array<std::string_view, 3> kFreeText{"name", "description", "trials"};
// A spec that expands to more trials than this is refused (a typo in a count would otherwise
// fill the memory before the first trial runs).
constexpr long kMaxTrials = 100'000;

std::string expected_keys() {
  std::string keys;
  for (const Axis& a : kAxes) {
    keys += a.key;
    keys += ", ";
  }
  return keys + "trials, name, description";
}

// YAML to JSON: mappings, sequences, and scalars as numbers where the whole scalar is one ("inf"
// too), else strings. Quoted scalars stay strings.
nlohmann::json to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& entry : node) out[entry.first.as<std::string>()] = to_json(entry.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& item : node) out.push_back(to_json(item));
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (node.Tag() != "!") {  // not quoted
        std::istringstream in(text);
        double value = 0.0;
        if (text != "inf" && (in >> value) && in.peek() == EOF) return value;
      }
      return text;
    }
    default:
      return nullptr;
  }
}

nlohmann::json read_document(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string extension = file.extension().string();
  try {
    if (extension == ".yaml" || extension == ".yml") return to_json(YAML::Load(text.str()));
    return nlohmann::json::parse(text.str());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file.string() + ": not YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) +
                                ")");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": not JSON: " + e.what());
  }
}

class SpecReader {
 public:
  SpecReader(std::filesystem::path file, std::filesystem::path urdf_dir, std::optional<SweepShard> shard)
      : file_(std::move(file)), urdf_dir_(std::move(urdf_dir)), shard_(shard) {}

  SweepSpec read() {
    const nlohmann::json document = read_document(file_);
    if (!document.is_object()) fail("", "the spec must be a mapping of keys to values");
    check_keys(document, "");
    SweepSpec spec;
    spec.source = file_;
    const auto trials = document.find("trials");
    if (trials == document.end()) {
      expand(document, spec);
    } else {
      if (!trials->is_array() || trials->empty()) fail("trials", "must be a non-empty list of grids");
      for (std::size_t g = 0; g < trials->size(); ++g) {
        const nlohmann::json& grid = (*trials)[g];
        const std::string where = "trials[" + std::to_string(g) + "]";
        if (!grid.is_object()) fail(where, "must be a mapping of axes to values");
        check_keys(grid, where + ".");
        if (grid.contains("trials") || grid.contains("name") || grid.contains("description"))
          fail(where, "holds axes only");
        nlohmann::json merged = document;
        merged.erase("trials");
        for (const auto& [key, value] : grid.items()) merged[key] = value;
        expand(merged, spec);
      }
    }
    return spec;
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(file_.string() + ": " + (key.empty() ? "" : key + ": ") + what);
  }

  void check_keys(const nlohmann::json& object, const std::string& prefix) const {
    for (const auto& item : object.items()) {
      const std::string& key = item.key();
      const bool axis = std::any_of(kAxes.begin(), kAxes.end(), [&](const Axis& a) { return a.key == key; });
      const bool free = std::find(kFreeText.begin(), kFreeText.end(), key) != kFreeText.end();
      if (!axis && !free) fail(prefix + key, "unknown key (expected " + expected_keys() + ")");
    }
  }

  // The values of one axis: a scalar, a non-empty list, or a range {from, to, count}.
  std::vector<nlohmann::json> values(const nlohmann::json& grid, const Axis& axis, const std::string& where) const {
    const auto it = grid.find(std::string(axis.key));
    if (it == grid.end()) return {nullptr};  // the scenario's default
    const std::string key = where + std::string(axis.key);
    std::vector<nlohmann::json> out;
    if (it->is_array()) {
      if (it->empty()) fail(key, "an empty list");
      for (const auto& v : *it) out.push_back(scalar(v, axis, key));
    } else if (it->is_object()) {
      out = range(*it, axis, key);
    } else {
      out.push_back(scalar(*it, axis, key));
    }
    return out;
  }

  nlohmann::json scalar(const nlohmann::json& v, const Axis& axis, const std::string& key) const {
    if (axis.numeric) {
      if (v.is_number()) return v;
      if (v.is_string() && axis.key == "k" && v.get<std::string>() == "inf") return v;
      fail(key, "expected a number (got " + json_text(v) + ")");
    }
    if (!v.is_string()) fail(key, "expected a name (got " + json_text(v) + ")");
    return v;
  }

  std::vector<nlohmann::json> range(const nlohmann::json& r, const Axis& axis, const std::string& key) const {
    if (!axis.numeric) fail(key, "a range needs a numeric axis");
    for (const auto& [name, value] : r.items())
      if (name != "from" && name != "to" && name != "count")
        fail(key, "unknown range key '" + name + "' (expected from, to, count)");
    if (!r.contains("from") || !r.contains("to") || !r.contains("count")) fail(key, "a range needs from, to and count");
    const nlohmann::json from = r["from"], to = r["to"], count = r["count"];
    if (!from.is_number() || !to.is_number()) fail(key, "range from and to must be numbers");
    if (!count.is_number_integer() && !(count.is_number() && std::floor(count.get<double>()) == count.get<double>()))
      fail(key, "range count must be a whole number (got " + json_text(count) + ")");
    const double n = count.get<double>();
    if (n < 1) fail(key, "an empty range (count " + json_text(count) + ")");
    if (n > double(kMaxTrials))
      fail(key, "range count above " + std::to_string(kMaxTrials) + " (got " + json_text(count) + ")");
    const double a = from.get<double>(), b = to.get<double>();
    if (!std::isfinite(a) || !std::isfinite(b)) fail(key, "range from and to must be finite");
    std::vector<nlohmann::json> out;
    const long steps = static_cast<long>(n);
    // (a (n - 1 - i) + b i) / (n - 1): exact at both ends, and 0.01 to 0.03 in 3 gives 0.02 itself.
    for (long i = 0; i < steps; ++i)
      out.push_back(steps == 1 ? a : (a * double(steps - 1 - i) + b * double(i)) / double(steps - 1));
    return out;
  }

  void expand(const nlohmann::json& grid, SweepSpec& spec) {
    for (const std::string_view required : {"scenario", "fingertip"})
      if (!grid.contains(std::string(required))) fail(std::string(required), "required");
    std::vector<std::vector<nlohmann::json>> axis_values;
    double grid_trials = 1.0;
    for (const Axis& axis : kAxes) {
      axis_values.push_back(values(grid, axis, ""));
      grid_trials *= double(axis_values.back().size());
    }
    const double count = double(spec.total_trials) + grid_trials;
    if (count > double(kMaxTrials))
      fail("", "expands to " + exact_number(count) + " trials, more than " + std::to_string(kMaxTrials));
    std::vector<std::size_t> at(kAxes.size(), 0);
    while (true) {
      const long index = spec.total_trials++;
      if (!shard_ || shard_->holds(index)) {
        nlohmann::json inputs = nlohmann::json::object();
        for (std::size_t a = 0; a < kAxes.size(); ++a)
          if (!axis_values[a][at[a]].is_null()) inputs[std::string(kAxes[a].key)] = axis_values[a][at[a]];
        SweepTrial trial;
        trial.index = index;
        trial.inputs = inputs;
        trial.options = options(inputs, trial.index);
        spec.trials.push_back(std::move(trial));
      }
      std::size_t a = kAxes.size();
      while (a > 0 && ++at[a - 1] == axis_values[a - 1].size()) at[--a] = 0;
      if (a == 0) break;
    }
  }

  // The scenario options of one trial's inputs; a value outside its range names the key.
  ScenarioOptions options(const nlohmann::json& inputs, long index) {
    ScenarioOptions o;
    o.urdf_dir = urdf_dir_;
    const auto text = [&](const char* key) { return inputs.at(key).get<std::string>(); };
    const auto number = [&](const char* key) {
      const nlohmann::json& v = inputs.at(key);
      return v.is_string() ? INFINITY : v.get<double>();
    };
    const std::string trial = "trial " + std::to_string(index) + " " + json_text(inputs);
    try {
      o.scenario = parse_scenario(text("scenario"), "scenario");
      o.shape = parse_shape_option(text("fingertip"), "fingertip");
      if (inputs.contains("object")) o.object = object(text("object"));
      if (inputs.contains("friction")) {
        const std::string f = text("friction");
        if (f != "soft" && f != "native") throw std::invalid_argument("friction: '" + f + "' (expected soft or native)");
        o.friction = f == "native" ? plugin::ContactFriction::native : plugin::ContactFriction::soft;
      }
      if (inputs.contains("limit_surface")) {
        try {
          o.limit_surface = models::parse_limit_surface(text("limit_surface"));
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("limit_surface: ") + e.what());
        }
      }
      if (inputs.contains("iterations")) {
        const double n = number("iterations");
        if (!(n >= 1 && n <= 10000) || std::floor(n) != n)
          throw std::invalid_argument("iterations: a whole number from 1 to 10000 (got " + exact_number(n) + ")");
        o.solver_iterations = static_cast<int>(n);
      }
      if (inputs.contains("dt")) {
        o.time_step = number("dt");
        if (!(o.time_step >= 1e-5 && o.time_step <= 0.02))
          throw std::invalid_argument("dt: from 1e-5 to 0.02 s (got " + exact_number(o.time_step) + ")");
      }
      if (inputs.contains("mu")) o.mu = number("mu");
      if (inputs.contains("k")) o.k = number("k");
      if (inputs.contains("mass")) o.mass = number("mass");
      if (inputs.contains("offset")) o.offset = number("offset");
      if (inputs.contains("wrist_angle")) o.wrist_angle_deg = number("wrist_angle");
      if (inputs.contains("grip_force")) o.grip_force = number("grip_force");
      detail::resolve(o, &objects_);  // the ranges of the rest, named as simulate's options
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file_.string() + ": " + trial + ": " + e.what());
    }
    return o;
  }

  // A built-in name, or an object file relative to the spec's folder, measured once (its problems
  // named by the key).
  ScenarioObject object(const std::string& text) {
    // The CSV's cells are not quoted.
    if (text.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument("object: '" + text + "': a comma, quote or line break cannot go into the CSV");
    ScenarioObject parsed = parse_scenario_object(text, "object", file_.parent_path());
    if (parsed.is_file() && !objects_.contains(parsed.file()))
      objects_.emplace(parsed.file(), detail::measure_object_file(parsed.file(), "object"));
    return parsed;
  }

  std::filesystem::path file_, urdf_dir_;
  std::optional<SweepShard> shard_;  // the trials made; none: all
  detail::ObjectGeometries objects_;  // the object files measured so far
};

}  // namespace

SweepSpec read_sweep_spec(const std::filesystem::path& file, const std::filesystem::path& urdf_dir,
                          const std::optional<SweepShard>& shard) {
  return SpecReader(file, urdf_dir, shard).read();
}

void check_sweep(const SweepSpec& spec) {
  // The grip force against each gripper's <limit effort>, read once per gripper URDF.
  std::map<std::filesystem::path, double> effort_limits;
  detail::ObjectGeometries objects;  // each object file measured once
  for (const SweepTrial& trial : spec.trials) {
    const detail::ResolvedScenario resolved = detail::resolve(trial.options, &objects);
    auto limit = effort_limits.find(resolved.gripper_urdf);
    if (limit == effort_limits.end()) {
      btDefaultCollisionConfiguration configuration;
      btCollisionDispatcher dispatcher(&configuration);
      btDbvtBroadphase broadphase;
      btSequentialImpulseConstraintSolver solver;
      btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
      UrdfLoadOptions load;
      load.fixed_base = true;
      try {
        const UrdfModel gripper = UrdfModel::load(resolved.gripper_urdf.string(), world, load);
        limit = effort_limits.emplace(resolved.gripper_urdf, gripper.joint_effort_limit(GripperHandle::kLeftFingerJoint))
                    .first;
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(spec.source.string() + ": trial " + std::to_string(trial.index) + " " +
                                    json_text(trial.inputs) + ": " + e.what());
      }
    }
    if (!(resolved.grip_force <= limit->second))
      throw std::invalid_argument(spec.source.string() + ": trial " + std::to_string(trial.index) + " " +
                                  json_text(trial.inputs) + ": grip_force: must be <= " + exact_number(limit->second) +
                                  " N, the gripper's <limit effort> (got " + exact_number(resolved.grip_force) + ")");
  }
}

}  // namespace softfinger::sim
