// `softfinger simulate`: one headless grasp scenario (sim/scenarios.hpp) with its
// model prediction and its measurement, as text or JSON, and optionally the time series as CSV.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "solver_options.hpp"
#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace {

struct SimulateCommandOptions {
  std::string scenario;
  std::string fingertip;
  std::string urdf;
  std::string object;
  std::optional<double> grip_force, mu, k, mass, offset, wrist_angle;
  softfinger::sim::GraspPerturbation grasp;  // --grasp-shift-x, --grasp-shift-z, --grasp-angle
  std::string format = "text";
  std::string trace;
  double dt = 1e-3;
  softfinger::app::SolverOptions solver;  // --iterations, --joint-coupling
  std::string warm_starting = "on", split_impulse = "on";
  bool randomize_order = false;
  std::string friction = "soft";
  std::optional<double> native_rolling_friction;
  std::string limit_surface;  // empty: the URDF's
};

softfinger::sim::ScenarioOptions scenario_options(const SimulateCommandOptions& o) {
  using namespace softfinger;
  sim::ScenarioOptions s;
  s.scenario = sim::parse_scenario(o.scenario, "--scenario");
  s.shape = sim::parse_shape_option(o.fingertip, "--fingertip");
  s.urdf_dir = softfinger::sim::urdf_directory();
  if (!o.urdf.empty()) s.gripper_urdf = o.urdf;
  if (!o.object.empty()) s.object = sim::parse_scenario_object(o.object, "--object");
  s.grip_force = o.grip_force;
  s.mu = o.mu;
  s.k = o.k;
  s.mass = o.mass;
  s.offset = o.offset;
  s.grasp = o.grasp;
  s.wrist_angle_deg = o.wrist_angle;
  s.record_trace = !o.trace.empty();
  s.solver_iterations = o.solver.iterations;
  s.time_step = o.dt;
  s.warm_starting = o.warm_starting == "on";
  s.split_impulse = o.split_impulse == "on";
  s.randomize_order = o.randomize_order;
  s.joint_coupling = o.solver.joint_coupling == "on";
  s.friction = o.friction == "native" ? plugin::ContactFriction::native : plugin::ContactFriction::soft;
  s.native_rolling_friction = o.native_rolling_friction;
  if (!o.limit_surface.empty()) s.limit_surface = models::parse_limit_surface(o.limit_surface);
  return s;
}

void run(const SimulateCommandOptions& options) {
  // Checked before the simulation, so that a bad path costs nothing and replaces nothing.
  if (!options.trace.empty()) softfinger::sim::require_replaceable_file(options.trace, "--trace");
  const softfinger::sim::ScenarioResult result =
      softfinger::sim::run_scenario(scenario_options(options));
  // The trace first: if it cannot be written, nothing has been printed either.
  if (!options.trace.empty()) softfinger::sim::write_trace_csv(result.trace, options.trace);
  softfinger::app::print_report(options.format, [&] { return softfinger::sim::scenario_json(result); },
                                [&] { return softfinger::sim::scenario_text(result); });
}

void setup_simulate(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "simulate", "Headless grasp scenario: model prediction against simulated measurement");
  auto options = std::make_shared<SimulateCommandOptions>();
  command->add_option("--scenario", options->scenario, "hold, release, pivot, wrist-rotate or lift")
      ->required();
  command->add_option("--fingertip", options->fingertip, "hemicylinder or hemisphere")->required();
  command->add_option("--urdf", options->urdf,
                      "Gripper URDF (default: urdf/gripper_<fingertip>.urdf)");
  command->add_option("--object", options->object,
                      "box, cylinder, bar (default: bar for pivot and wrist-rotate, else box), or a URDF "
                      "object file (ending in .urdf or holding a '/'; relative to the current directory)");
  command->add_option("--grip-force", options->grip_force,
                      "Grip force per fingertip (N, > 0, at most the gripper's <limit effort>: 20 N in urdf/): the set force, or where a ramp starts");
  command->add_option("--mu", options->mu, "Friction coefficient, 0 <= mu <= 10 (default: the URDF's)");
  command->add_option("--k", options->k,
                      "Pressure shape factor, 0.1 <= k <= inf (default: the URDF's)");
  command->add_option("--mass", options->mass, "Object mass (kg, > 0, default: the URDF's)");
  command->add_option("--offset", options->offset,
                      "Bar, or a URDF object in hold, pivot or wrist-rotate: centre of mass from the grip point "
                      "(m, the bar within +-0.14; default 0.02 in pivot and wrist-rotate)");
  command->add_option("--grasp-shift-x", options->grasp.shift_x,
                      "Perturbed grasp: the object moved along its own x in the grasp (m; the grip point stays "
                      "at least 0.01 m inside its collision geometry: the bar +-0.14, the box +-0.015; not the "
                      "cylinder; default 0)")
      ->capture_default_str();
  command->add_option("--grasp-shift-z", options->grasp.shift_z,
                      "Perturbed grasp: the object moved along its own z (m; the same margin: the bar +-0.01, the "
                      "box and the cylinder -0.04 to about 0.02, above which they reach into the palm)")
      ->capture_default_str();
  command->add_option("--grasp-angle", options->grasp.angle_deg,
                      "Perturbed grasp: the object then turned about the grip axis (deg, -45 to 45, right-handed "
                      "about the palm's y: + turns its +x down with the wrist level; not the cylinder, not lift)")
      ->capture_default_str();
  command->add_option("--wrist-angle", options->wrist_angle,
                      "wrist-rotate: turn the wrist to this angle from hanging (deg, 0 to 90) and hold it "
                      "there for 1 s; slipped iff the bar slips in the grasp by then (default: turn on to "
                      "horizontal)");
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  command->add_option("--trace", options->trace, "Write the time series to this CSV file");
  softfinger::app::add_solver_options(*command, options->solver);
  command->add_option("--dt", options->dt, "Time step (s), 1e-5 to 0.02")
      ->check(CLI::Range(1e-5, 0.02))
      ->capture_default_str();
  command->add_option("--warm-starting", options->warm_starting, "Bullet's warm starting")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  command->add_option("--split-impulse", options->split_impulse, "Bullet's split impulse")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  command->add_flag("--randomize-order", options->randomize_order,
                    "Bullet's SOLVER_RANDMIZE_ORDER (rows in random order each iteration)");
  softfinger::app::add_friction_option(
      *command, options->friction,
      "Bullet's own, spinning friction lambda a mu at the grip force, as pinch --friction native");
  command->add_option("--native-rolling-friction", options->native_rolling_friction,
                      "With --friction native: Bullet's rolling friction of the fingertips (m, "
                      "default the spinning friction; > 0, Bullet's spinning rows need it)");
  softfinger::app::add_limit_surface_option(*command, options->limit_surface);
  softfinger::app::on_run(*command, [options] { run(*options); });
}

const softfinger::app::CommandRegistration registration{"simulate", setup_simulate};

}  // namespace
