// `softfinger limit-surface --shape S --k K [--beta B | --aspect B_OVER_A] [--axis x|y] [--cor D ...]
//  [--points N] [--format csv|json]`: points of the friction limit surface by numerical
// integration next to the elliptical approximation (docs/model.md sections 4 and 5).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/model_reports.hpp"

namespace {

// 65 points resolve the curve's knee well at every k and beta (the library spaces them evenly
// in angle on the normalised ellipse) while staying readable as a table.
constexpr int kDefaultCurvePoints = 65;
// A guard against a typo like --points 1e9 turning into minutes of integration.
constexpr int kMaxCurvePoints = 100000;

struct LimitSurfaceOptions {
  std::string shape;
  double k = 0.0;
  std::optional<double> beta;
  std::optional<double> aspect;  // --shape ellipse only
  std::string axis = "x";
  std::vector<double> cor;
  int points = kDefaultCurvePoints;
  std::string format = "csv";
};

void run_limit_surface(const LimitSurfaceOptions& options, bool points_given) {
  using namespace softfinger;
  const auto patch = sim::PatchSpec::from_options(options.shape, "--shape", options.k,
                                                  options.beta, options.aspect);
  const models::CorAxis axis = sim::parse_axis_option(options.axis, "--axis");
  if (!options.cor.empty() && points_given) {
    throw std::invalid_argument("--points: not with --cor (the points are the given CORs)");
  }
  if (options.points > kMaxCurvePoints) {
    throw std::invalid_argument("--points: at most " + std::to_string(kMaxCurvePoints) + " (got " +
                                std::to_string(options.points) + ")");
  }
  const sim::LimitSurfaceReport report =
      options.cor.empty() ? sim::limit_surface_report(patch, axis, options.points)
                          : sim::limit_surface_report(patch, axis, options.cor);
  app::print_report(options.format, [&] { return sim::to_json(report); },
                    [&] { return sim::to_csv(report); });
}

void setup_limit_surface(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "limit-surface",
      "Friction limit surface (f_t/(mu N), m_z/(a mu N)) against COR distance d/a");
  auto options = std::make_shared<LimitSurfaceOptions>();
  command->add_option("--shape", options->shape, "hemicylinder, hemisphere or ellipse")->required();
  command->add_option("--k", options->k, "Pressure shape factor, 0.1 <= k <= inf")->required();
  command->add_option("--beta", options->beta,
                      "Aspect ratio l / a of the rectangular patch (hemicylinder; default 1)");
  command->add_option("--aspect", options->aspect,
                      "Aspect ratio b / a of the elliptical patch, 0 < b/a <= 1 (ellipse; required)");
  command->add_option("--axis", options->axis, "COR along x (the cylinder axis, the ellipse's major axis) or y (across it)")
      ->capture_default_str();
  command->add_option("--cor", options->cor,
                      "COR distances d/a (>= 0, inf for translation); one point each");
  auto* points = command
                     ->add_option("--points", options->points,
                                  "Number of curve points from d = 0 to inf (>= 2)")
                     ->capture_default_str();
  softfinger::app::add_format_option(*command, options->format, {"csv", "json"});
  softfinger::app::on_run(*command,
                          [options, points] { run_limit_surface(*options, points->count() > 0); });
}

const softfinger::app::CommandRegistration registration{"limit-surface", setup_limit_surface};

}  // namespace
