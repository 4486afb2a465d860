// `softfinger compare` (compare.hpp): both fingertip shapes through release, pivot and
// wrist-rotate, the normalised and the physical comparison, and the data of two figures.
#include "softfinger/sim/compare.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/fingertip_json.hpp"

namespace softfinger::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr int kCurvePoints = 60;
constexpr double kLargestGripForce = 20.0;  // N, the gripper URDFs' <limit effort>
constexpr double kLargestOffset = 0.14;     // m, inside the 300 mm bar
// The integrated torque capacity's bisection stops at this relative width: far below what a
// figure shows.
constexpr double kMomentBracket = 1e-7;

// One simulation of the comparison.
struct Request {
  Scenario scenario;
  models::FingertipShape shape;
  std::optional<double> grip, offset;
  plugin::ContactFriction friction = plugin::ContactFriction::soft;
  bool operator==(const Request&) const = default;
};

// Every simulation in the order run_compare reads them: per shape, release (and its native
// twin), the pivot offsets (the table's with its native twin), the wrist-rotate offsets (ditto).
std::vector<Request> plan(const CompareOptions& options, const std::vector<double>& pivot_offsets,
                          const std::vector<double>& wrist_offsets) {
  using plugin::ContactFriction;
  std::vector<Request> requests;
  for (const auto shape : {models::FingertipShape::hemicylinder, models::FingertipShape::hemisphere}) {
    requests.push_back({Scenario::release, shape, std::nullopt, std::nullopt});
    if (options.native_columns)
      requests.push_back({Scenario::release, shape, std::nullopt, std::nullopt, ContactFriction::native});
    for (const double e : pivot_offsets) {
      requests.push_back({Scenario::pivot, shape, std::nullopt, e});
      if (e == options.offset && options.native_columns)
        requests.push_back({Scenario::pivot, shape, std::nullopt, e, ContactFriction::native});
    }
    for (const double e : wrist_offsets) {
      requests.push_back({Scenario::wrist_rotate, shape, options.grip_force, e});
      if (e == options.offset && options.native_columns)
        requests.push_back({Scenario::wrist_rotate, shape, options.grip_force, e, ContactFriction::native});
    }
  }
  return requests;
}

// Runs the planned simulations on CompareOptions::jobs threads (they are independent, and each
// is deterministic), then hands the results out in plan order.
class Runner {
 public:
  Runner(const CompareOptions& options, std::vector<Request> requests)
      : options_(options), requests_(std::move(requests)), results_(requests_.size()) {
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const int jobs = std::clamp(options.jobs > 0 ? options.jobs : int(hardware), 1, int(requests_.size()));
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex lock;
    const auto worker = [&] {
      for (std::size_t i; (i = next++) < requests_.size();) {
        {
          std::lock_guard guard(lock);
          if (failure) return;
          if (options_.progress) options_.progress(++started_, int(requests_.size()), label(requests_[i]));
        }
        try {
          results_[i] = run_scenario(scenario_options(requests_[i]));
        } catch (...) {
          std::lock_guard guard(lock);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> threads;
    for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
  }

  // The next result in plan order; `request` must be the planned one.
  const ScenarioResult& run(Scenario scenario, models::FingertipShape shape, std::optional<double> grip,
                            std::optional<double> offset,
                            plugin::ContactFriction friction = plugin::ContactFriction::soft) {
    const Request request{scenario, shape, grip, offset, friction};
    if (taken_ >= requests_.size() || !(requests_[taken_] == request))
      throw std::logic_error("compare: the results are read in another order than planned");
    return results_[taken_++];
  }
  // The same with Bullet's own friction, if the native columns are asked for.
  const ScenarioResult* native(Scenario scenario, models::FingertipShape shape,
                               std::optional<double> grip, std::optional<double> offset) {
    if (!options_.native_columns) return nullptr;
    return &run(scenario, shape, grip, offset, plugin::ContactFriction::native);
  }
  int done() const { return int(requests_.size()); }

 private:
  ScenarioOptions scenario_options(const Request& r) const {
    ScenarioOptions o;
    o.scenario = r.scenario;
    o.shape = r.shape;
    o.urdf_dir = options_.urdf_dir;
    o.grip_force = r.grip;
    o.offset = r.offset;
    o.solver_iterations = options_.solver_iterations;
    o.joint_coupling = options_.joint_coupling;
    o.friction = r.friction;
    o.limit_surface = options_.limit_surface;
    return o;
  }
  static std::string label(const Request& r) {
    std::string what = std::string(to_string(r.scenario)) + " " + std::string(models::to_string(r.shape));
    if (r.offset) what += " e=" + fixed_number(*r.offset, 3) + " m";
    if (r.friction == plugin::ContactFriction::native) what += " (Bullet's friction)";
    return what;
  }

  const CompareOptions& options_;
  std::vector<Request> requests_;
  std::vector<ScenarioResult> results_;
  std::size_t taken_ = 0;
  int started_ = 0;
};

// The comparison's entry of a scenario's main quantity (onset force or angle); measured only if
// the run slipped.
CompareEntry entry(const ScenarioResult& r) {
  const MainQuantity q = main_quantity(r.outcome);
  CompareEntry e;
  e.predicted = q.predicted;
  if (r.slipped) e.measured = q.measured;
  e.predicted_ellipse = q.predicted_ellipse;
  e.predicted_integrated = q.predicted_integrated;
  return e;
}

// The grip-force ramps report a grasp that slips before they start as slipped at the start.
void set_native(CompareEntry& e, const ScenarioResult* native) {
  if (native == nullptr) return;
  const MainQuantity q = main_quantity(native->outcome);
  if (native->slipped) e.native = q.measured;
  e.native_slipped_at_start = native->slipped && !e.native && q.slipped_at_start;
}

// Moment the pair holds with the weight shared as tangential load, each patch carrying W / 2 in
// `direction`: on the ellipse 2 lambda a mu N sqrt(1 - (W / (2 mu N))^2) (docs/model.md section 6);
// on the integrated surface (section 10) by bisection on the moment with the surface's radius by
// integration (patch_utilisation).
double torque_capacity(const plugin::FingertipDescription& fingertip, double contact_length,
                       double weight, double grip_force, InPlaneDirection direction) {
  const PatchCapacity cap = patch_capacity(fingertip, contact_length, grip_force);
  if (fingertip.limit_surface == models::LimitSurfaceKind::ellipse)
    return 2.0 * models::EllipticLimitSurface{cap.force_limit, cap.moment_limit}.moment_at(0.5 * weight);
  if (!(0.5 * weight < cap.force_limit)) return 0.0;
  const auto utilisation = [&](double moment) {
    return patch_utilisation(fingertip, contact_length, grip_force, {0.5 * weight, direction, moment});
  };
  double low = 0.0, high = cap.moment_limit;
  while (utilisation(high) <= 1.0) low = high, high *= 2.0;
  while (high - low > kMomentBracket * high) {
    const double mid = 0.5 * (low + high);
    (utilisation(mid) <= 1.0 ? low : high) = mid;
  }
  return low + high;  // twice the patch's moment
}

models::LimitSurfaceKind other_surface(models::LimitSurfaceKind surface) {
  return surface == models::LimitSurfaceKind::ellipse ? models::LimitSurfaceKind::integrated
                                                       : models::LimitSurfaceKind::ellipse;
}

std::string surface_title(models::LimitSurfaceKind surface) {
  return surface == models::LimitSurfaceKind::ellipse ? "ellipse" : "integrated surface";
}

int colour(models::FingertipShape shape) {
  return shape == models::FingertipShape::hemicylinder ? 0 : 1;
}

std::string shape_name(models::FingertipShape shape) {
  return std::string(models::to_string(shape));
}

}  // namespace

CompareResult run_compare(const CompareOptions& options) {
  // Every input is checked here, before the first simulation (a scenario would refuse a grip
  // force above the gripper's <limit effort> only once its scene is built).
  models::require_positive(options.grip_force, "--grip-force");
  if (!(options.grip_force <= kLargestGripForce))
    throw std::invalid_argument("--grip-force: must be <= " + exact_number(kLargestGripForce) +
                                " N, the gripper URDFs' <limit effort> (got " +
                                exact_number(options.grip_force) + ")");
  if (options.jobs < 0)
    throw std::invalid_argument("--jobs: must be >= 0 (got " + std::to_string(options.jobs) + ")");
  if (!(options.offset > 0.0 && options.offset <= kLargestOffset))
    throw std::invalid_argument("--offset: must be in (0, " + exact_number(kLargestOffset) +
                                "] m (got " + exact_number(options.offset) + ")");
  const auto wall_start = std::chrono::steady_clock::now();
  CompareResult result;
  result.options = options;
  std::vector<double> pivot_offsets = options.pivot_offsets, wrist_offsets = options.wrist_offsets;
  pivot_offsets.push_back(options.offset);
  wrist_offsets.push_back(options.offset);
  std::sort(pivot_offsets.begin(), pivot_offsets.end());
  std::sort(wrist_offsets.begin(), wrist_offsets.end());
  Runner runner(options, plan(options, pivot_offsets, wrist_offsets));

  PlotPanel torque_panel;
  torque_panel.title = "Torque capacity of the pair with the bar's weight shared";
  torque_panel.x_label = "grip force N (N)";
  torque_panel.y_label = "moment about the grip axis (N m)";
  torque_panel.key_position = "top left";
  PlotPanel angle_panel;
  angle_panel.title =
      "Slip angle in wrist-rotate at N = " + fixed_number(options.grip_force, 1) + " N";
  angle_panel.x_label = "centre-of-mass offset e (mm)";
  angle_panel.y_label = "slip angle from hanging (deg)";
  double weight = 0.0;
  std::vector<PlotSeries> other_torque, other_angle;  // the other surface's model curves

  const models::FingertipShape shapes[] = {models::FingertipShape::hemicylinder,
                                           models::FingertipShape::hemisphere};
  for (int i = 0; i < 2; ++i) {
    ShapeComparison& s = result.shapes[i];
    s.shape = shapes[i];
    const ScenarioResult& release =
        runner.run(Scenario::release, s.shape, std::nullopt, std::nullopt);
    s.release_force = entry(release);
    set_native(s.release_force, runner.native(Scenario::release, s.shape, std::nullopt, std::nullopt));

    InPlaneDirection pivot_direction, wrist_hanging, wrist_level;  // the weight in the patch
    PlotSeries torque_measured{shape_name(s.shape) + " measured (pivot onsets)",
                               SeriesStyle::integrated,
                               colour(s.shape),
                               {}};
    for (const double e : pivot_offsets) {
      const ScenarioResult& pivot = runner.run(Scenario::pivot, s.shape, std::nullopt, e);
      s.fingertip = pivot.fingertip;
      s.contact_length = pivot.contact_length;
      pivot_direction = pivot.weight_direction;
      result.mass = pivot.mass;
      weight = pivot.mass * kGravity;
      if (e == options.offset) {
        s.pivot_force = entry(pivot);
        set_native(s.pivot_force, runner.native(Scenario::pivot, s.shape, std::nullopt, e));
      }
      if (const auto N = entry(pivot).measured) torque_measured.points.push_back({*N, weight * e});
    }

    PlotSeries angle_measured{
        shape_name(s.shape) + " measured", SeriesStyle::integrated, colour(s.shape), {}};
    for (const double e : wrist_offsets) {
      const ScenarioResult& wrist =
          runner.run(Scenario::wrist_rotate, s.shape, options.grip_force, e);
      wrist_hanging = wrist.weight_direction;
      wrist_level = wrist.weight_direction_level;
      if (e == options.offset) {
        s.wrist_angle = entry(wrist);
        set_native(s.wrist_angle, runner.native(Scenario::wrist_rotate, s.shape, options.grip_force, e));
      }
      if (const auto angle = entry(wrist).measured) angle_measured.points.push_back({1e3 * e, *angle / kDegree});
    }

    s.normalised_pitch =
        models::SoftFingerLaw(s.fingertip, models::PitchSource::integration).pitch(1.0);
    s.physical = patch_capacity(s.fingertip, s.contact_length, options.grip_force);

    // Model curves on both surfaces, the fingertips' own first (with the measured points), the
    // other's after both shapes.
    for (const models::LimitSurfaceKind surface : {s.fingertip.limit_surface, other_surface(s.fingertip.limit_surface)}) {
      const plugin::FingertipDescription tip = with_limit_surface(s.fingertip, surface);
      const SeriesStyle style = surface == models::LimitSurfaceKind::ellipse ? SeriesStyle::ellipse : SeriesStyle::profile;
      const std::string title = shape_name(s.shape) + " model, " + surface_title(surface);
      // From just above the release onset (no torque capacity below it).
      PlotSeries torque_model{title, style, colour(s.shape), {}};
      const double lowest = release_onset_force(s.fingertip.mu, weight);
      for (int j = 0; j < kCurvePoints; ++j) {
        const double N = lowest * std::pow(kLargestGripForce / lowest, double(j) / (kCurvePoints - 1));
        torque_model.points.push_back({N, torque_capacity(tip, s.contact_length, weight, N, pivot_direction)});
      }
      // theta* reaches 90 degrees at e_min = M_cap / W (the weight then in its level direction):
      // from there, denser where theta* changes fast.
      PlotSeries angle_model{title, style, colour(s.shape), {}};
      const double smallest =
          torque_capacity(tip, s.contact_length, weight, options.grip_force, wrist_level) / weight;
      angle_model.points.push_back({1e3 * smallest, 90.0});
      for (int j = 1; j < kCurvePoints; ++j) {
        const double e = smallest * std::pow(kLargestOffset / smallest, double(j) / (kCurvePoints - 1));
        if (const auto angle = wrist_rotate_onset_angle(tip, s.contact_length, weight, e, options.grip_force,
                                                        wrist_hanging, wrist_level))
          angle_model.points.push_back({1e3 * e, *angle / kDegree});
      }
      const bool own = surface == s.fingertip.limit_surface;
      (own ? torque_panel.series : other_torque).push_back(std::move(torque_model));
      (own ? angle_panel.series : other_angle).push_back(std::move(angle_model));
      if (own) {
        torque_panel.series.push_back(std::move(torque_measured));
        angle_panel.series.push_back(std::move(angle_measured));
      }
    }
  }
  for (PlotSeries& series : other_torque) torque_panel.series.push_back(std::move(series));
  for (PlotSeries& series : other_angle) angle_panel.series.push_back(std::move(series));
  angle_panel.y_range = {0.0, 90.0};
  result.torque_figure = {"torque-capacity",
                          "Hemicylinder against hemisphere: torque capacity",
                          900,
                          650,
                          {torque_panel}};
  result.angle_figure = {"slip-angle",
                         "Hemicylinder against hemisphere: wrist-rotate slip angle",
                         900,
                         650,
                         {angle_panel}};
  result.simulations = runner.done();
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

namespace {

std::string cell(const std::optional<double>& v, double scale, int decimals) {
  return v ? fixed_number(*v * scale, decimals) : "-";
}

std::string native_cell(const CompareEntry& e, double scale, int decimals) {
  return e.native_slipped_at_start ? "at once" : cell(e.native, scale, decimals);
}

std::string ratio_cell(const std::optional<double>& predicted,
                       const std::optional<double>& measured) {
  return predicted && measured && *predicted != 0.0 ? fixed_number(*measured / *predicted, 4)
                                                    : "-";
}

nlohmann::json ratio_json(const std::optional<double>& predicted,
                          const std::optional<double>& measured) {
  return predicted && measured && *predicted != 0.0 ? json_number(*measured / *predicted)
                                                    : nlohmann::json(nullptr);
}

nlohmann::json entry_json(const CompareEntry& e) {
  const auto number = [](const std::optional<double>& v) {
    return v ? json_number(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json out = {{"predicted", number(e.predicted)}, {"measured", number(e.measured)}};
  out["ratio"] = ratio_json(e.predicted, e.measured);
  out["predicted_ellipse"] = number(e.predicted_ellipse);
  out["predicted_integrated"] = number(e.predicted_integrated);
  // How far the paper's ellipse moves the prediction: ellipse / integrated - 1.
  out["ellipse_shift"] = ratio_json(e.predicted_integrated, e.predicted_ellipse).is_null()
                             ? nlohmann::json(nullptr)
                             : json_number(*e.predicted_ellipse / *e.predicted_integrated - 1.0);
  out["native"] = number(e.native);
  out["native_ratio"] = ratio_json(e.predicted, e.native);
  out["native_slipped_at_start"] = e.native_slipped_at_start;
  return out;
}

}  // namespace

std::string compare_text(const CompareResult& r) {
  const ShapeComparison& c = r.shapes[0];
  const ShapeComparison& s = r.shapes[1];
  std::vector<std::vector<std::string>> rows;
  const auto add = [&](const std::string& what, const CompareEntry ShapeComparison::*field,
                       double scale, int decimals) {
    const CompareEntry& a = c.*field;
    const CompareEntry& b = s.*field;
    rows.push_back({what, cell(a.predicted, scale, decimals), cell(a.measured, scale, decimals),
                    ratio_cell(a.predicted, a.measured), native_cell(a, scale, decimals),
                    ratio_cell(a.predicted, a.native), cell(b.predicted, scale, decimals),
                    cell(b.measured, scale, decimals), ratio_cell(b.predicted, b.measured),
                    native_cell(b, scale, decimals), ratio_cell(b.predicted, b.native)});
  };
  add("release: grip force at slip (N)", &ShapeComparison::release_force, 1.0, 4);
  add("pivot e=" + fixed_number(1e3 * r.options.offset, 0) + " mm: grip force (N)",
      &ShapeComparison::pivot_force, 1.0, 4);
  add("wrist-rotate N=" + fixed_number(r.options.grip_force, 1) + " N: angle (deg)",
      &ShapeComparison::wrist_angle, 1.0 / kDegree, 2);
  std::string text = format_text_table(
      "Slip onsets, bar " + fixed_number(r.mass, 3) +
          " kg (predicted from models/, measured in Bullet with the soft finger; native: with "
          "Bullet's own friction; 'at once': slipping before the ramp began)",
      {"scenario", "cyl pred", "cyl meas", "cyl ratio", "cyl native", "nat ratio", "sph pred",
       "sph meas", "sph ratio", "sph native", "nat ratio"},
      rows);
  text += "\n";
  std::vector<std::vector<std::string>> surface_rows;
  const auto add_surfaces = [&](const std::string& what, const CompareEntry ShapeComparison::*field,
                                double scale, int decimals) {
    std::vector<std::string> row{what};
    for (const ShapeComparison* shape : {&c, &s}) {
      const CompareEntry& e = shape->*field;
      row.push_back(cell(e.predicted_ellipse, scale, decimals));
      row.push_back(cell(e.predicted_integrated, scale, decimals));
      row.push_back(e.predicted_ellipse && e.predicted_integrated && *e.predicted_integrated != 0.0
                        ? fixed_number(100.0 * (*e.predicted_ellipse / *e.predicted_integrated - 1.0), 2) + " %"
                        : "-");
    }
    surface_rows.push_back(std::move(row));
  };
  add_surfaces("release: grip force at slip (N)", &ShapeComparison::release_force, 1.0, 4);
  add_surfaces("pivot e=" + fixed_number(1e3 * r.options.offset, 0) + " mm: grip force (N)",
               &ShapeComparison::pivot_force, 1.0, 4);
  add_surfaces("wrist-rotate N=" + fixed_number(r.options.grip_force, 1) + " N: angle (deg)",
               &ShapeComparison::wrist_angle, 1.0 / kDegree, 2);
  text += format_text_table(
      "The paper's ellipse against the integrated surface (docs/model.md section 10): predicted "
      "onsets, and how far the ellipse moves them (ellipse / integrated - 1); the fingertips slid on "
      "the " + surface_title(c.fingertip.limit_surface),
      {"scenario", "cyl ellipse", "cyl integr.", "cyl shift", "sph ellipse", "sph integr.", "sph shift"},
      surface_rows);
  text += "\n";
  const double area_c = std::numbers::pi * c.normalised_pitch / 4.0;
  const double area_s = std::numbers::pi * s.normalised_pitch / 4.0;
  text += format_text_table(
      "Normalised comparison (paper: beta = 1, same a; k = " + exact_number(c.fingertip.k) + ")",
      {"quantity", "hemicylinder", "hemisphere", "cyl / sph"},
      {{"lambda = m_z,max / (a mu N)", fixed_number(c.normalised_pitch, 6),
        fixed_number(s.normalised_pitch, 6),
        fixed_number(c.normalised_pitch / s.normalised_pitch, 4)},
       {"quarter-ellipse area", fixed_number(area_c, 6), fixed_number(area_s, 6),
        fixed_number(area_c / area_s, 4)},
       {"improvement (A_cyl - A_sph) / A_cyl",
        fixed_number(100.0 * (area_c - area_s) / area_c, 2) + " %", "", ""}});
  text += "\n";
  text += format_text_table(
      "Physical comparison (docs/model.md section 6) at N = " + fixed_number(r.options.grip_force, 2) +
          " N",
      {"quantity", "hemicylinder", "hemisphere", "cyl / sph"},
      {{"a (mm)", fixed_number(1e3 * c.physical.half_width, 4),
        fixed_number(1e3 * s.physical.half_width, 4),
        fixed_number(c.physical.half_width / s.physical.half_width, 4)},
       {"beta = l / a", fixed_number(c.physical.beta, 3), fixed_number(s.physical.beta, 3), ""},
       {"lambda", fixed_number(c.physical.pitch, 4), fixed_number(s.physical.pitch, 4),
        fixed_number(c.physical.pitch / s.physical.pitch, 4)},
       {"m_z,max per patch (N mm)", fixed_number(1e3 * c.physical.moment_limit, 3),
        fixed_number(1e3 * s.physical.moment_limit, 3),
        fixed_number(c.physical.moment_limit / s.physical.moment_limit, 4)},
       {"pivot onset grip force, predicted (N)", cell(c.pivot_force.predicted, 1.0, 4),
        cell(s.pivot_force.predicted, 1.0, 4),
        c.pivot_force.predicted && s.pivot_force.predicted
            ? fixed_number(*c.pivot_force.predicted / *s.pivot_force.predicted, 4)
            : "-"},
       {"pivot onset grip force, measured (N)", cell(c.pivot_force.measured, 1.0, 4),
        cell(s.pivot_force.measured, 1.0, 4),
        c.pivot_force.measured && s.pivot_force.measured
            ? fixed_number(*c.pivot_force.measured / *s.pivot_force.measured, 4)
            : "-"}});
  text += "\n" + std::to_string(r.simulations) + " simulations in " + fixed_number(r.wall_s, 1) +
          " s\n";
  return text;
}

nlohmann::json compare_json(const CompareResult& r) {
  nlohmann::json out;
  out["grip_force"] = json_number(r.options.grip_force);
  out["offset"] = json_number(r.options.offset);
  out["solver"] = {{"iterations", r.options.solver_iterations}, {"joint_coupling", r.options.joint_coupling}};
  out["bar_mass"] = json_number(r.mass);
  for (const ShapeComparison& s : r.shapes) {
    nlohmann::json shape;
    shape["fingertip"] = fingertip_json(s.fingertip);
    shape["release_grip_force"] = entry_json(s.release_force);
    shape["pivot_grip_force"] = entry_json(s.pivot_force);
    shape["wrist_rotate_angle_rad"] = entry_json(s.wrist_angle);
    shape["normalised"] = {{"beta", 1.0}, {"lambda", json_number(s.normalised_pitch)}};
    shape["physical"] = {{"half_width", json_number(s.physical.half_width)},
                         {"beta", json_number(s.physical.beta)},
                         {"lambda", json_number(s.physical.pitch)},
                         {"moment_limit", json_number(s.physical.moment_limit)}};
    out["shapes"][std::string(models::to_string(s.shape))] = shape;
  }
  const auto series_json = [](const FigureSpec& f) {
    nlohmann::json out = nlohmann::json::array();
    for (const PlotSeries& series : f.panels.at(0).series) {
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : series.points) points.push_back({json_number(p[0]), json_number(p[1])});
      out.push_back({{"title", series.title}, {"points", points}});
    }
    return out;
  };
  out["figures"] = {{"torque_capacity", series_json(r.torque_figure)},
                    {"slip_angle", series_json(r.angle_figure)}};
  out["simulations"] = r.simulations;
  out["wall_s"] = json_number(r.wall_s);
  return out;
}

}  // namespace softfinger::sim
