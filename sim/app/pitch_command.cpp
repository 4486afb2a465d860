// `softfinger pitch --shape S --k K [--beta B | --aspect B_OVER_A] [--format text|json]`: the
// normalised characteristic pitch lambda = m_z,max / (a mu N) (docs/model.md section 5; the
// ellipse's in its "Elliptical patches").
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/model_reports.hpp"

namespace {

struct PitchOptions {
  std::string shape;
  double k = 0.0;
  std::optional<double> beta;
  std::optional<double> aspect;  // --shape ellipse only
  std::string format = "text";
};

void run_pitch(const PitchOptions& options) {
  using namespace softfinger;
  const auto patch = sim::PatchSpec::from_options(options.shape, "--shape", options.k,
                                                  options.beta, options.aspect);
  const sim::PitchReport report = sim::pitch_report(patch);
  app::print_report(options.format, [&] { return sim::to_json(report); },
                    [&] { return sim::to_text(report); });
}

void setup_pitch(CLI::App& parent) {
  auto* command =
      parent.add_subcommand("pitch", "Normalised characteristic pitch lambda = m_z,max / (a mu N)");
  auto options = std::make_shared<PitchOptions>();
  command->add_option("--shape", options->shape, "hemicylinder, hemisphere or ellipse")->required();
  command->add_option("--k", options->k, "Pressure shape factor, 0.1 <= k <= inf")->required();
  command->add_option("--beta", options->beta,
                      "Aspect ratio l / a of the rectangular patch (hemicylinder; default 1)");
  command->add_option("--aspect", options->aspect,
                      "Aspect ratio b / a of the elliptical patch, 0 < b/a <= 1 (ellipse; required)");
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  softfinger::app::on_run(*command, [options] { run_pitch(*options); });
}

const softfinger::app::CommandRegistration registration{"pitch", setup_pitch};

}  // namespace
