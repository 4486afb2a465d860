#pragma once
// Reports of the models for the `softfinger pitch`, `limit-surface` and `contact-size`
// commands: the numbers (computed by softfinger::models) and their JSON / CSV / text forms.
// Units (docs/model.md section 1): COR distances d in units of a (half-width, disc radius or the
// ellipse's semi-major axis),
// forces / (mu N), moments / (a mu N); contact sizes in SI (N, m).
// Non-finite numbers (k = inf, d = inf) follow cli_format.hpp: JSON "inf", CSV/text inf.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softfinger/models/contact_size.hpp"
#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/fingertip_shape.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::sim {

// The patch a command is asked about. beta is the rectangle's aspect ratio l / a; it does not
// apply to the disc, where it is std::nullopt (JSON null). An elliptical patch (--shape ellipse,
// models/elliptical_patch.hpp) has its aspect b / a in `aspect` (std::nullopt for every other
// patch, whose JSON has no "aspect" key) and shape hemisphere, the patch whose b/a = 1 it
// generalises; its JSON "shape" is "ellipse" and its beta null.
struct PatchSpec {
  models::FingertipShape shape;
  double k;                    // 0.1 <= k <= inf
  std::optional<double> beta;  // hemicylinder only, > 0
  std::optional<double> aspect = std::nullopt;  // ellipse only, 0 < b/a <= 1

  // Checks k and beta naming the options "--k" / "--beta"; a beta given for the hemisphere is
  // bad input (the disc has no aspect ratio). A missing beta means 1 for the hemicylinder.
  static PatchSpec from_options(models::FingertipShape shape, double k, std::optional<double> beta);
  // The same from the shape's name as typed after `option_name` ("--shape"): hemicylinder,
  // hemisphere or ellipse. The ellipse needs --aspect (0 < b/a <= 1) and takes no --beta; an
  // --aspect for another shape is bad input. std::invalid_argument naming the option otherwise.
  static PatchSpec from_options(std::string_view shape_name, std::string_view option_name, double k,
                                std::optional<double> beta, std::optional<double> aspect);
  bool is_ellipse() const { return aspect.has_value(); }
  std::string shape_name() const;  // "hemicylinder", "hemisphere" or "ellipse"
  models::LimitSurface limit_surface() const;  // not for the ellipse: throws std::logic_error
  models::EllipticalLimitSurface elliptical_surface() const;  // the ellipse only
};

struct PitchReport {
  PatchSpec patch;
  double ck;      // C_k (rectangle) or C'_k (disc and ellipse)
  double lambda;  // m_z,max / (a mu N)
};
PitchReport pitch_report(const PatchSpec& patch);
nlohmann::json to_json(const PitchReport& report);  // {shape, k, beta, [aspect,] Ck, lambda}
std::string to_text(const PitchReport& report);     // "name value" lines

struct LimitSurfacePoint {
  double d;           // COR distance, units of a (inf: pure translation)
  double ft;          // f_t / (mu N)
  double mz;          // m_z / (a mu N), integrated
  double mz_ellipse;  // ellipse_moment(lambda, ft): the elliptical approximation at that ft
};

struct LimitSurfaceReport {
  PatchSpec patch;
  models::CorAxis axis;
  models::CurveSummary summary;
  std::vector<LimitSurfacePoint> points;
};
// Points at the given COR distances (each >= 0 or inf).
LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis,
                                        const std::vector<double>& cor_distances);
// The library's n-point curve from the centre (d = 0) to infinity; n >= 2.
LimitSurfaceReport limit_surface_report(const PatchSpec& patch, models::CorAxis axis, int points);
// {shape, k, beta, [aspect,] axis, lambda, area_ni, area_ellipse, max_radial_gap_pct, gap_at_d,
//  points: [{d, ft, mz, mz_ellipse}]}
nlohmann::json to_json(const LimitSurfaceReport& report);
// Header "d,ft,mz,mz_ellipse", one row per point.
std::string to_csv(const LimitSurfaceReport& report);

struct ContactSizeReport {
  models::ContactSizeLaw law;
  double force;       // N, >= 0
  double half_width;  // a, m
};
ContactSizeReport contact_size_report(const models::ContactSizeLaw& law, double force);
nlohmann::json to_json(const ContactSizeReport& report);  // {shape, force, c, gamma, a}

}  // namespace softfinger::sim
