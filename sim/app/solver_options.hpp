#pragma once
// The solver options `simulate` and `compare` share: one definition of their names, ranges and
// defaults (ScenarioOptions').
#include <CLI/CLI.hpp>
#include <string>

#include "softfinger/sim/scenarios.hpp"

namespace softfinger::app {

struct SolverOptions {
  int iterations = sim::ScenarioOptions{}.solver_iterations;
  std::string joint_coupling = sim::ScenarioOptions{}.joint_coupling ? "on" : "off";
};

inline void add_solver_options(CLI::App& command, SolverOptions& options) {
  command.add_option("--iterations", options.iterations, "Bullet solver iterations, 1 to 10000 (Bullet's default)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  command
      .add_option("--joint-coupling", options.joint_coupling,
                  "Solve each patch with the joint rows behind its fingertip, and the patches on one "
                  "object together while they stick")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
}

// --friction soft|native (pinch and simulate): the soft-finger plugin or Bullet's own friction.
inline void add_friction_option(CLI::App& command, std::string& friction, const std::string& native_help) {
  command.add_option("--friction", friction, "soft (the plugin) or native (" + native_help + ")")
      ->check(CLI::IsMember({"soft", "native"}))
      ->capture_default_str();
}

// --limit-surface ellipse|integrated: the surface the fingertips' patches slide on. An empty
// default means "the URDF's" (said in the help instead of a default value).
inline void add_limit_surface_option(CLI::App& command, std::string& limit_surface) {
  const bool urdf_default = limit_surface.empty();
  auto* option = command.add_option(
      "--limit-surface", limit_surface,
      std::string("ellipse (the paper's Eq. 19) or integrated (the pressure distribution's own "
                  "surface)") +
          (urdf_default ? " (default: the URDF's)" : ""));
  option->check(CLI::IsMember({"ellipse", "integrated"}));
  if (!urdf_default) option->capture_default_str();
}

}  // namespace softfinger::app
