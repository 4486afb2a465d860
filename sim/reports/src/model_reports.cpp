#include "softfinger/sim/model_reports.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "softfinger/models/pressure_profile.hpp"
#include "softfinger/sim/cli_format.hpp"

namespace softfinger::sim {
namespace {

nlohmann::json beta_json(const PatchSpec& patch) {
  return patch.beta ? json_number(*patch.beta) : nlohmann::json(nullptr);
}

nlohmann::json patch_json(const PatchSpec& patch) {
  nlohmann::json out = {
      {"shape", patch.shape_name()}, {"k", json_number(patch.k)}, {"beta", beta_json(patch)}};
  if (patch.aspect) out["aspect"] = json_number(*patch.aspect);  // the ellipse's key alone
  return out;
}

// Gamma(2/k) overflows a double below k ~ 0.0117, and then so does every integral; say so
// rather than print NaN (common.md: never a NaN or silence).
void require_finite_coefficient(double coefficient, double k) {
  if (std::isfinite(coefficient)) return;
  throw std::invalid_argument(
      "--k: too small, its pressure coefficient C_k overflows a double"
      " (got " +
      exact_number(k) + ")");
}

// Calls f with the patch's limit surface, models::LimitSurface or models::EllipticalLimitSurface
// (the two have the same interface for the reports).
template <class F>
auto with_surface(const PatchSpec& patch, F&& f) {
  if (patch.is_ellipse()) return f(patch.elliptical_surface());
  return f(patch.limit_surface());
}

LimitSurfacePoint with_ellipse(const models::CurvePoint& point, double lambda) {
  return {point.d, point.ft, point.mz, models::ellipse_moment(lambda, point.ft)};
}

template <class Surface>
LimitSurfaceReport report_at_cors(const PatchSpec& patch, const Surface& surface,
                                  models::CorAxis axis, const std::vector<double>& cor_distances) {
  LimitSurfaceReport report{patch, axis, surface.summary(axis), {}};
  for (double d : cor_distances) {
    report.points.push_back(with_ellipse(surface.point(axis, d), report.summary.lambda));
  }
  return report;
}

template <class Surface>
LimitSurfaceReport report_of_curve(const PatchSpec& patch, const Surface& surface,
                                   models::CorAxis axis, int points) {
  LimitSurfaceReport report{patch, axis, surface.summary(axis), {}};
  for (const models::CurvePoint& point : surface.curve(axis, points)) {
    report.points.push_back(with_ellipse(point, report.summary.lambda));
  }
  return report;
}

}  // namespace

PatchSpec PatchSpec::from_options(models::FingertipShape shape, double k,
                                  std::optional<double> beta) {
  models::require_shape_factor(k, "--k");
  if (shape == models::FingertipShape::hemisphere) {
    if (beta) {
      throw std::invalid_argument("--beta: applies to --shape hemicylinder only (got " +
                                  exact_number(*beta) + " with hemisphere)");
    }
    return {shape, k, std::nullopt};
  }
  const double aspect = beta.value_or(1.0);
  models::require_aspect_ratio(aspect, "--beta");  // the option as typed, not the model's "beta"
  return {shape, k, aspect};
}

PatchSpec PatchSpec::from_options(std::string_view shape_name, std::string_view option_name,
                                  double k, std::optional<double> beta,
                                  std::optional<double> aspect) {
  if (shape_name != "ellipse") {
    if (shape_name != "hemicylinder" && shape_name != "hemisphere") {
      throw std::invalid_argument(std::string(option_name) + ": unknown shape '" +
                                  std::string(shape_name) +
                                  "' (expected hemicylinder, hemisphere or ellipse)");
    }
    const models::FingertipShape shape = parse_shape_option(shape_name, option_name);
    if (aspect) {
      throw std::invalid_argument("--aspect: applies to " + std::string(option_name) +
                                  " ellipse only (got " + exact_number(*aspect) + " with " +
                                  std::string(shape_name) + ")");
    }
    return from_options(shape, k, beta);
  }
  models::require_shape_factor(k, "--k");
  if (beta) {
    throw std::invalid_argument("--beta: applies to " + std::string(option_name) +
                                " hemicylinder only (got " + exact_number(*beta) +
                                " with ellipse)");
  }
  if (!aspect) {
    throw std::invalid_argument("--aspect: required with " + std::string(option_name) +
                                " ellipse (b/a, 0 < b/a <= 1)");
  }
  models::require_ellipse_aspect(*aspect, "--aspect");
  return {models::FingertipShape::hemisphere, k, std::nullopt, *aspect};
}

std::string PatchSpec::shape_name() const {
  return is_ellipse() ? "ellipse" : std::string(models::to_string(shape));
}

models::LimitSurface PatchSpec::limit_surface() const {
  if (is_ellipse()) throw std::logic_error("PatchSpec::limit_surface: the patch is an ellipse");
  models::LimitSurface surface = models::LimitSurface::for_shape(shape, k, beta.value_or(1.0));
  require_finite_coefficient(surface.pressure_coefficient(), k);
  return surface;
}

models::EllipticalLimitSurface PatchSpec::elliptical_surface() const {
  if (!is_ellipse()) throw std::logic_error("PatchSpec::elliptical_surface: not an ellipse");
  models::EllipticalLimitSurface surface(k, *aspect);
  require_finite_coefficient(surface.pressure_coefficient(), k);
  return surface;
}

PitchReport pitch_report(const PatchSpec& patch) {
  return with_surface(patch, [&](const auto& surface) {
    return PitchReport{patch, surface.pressure_coefficient(), surface.pitch()};
  });
}

nlohmann::json to_json(const PitchReport& report) {
  nlohmann::json out = patch_json(report.patch);
  out["Ck"] = json_number(report.ck);
  out["lambda"] = json_number(report.lambda);
  return out;
}

std::string to_text(const PitchReport& report) {
  const PatchSpec& patch = report.patch;
  std::ostringstream out;
  out << "shape   " << patch.shape_name() << '\n'
      << "k       " << exact_number(patch.k) << '\n'
      << "beta    "
      << (patch.beta ? exact_number(*patch.beta)
                     : patch.is_ellipse() ? "n/a (ellipse)" : "n/a (disc)")
      << '\n';
  if (patch.aspect) out << "aspect  " << exact_number(*patch.aspect) << "   (b/a)\n";
  out << "Ck      " << exact_number(report.ck) << '\n'
      << "lambda  " << exact_number(report.lambda) << "   (m_z,max / (a mu N))\n";
  return out.str();
}

LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis,
                                        const std::vector<double>& cor_distances) {
  for (double d : cor_distances) require_cor_distance(d, "--cor");
  return with_surface(patch, [&](const auto& surface) {
    return report_at_cors(patch, surface, axis, cor_distances);
  });
}

LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis, int points) {
  if (points < 2) {
    throw std::invalid_argument("--points: need at least 2 points (got " + std::to_string(points) +
                                ")");
  }
  return with_surface(patch, [&](const auto& surface) {
    return report_of_curve(patch, surface, axis, points);
  });
}

nlohmann::json to_json(const LimitSurfaceReport& report) {
  nlohmann::json out = patch_json(report.patch);
  out["axis"] = std::string(to_string(report.axis));
  out["lambda"] = json_number(report.summary.lambda);
  out["area_ni"] = json_number(report.summary.area_ni);
  out["area_ellipse"] = json_number(report.summary.area_ellipse);
  out["max_radial_gap_pct"] = json_number(report.summary.max_radial_gap_pct);
  out["gap_at_d"] = json_number(report.summary.gap_at_d);
  out["points"] = nlohmann::json::array();
  for (const LimitSurfacePoint& p : report.points) {
    out["points"].push_back({{"d", json_number(p.d)},
                             {"ft", json_number(p.ft)},
                             {"mz", json_number(p.mz)},
                             {"mz_ellipse", json_number(p.mz_ellipse)}});
  }
  return out;
}

std::string to_csv(const LimitSurfaceReport& report) {
  std::string csv = "d,ft,mz,mz_ellipse\n";
  for (const LimitSurfacePoint& p : report.points) {
    for (double value : {p.d, p.ft, p.mz, p.mz_ellipse}) json_number(value);  // throws on NaN
    csv += exact_number(p.d) + "," + exact_number(p.ft) + "," + exact_number(p.mz) + "," +
           exact_number(p.mz_ellipse) + "\n";
  }
  return csv;
}

ContactSizeReport contact_size_report(const models::ContactSizeLaw& law, double force) {
  models::require_non_negative(force, "--force");
  return {law, force, law.half_width(force)};
}

nlohmann::json to_json(const ContactSizeReport& report) {
  return {{"shape", std::string(models::to_string(report.law.shape))},
          {"force", json_number(report.force)},
          {"c", json_number(report.law.c)},
          {"gamma", json_number(report.law.gamma)},
          {"a", json_number(report.half_width)}};
}

}  // namespace softfinger::sim
