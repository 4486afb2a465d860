// `softfinger contact-size --shape S --force N (--c C --gamma G | --radius R --modulus E
//  --poisson NU [--length L]) [--format text|json]`: the contact half-width (or radius)
// a = c N^gamma in metres (docs/model.md section 3, paper Eq. 2). SI units throughout.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command_registry.hpp"
#include "report_format.hpp"
#include "softfinger/models/contact_size.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/model_reports.hpp"

namespace {

struct ContactSizeOptions {
  std::string shape;
  double force = 0.0;
  std::optional<double> c, gamma;                          // a measured fit
  std::optional<double> radius, modulus, poisson, length;  // Hertz
  std::string format = "text";
};

void require_poisson(double nu) {
  if (nu >= 0.0 && nu <= 0.5) return;
  throw std::invalid_argument("--poisson: must be in [0, 0.5] (got " +
                              softfinger::sim::exact_number(nu) + ")");
}

softfinger::models::ContactSizeLaw hertz_law(softfinger::models::FingertipShape shape,
                                             const ContactSizeOptions& o) {
  using softfinger::models::ContactSizeLaw;
  using softfinger::models::FingertipShape;
  if (!o.radius || !o.modulus || !o.poisson) {
    throw std::invalid_argument(
        "--radius: give either --c and --gamma, or --radius, --modulus and --poisson");
  }
  softfinger::models::require_positive(*o.radius, "--radius");
  softfinger::models::require_positive(*o.modulus, "--modulus");
  require_poisson(*o.poisson);
  if (shape == FingertipShape::hemisphere) {
    if (o.length) {
      throw std::invalid_argument("--length: applies to --shape hemicylinder only");
    }
    return ContactSizeLaw::hertz_hemisphere(*o.radius, *o.modulus, *o.poisson);
  }
  if (!o.length) {
    throw std::invalid_argument(
        "--length: required for a hemicylinder (Hertz line contact needs the contact length)");
  }
  softfinger::models::require_positive(*o.length, "--length");
  return ContactSizeLaw::hertz_hemicylinder(*o.radius, *o.modulus, *o.poisson, *o.length);
}

softfinger::models::ContactSizeLaw fitted_law(softfinger::models::FingertipShape shape,
                                              const ContactSizeOptions& o) {
  softfinger::models::require_positive(*o.c, "--c");
  softfinger::models::require_positive(*o.gamma, "--gamma");
  return softfinger::models::ContactSizeLaw::from_fit(shape, *o.c, *o.gamma);
}

void run_contact_size(const ContactSizeOptions& options) {
  using namespace softfinger;
  const models::FingertipShape shape = sim::parse_shape_option(options.shape, "--shape");
  models::require_non_negative(options.force, "--force");
  const models::ContactSizeLaw law =
      options.c ? fitted_law(shape, options) : hertz_law(shape, options);
  const sim::ContactSizeReport report = sim::contact_size_report(law, options.force);
  app::print_report(options.format, [&] { return sim::to_json(report); },
                    [&] { return sim::exact_number(report.half_width) + "\n"; });
}

void setup_contact_size(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "contact-size", "Contact half-width a = c N^gamma in metres (fit or Hertz), SI units");
  auto options = std::make_shared<ContactSizeOptions>();
  command->add_option("--shape", options->shape, "hemicylinder or hemisphere")->required();
  command->add_option("--force", options->force, "Normal force N (N, >= 0)")->required();
  auto* c = command->add_option("--c", options->c, "Fitted coefficient c (m / N^gamma)");
  auto* gamma = command->add_option("--gamma", options->gamma, "Fitted exponent gamma");
  auto* radius = command->add_option("--radius", options->radius, "Fingertip radius R (m)");
  auto* modulus = command->add_option("--modulus", options->modulus, "Young's modulus E (Pa)");
  auto* poisson = command->add_option("--poisson", options->poisson, "Poisson ratio, [0, 0.5]");
  auto* length =
      command->add_option("--length", options->length, "Hemicylinder length in contact L_f (m)");
  c->needs(gamma);
  gamma->needs(c);
  for (CLI::Option* hertz : {radius, modulus, poisson, length}) c->excludes(hertz);
  for (CLI::Option* hertz : {radius, modulus, poisson, length}) gamma->excludes(hertz);
  softfinger::app::add_format_option(*command, options->format, {"text", "json"});
  softfinger::app::on_run(*command, [options] { run_contact_size(*options); });
}

const softfinger::app::CommandRegistration registration{"contact-size", setup_contact_size};

}  // namespace
