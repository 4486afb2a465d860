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
  return {{"shape", std::string(models::to_string(patch.shape))},
          {"k", json_number(patch.k)},
          {"beta", beta_json(patch)}};
}

LimitSurfacePoint with_ellipse(const models::CurvePoint& point, double lambda) {
  return {point.d, point.ft, point.mz, models::ellipse_moment(lambda, point.ft)};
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

models::LimitSurface PatchSpec::limit_surface() const {
  models::LimitSurface surface = models::LimitSurface::for_shape(shape, k, beta.value_or(1.0));
  // Gamma(2/k) overflows a double below k ~ 0.0117, and then so does every integral; say so
  // rather than print NaN (common.md: never a NaN or silence).
  if (!std::isfinite(surface.pressure_coefficient())) {
    throw std::invalid_argument(
        "--k: too small, its pressure coefficient C_k overflows a double"
        " (got " +
        exact_number(k) + ")");
  }
  return surface;
}

PitchReport pitch_report(const PatchSpec& patch) {
  const models::LimitSurface surface = patch.limit_surface();
  return {patch, surface.pressure_coefficient(), surface.pitch()};
}

nlohmann::json to_json(const PitchReport& report) {
  nlohmann::json out = patch_json(report.patch);
  out["Ck"] = json_number(report.ck);
  out["lambda"] = json_number(report.lambda);
  return out;
}

std::string to_text(const PitchReport& report) {
  std::ostringstream out;
  out << "shape   " << models::to_string(report.patch.shape) << '\n'
      << "k       " << exact_number(report.patch.k) << '\n'
      << "beta    " << (report.patch.beta ? exact_number(*report.patch.beta) : "n/a (disc)") << '\n'
      << "Ck      " << exact_number(report.ck) << '\n'
      << "lambda  " << exact_number(report.lambda) << "   (m_z,max / (a mu N))\n";
  return out.str();
}

LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis,
                                        const std::vector<double>& cor_distances) {
  for (double d : cor_distances) require_cor_distance(d, "--cor");
  const models::LimitSurface surface = patch.limit_surface();
  LimitSurfaceReport report{patch, axis, surface.summary(axis), {}};
  for (double d : cor_distances) {
    report.points.push_back(with_ellipse(surface.point(axis, d), report.summary.lambda));
  }
  return report;
}

LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis, int points) {
  if (points < 2) {
    throw std::invalid_argument("--points: need at least 2 points (got " + std::to_string(points) +
                                ")");
  }
  const models::LimitSurface surface = patch.limit_surface();
  LimitSurfaceReport report{patch, axis, surface.summary(axis), {}};
  for (const models::CurvePoint& point : surface.curve(axis, points)) {
    report.points.push_back(with_ellipse(point, report.summary.lambda));
  }
  return report;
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
