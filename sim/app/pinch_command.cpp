// `softfinger pinch`: the canonical pinch scene (sim/pinch_scene.hpp): slip onset of
// a box held between two fingertips under a combined tangential force and torque, creep at 90 %
// of capacity, and the sliding direction; with the soft-finger plugin or Bullet's own friction.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "solver_options.hpp"
#include "softfinger/models/fingertip.hpp"
#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/fingertip_json.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace {

struct PinchCommandOptions {
  std::string fingertip;
  double grip_force = 5.0;
  double mu = 0.8;
  double k = 2.0;
  double mass = 0.1;
  double load_angle = 45.0;
  double load_azimuth = 0.0;
  std::string friction = "soft";
  std::string limit_surface = "ellipse";
  std::string format = "text";
  std::string object = "box";
  double object_radius = 0.02;
  double object_axis = 90.0;
  double fingertip_tilt = 0.0;
  bool multibody = false;
  bool object_radius_given = false, object_axis_given = false;
};

softfinger::sim::PinchObject parse_object(const std::string& name) {
  if (name == "box") return softfinger::sim::PinchObject::box;
  if (name == "sphere") return softfinger::sim::PinchObject::sphere;
  if (name == "cylinder") return softfinger::sim::PinchObject::cylinder;
  throw std::invalid_argument("--object: unknown object '" + name + "' (expected box, sphere or cylinder)");
}

std::string_view object_name(softfinger::sim::PinchObject object) {
  switch (object) {
    case softfinger::sim::PinchObject::box: return "box";
    case softfinger::sim::PinchObject::sphere: return "sphere";
    case softfinger::sim::PinchObject::cylinder: return "cylinder";
    case softfinger::sim::PinchObject::hull: return "hull";
    case softfinger::sim::PinchObject::disc: return "disc";
    case softfinger::sim::PinchObject::prism: return "prism";
  }
  return "?";
}

softfinger::sim::PinchSceneOptions scene_options(const PinchCommandOptions& o) {
  using namespace softfinger;
  sim::PinchSceneOptions scene;
  scene.fingertip.shape = sim::parse_shape_option(o.fingertip, "--fingertip");
  models::require_positive(o.grip_force, "--grip-force");
  models::require_friction_coefficient(o.mu, "--mu");
  models::require_shape_factor(o.k, "--k");
  models::require_positive(o.mass, "--mass");
  if (!(o.load_angle >= 0.0 && o.load_angle <= 90.0))
    throw std::invalid_argument("--load-angle: must be in [0, 90] degrees (got " +
                                sim::exact_number(o.load_angle) + ")");
  if (!std::isfinite(o.load_azimuth))
    throw std::invalid_argument("--load-azimuth: must be a finite number of degrees (got " +
                                sim::exact_number(o.load_azimuth) + ")");
  scene.object = parse_object(o.object);
  if (o.object_radius_given && scene.object == sim::PinchObject::box)
    throw std::invalid_argument("--object-radius: only with --object sphere or cylinder (got box)");
  if (o.object_axis_given && scene.object != sim::PinchObject::cylinder)
    throw std::invalid_argument("--object-axis: only with --object cylinder (got " + o.object + ")");
  models::require_positive(o.object_radius, "--object-radius");
  if (!std::isfinite(o.object_axis))
    throw std::invalid_argument("--object-axis: must be a finite number of degrees (got " +
                                sim::exact_number(o.object_axis) + ")");
  if (!(o.fingertip_tilt >= 0.0 && o.fingertip_tilt < 60.0))
    throw std::invalid_argument("--fingertip-tilt: must be in [0, 60) degrees (got " +
                                sim::exact_number(o.fingertip_tilt) + ")");
  if (o.fingertip_tilt > 0.0 && scene.fingertip.shape != models::FingertipShape::hemicylinder)
    throw std::invalid_argument("--fingertip-tilt: only a hemicylinder has an axis to tilt (got " + o.fingertip + ")");
  if (o.fingertip_tilt > 0.0 && scene.object != sim::PinchObject::box)
    throw std::invalid_argument("--fingertip-tilt: only with --object box (got " + o.object + ")");
  if (o.multibody && o.fingertip_tilt > 0.0)
    throw std::invalid_argument("--multibody: not with --fingertip-tilt (the fingers' joints are along the grip)");
  scene.multibody = o.multibody;
  scene.fingertip_tilt_deg = o.fingertip_tilt;
  scene.object_radius = o.object_radius;
  scene.object_axis_deg = o.object_axis;
  scene.fingertip.mu = o.mu;
  scene.fingertip.k = o.k;
  scene.fingertip.limit_surface = models::parse_limit_surface(o.limit_surface);
  scene.load_azimuth_deg = o.load_azimuth;
  // The contact-size law holds for a small patch (docs/model.md section 9: a <= R/2); beyond it
  // the pinch would report a model it is not.
  const models::ContactSizeLaw law = models::contact_size_law(scene.fingertip);
  const double largest = law.normal_force(0.5 * scene.fingertip.radius);
  if (law.half_width(o.grip_force) > 0.5 * scene.fingertip.radius) {
    const auto short_number = [](double v) {
      std::ostringstream out;
      out << std::setprecision(4) << v;
      return out.str();
    };
    throw std::invalid_argument("--grip-force: " + short_number(o.grip_force) + " N gives a contact half-width of " +
                                short_number(law.half_width(o.grip_force)) + " m, beyond the model's R/2 = " +
                                short_number(0.5 * scene.fingertip.radius) + " m: at most " + short_number(largest) +
                                " N for this fingertip");
  }
  scene.grip_force = o.grip_force;
  scene.box_mass = o.mass;
  scene.load_angle_deg = o.load_angle;
  scene.friction = o.friction == "native" ? sim::PinchFriction::native : sim::PinchFriction::soft;
  return scene;
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? softfinger::sim::json_number(*value) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const softfinger::sim::PinchResult& r) {
  using softfinger::sim::json_number;
  nlohmann::json out;
  softfinger::plugin::FingertipDescription tip = r.scene.fingertip;
  tip.axis = {0.0, 1.0, 0.0};
  out["fingertip"] = softfinger::sim::fingertip_json(tip);
  out["grip_force"] = json_number(r.scene.grip_force);
  out["a"] = json_number(r.capacity.half_width);
  out["beta"] = json_number(r.capacity.beta);
  out["lambda"] = json_number(r.capacity.pitch);
  out["object"] = std::string(object_name(r.scene.object));
  if (r.scene.object != softfinger::sim::PinchObject::box) out["object_radius"] = json_number(r.scene.object_radius);
  if (r.scene.object == softfinger::sim::PinchObject::cylinder)
    out["object_axis_deg"] = json_number(r.scene.object_axis_deg);
  out["patch_shape"] = std::string(softfinger::models::to_string(r.capacity.shape));
  out["b"] = json_number(r.capacity.semi_minor);
  out["l"] = json_number(r.capacity.half_length);
  out["fingertip_tilt_deg"] = json_number(r.scene.fingertip_tilt_deg);
  out["patch_centre_along_axis"] = json_number(r.capacity.centre_along_axis);
  out["indentation"] = json_number(r.capacity.indentation);
  out["force_capacity"] = json_number(r.capacity.force);
  out["torque_capacity"] = json_number(r.capacity.torque);
  out["load_angle_deg"] = json_number(r.scene.load_angle_deg);
  out["load_azimuth_deg"] = json_number(r.scene.load_azimuth_deg);
  out["predicted_load_fraction"] = json_number(r.capacity.predicted_load_fraction);
  out["slip_load_fraction"] = optional_number(r.slip_load_fraction);
  out["creep"] = {{"load_fraction", json_number(r.creep.load_fraction)},
                  {"duration_s", json_number(r.creep.duration_s)},
                  {"slide_m", json_number(r.creep.slide_m)},
                  {"spin_rad", json_number(r.creep.spin_rad)}};
  out["normality_angle_deg"] = optional_number(r.normality_angle_deg);
  out["friction"] = r.scene.friction == softfinger::sim::PinchFriction::native ? "native" : "soft";
  out["multibody"] = r.scene.multibody;
  out["steps"] = r.steps;
  out["dt"] = json_number(r.scene.time_step);
  return out;
}

std::string to_text(const softfinger::sim::PinchResult& r) {
  using softfinger::sim::exact_number;
  std::string text;
  const auto line = [&](const std::string& name, const std::string& value) {
    text += name + ": " + value + "\n";
  };
  line("fingertip", std::string(softfinger::models::to_string(r.scene.fingertip.shape)));
  line("friction", r.scene.friction == softfinger::sim::PinchFriction::native ? "native" : "soft");
  if (r.scene.multibody) line("fingers", "multibody links (btMultiBodyDynamicsWorld)");
  line("grip force (N)", exact_number(r.scene.grip_force));
  line("object", std::string(object_name(r.scene.object)) +
                     (r.scene.object == softfinger::sim::PinchObject::box ? ""
                                                                          : ", radius " + exact_number(r.scene.object_radius) + " m") +
                     (r.scene.object == softfinger::sim::PinchObject::cylinder
                          ? ", axis " + exact_number(r.scene.object_axis_deg) + " deg from the hemicylinder's"
                          : ""));
  line("patch", std::string(softfinger::models::to_string(r.capacity.shape)));
  line("a (m)", exact_number(r.capacity.half_width));
  if (r.capacity.shape == softfinger::models::PatchShape::ellipse) line("b (m)", exact_number(r.capacity.semi_minor));
  if (r.capacity.shape == softfinger::models::PatchShape::rectangle) {
    line("l (m)", exact_number(r.capacity.half_length));
    line("patch centre along the axis (m)", exact_number(r.capacity.centre_along_axis));
    line("indentation (m)", exact_number(r.capacity.indentation));
  }
  if (r.scene.fingertip_tilt_deg > 0.0) line("fingertip tilt (deg)", exact_number(r.scene.fingertip_tilt_deg));
  line("beta", exact_number(r.capacity.beta));
  line("lambda", exact_number(r.capacity.pitch));
  line("force capacity (N)", exact_number(r.capacity.force));
  line("torque capacity (N m)", exact_number(r.capacity.torque));
  line("limit surface", std::string(softfinger::models::to_string(r.scene.fingertip.limit_surface)));
  line("load angle (deg)", exact_number(r.scene.load_angle_deg));
  line("load azimuth (deg)", exact_number(r.scene.load_azimuth_deg));
  line("predicted slip load fraction", exact_number(r.capacity.predicted_load_fraction));
  line("slip load fraction", r.slip_load_fraction ? exact_number(*r.slip_load_fraction) : "none");
  line("creep at 90 % for 1 s: slide (m)", exact_number(r.creep.slide_m));
  line("creep at 90 % for 1 s: spin (rad)", exact_number(r.creep.spin_rad));
  line("normality angle (deg)", r.normality_angle_deg ? exact_number(*r.normality_angle_deg) : "none");
  line("steps", std::to_string(r.steps));
  line("dt (s)", exact_number(r.scene.time_step));
  return text;
}

void run(const PinchCommandOptions& options) {
  const softfinger::sim::PinchResult result = softfinger::sim::run_pinch(scene_options(options));
  softfinger::app::print_report(options.format, [&] { return to_json(result); },
                                [&] { return to_text(result); });
}

void setup_pinch(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "pinch", "Box (or sphere, cylinder) pinched between two fingertips: slip onset, creep and sliding direction");
  auto options = std::make_shared<PinchCommandOptions>();
  command->add_option("--fingertip", options->fingertip, "hemicylinder or hemisphere")->required();
  command->add_option("--grip-force", options->grip_force, "Grip force N per fingertip (N, > 0, up to the force at which a reaches R/2)")
      ->capture_default_str();
  command->add_option("--mu", options->mu, "Friction coefficient, 0 <= mu <= 10")->capture_default_str();
  command->add_option("--k", options->k, "Pressure shape factor, 0.1 <= k <= inf")->capture_default_str();
  command->add_option("--mass", options->mass, "Box mass (kg, > 0)")->capture_default_str();
  command->add_option("--load-angle", options->load_angle,
                      "Direction theta of the load in the normalised limit-surface plane (deg)")
      ->capture_default_str();
  command->add_option("--load-azimuth", options->load_azimuth,
                      "Direction alpha of the tangential load in the contact plane, from across the "
                      "hemicylinder's axis towards along it (deg)")
      ->capture_default_str();
  command->add_option("--object", options->object,
                      "What is pinched: box (flat faces), sphere or cylinder (the patch from both curvatures)")
      ->capture_default_str();
  CLI::Option* radius = command->add_option("--object-radius", options->object_radius,
                                            "The sphere's or the cylinder's radius (m, > 0)");
  radius->capture_default_str();
  CLI::Option* axis = command->add_option("--object-axis", options->object_axis,
                      "The cylinder's axis in the contact plane, from the hemicylinder's axis (deg): 0 along, 90 "
                      "crossed");
  axis->capture_default_str();
  command->add_option("--fingertip-tilt", options->fingertip_tilt,
                      "A hemicylinder's axis tilted out of the box's face (deg, [0, 60)): only the part of its "
                      "length near the lower end touches")
      ->capture_default_str();
  command->add_flag("--multibody", options->multibody,
                    "The fingertips as links of Featherstone multibodies (btMultiBodyDynamicsWorld, "
                    "MultiBodySoftFingerSolver), each on a prismatic joint along the grip");
  softfinger::app::add_friction_option(*command, options->friction, "Bullet's");
  softfinger::app::add_limit_surface_option(*command, options->limit_surface);
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  softfinger::app::on_run(*command, [options, radius, axis] {
    options->object_radius_given = radius->count() > 0;
    options->object_axis_given = axis->count() > 0;
    run(*options);
  });
}

const softfinger::app::CommandRegistration registration{"pinch", setup_pinch};

}  // namespace
