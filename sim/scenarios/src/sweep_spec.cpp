// The sweep spec (sweep.hpp): read as JSON or YAML, checked key by key, expanded into trials.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <random>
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
// The random perturbation of the grasp and the number of its draws per grid point: not axes (one
// value per grid), but merged over the top level as the axes are.
constexpr std::array<std::string_view, 2> kPerturbationKeys{"perturbation", "samples"};
constexpr std::array<std::string_view, 3> kPerturbationFields{"position", "angle", "seed"};
// The seed is a whole number a double holds exactly (YAML's numbers arrive as doubles).
constexpr double kLargestSeed = 9007199254740991.0;  // 2^53 - 1
// A spec that expands to more trials than this is refused (a typo in a count would otherwise
// fill the memory before the first trial runs).
constexpr long kMaxTrials = 100'000;

std::string expected_keys() {
  std::string keys;
  for (const Axis& a : kAxes) {
    keys += a.key;
    keys += ", ";
  }
  return keys + "perturbation, samples, trials, name, description";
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
      const bool free = std::find(kFreeText.begin(), kFreeText.end(), key) != kFreeText.end() ||
                        std::find(kPerturbationKeys.begin(), kPerturbationKeys.end(), key) != kPerturbationKeys.end();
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

  // A whole number given as a JSON integer or as a double without a fraction (YAML's), or nullopt.
  static std::optional<double> whole(const nlohmann::json& v) {
    if (!v.is_number()) return std::nullopt;
    const double x = v.get<double>();
    if (!std::isfinite(x) || std::floor(x) != x) return std::nullopt;
    return x;
  }

  // The grid's `perturbation` mapping {position, angle, seed}, checked; none without the key.
  std::optional<SweepPerturbation> perturbation(const nlohmann::json& grid) const {
    const auto it = grid.find("perturbation");
    if (it == grid.end()) return std::nullopt;
    if (!it->is_object())
      fail("perturbation", "must be a mapping of position (m), angle (deg) and seed (got " + json_text(*it) + ")");
    for (const auto& item : it->items())
      if (std::find(kPerturbationFields.begin(), kPerturbationFields.end(), item.key()) == kPerturbationFields.end())
        fail("perturbation." + item.key(), "unknown key (expected position, angle, seed)");
    SweepPerturbation p;
    const auto bound = [&](const char* key, double largest, const std::string& what) {
      const auto field = it->find(key);
      if (field == it->end()) return 0.0;
      const std::string name = std::string("perturbation.") + key;
      if (!field->is_number()) fail(name, "expected a number (got " + json_text(*field) + ")");
      const double value = field->get<double>();
      if (!(value >= 0.0 && value <= largest))
        fail(name, what + " from 0 to " + exact_number(largest) + " (got " + json_text(*field) + ")");
      return value;
    };
    // The position's bound is the objects' own (each trial's shift is checked as simulate's
    // --grasp-shift-x and -z are); 1 m only keeps a typo out.
    p.position = bound("position", 1.0, "the largest shift along x and along z, metres");
    p.angle_deg = bound("angle", kMaxGraspAngleDeg, "the largest turn about the grip axis, degrees");
    const auto seed = it->find("seed");
    if (seed == it->end()) fail("perturbation.seed", "required (a whole number: the draws are made from it)");
    const std::optional<double> value = whole(*seed);
    if (!value || *value < 0.0 || *value > kLargestSeed)
      fail("perturbation.seed", "must be a whole number from 0 to " + exact_number(kLargestSeed) + " (got " +
                                    json_text(*seed) + ")");
    p.seed = static_cast<std::uint64_t>(*value);
    return p;
  }

  // The grid's `samples`: draws of the perturbation per grid point; 1 without the key.
  long samples(const nlohmann::json& grid, bool perturbed) const {
    const auto it = grid.find("samples");
    if (it == grid.end()) return 1;
    if (!perturbed) fail("samples", "needs a perturbation to draw (perturbation: {position, angle, seed})");
    const std::optional<double> n = whole(*it);
    if (!n || *n < 1.0 || *n > double(kMaxTrials))
      fail("samples", "must be a whole number from 1 to " + std::to_string(kMaxTrials) + " (got " + json_text(*it) +
                          ")");
    return static_cast<long>(*n);
  }

  void expand(const nlohmann::json& grid, SweepSpec& spec) {
    for (const std::string_view required : {"scenario", "fingertip"})
      if (!grid.contains(std::string(required))) fail(std::string(required), "required");
    const std::optional<SweepPerturbation> perturbed = perturbation(grid);
    const long draws = samples(grid, perturbed.has_value());
    std::vector<std::vector<nlohmann::json>> axis_values;
    double grid_trials = double(draws);
    for (const Axis& axis : kAxes) {
      axis_values.push_back(values(grid, axis, ""));
      grid_trials *= double(axis_values.back().size());
    }
    const double count = double(spec.total_trials) + grid_trials;
    if (count > double(kMaxTrials))
      fail("", "expands to " + exact_number(count) + " trials, more than " + std::to_string(kMaxTrials));
    std::vector<std::size_t> at(kAxes.size(), 0);
    while (true) {
      // The draws vary fastest, after grip_force: each its own trial, drawn by its index.
      for (long sample = 0; sample < draws; ++sample) {
        const long index = spec.total_trials++;
        if (shard_ && !shard_->holds(index)) continue;
        nlohmann::json inputs = nlohmann::json::object();
        for (std::size_t a = 0; a < kAxes.size(); ++a)
          if (!axis_values[a][at[a]].is_null()) inputs[std::string(kAxes[a].key)] = axis_values[a][at[a]];
        if (perturbed) inputs["perturbation"] = grid.at("perturbation");
        if (grid.contains("samples")) inputs["sample"] = sample;
        SweepTrial trial;
        trial.index = index;
        trial.inputs = inputs;
        trial.options = options(inputs, trial.index, perturbed);
        spec.trials.push_back(std::move(trial));
      }
      std::size_t a = kAxes.size();
      while (a > 0 && ++at[a - 1] == axis_values[a - 1].size()) at[--a] = 0;
      if (a == 0) break;
    }
  }

  // The scenario options of one trial's inputs; a value outside its range names the key.
  ScenarioOptions options(const nlohmann::json& inputs, long index, const std::optional<SweepPerturbation>& perturbed) {
    ScenarioOptions o;
    o.urdf_dir = urdf_dir_;
    if (perturbed) o.grasp = draw_grasp_perturbation(*perturbed, index);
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

GraspPerturbation draw_grasp_perturbation(const SweepPerturbation& perturbation, long trial) {
  // mt19937_64 and seed_seq are specified to the bit by the standard (the distributions are not):
  // every standard library draws the same numbers from the same seed and trial.
  const auto seed = perturbation.seed;
  const auto index = static_cast<std::uint64_t>(trial);
  std::seed_seq sequence{std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32),
                         std::uint32_t(index & 0xffffffffu), std::uint32_t(index >> 32)};
  std::mt19937_64 engine(sequence);
  // Uniform from -largest to largest: the top 54 bits of a draw as an integer from -2^53 to
  // 2^53 - 1, exactly a double, times 2^-53 (exact: [-1, 1)) times largest (one rounding, which
  // can round the top value up to largest itself).
  const auto uniform = [&engine](double largest) {
    const auto bits = static_cast<std::int64_t>(engine() >> 10);
    const double unit = double(bits - (std::int64_t(1) << 53)) * 0x1.0p-53;
    return largest == 0.0 ? 0.0 : largest * unit;
  };
  GraspPerturbation drawn;  // drawn in this order, one statement each
  drawn.shift_x = uniform(perturbation.position);
  drawn.shift_z = uniform(perturbation.position);
  drawn.angle_deg = uniform(perturbation.angle_deg);
  return drawn;
}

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
