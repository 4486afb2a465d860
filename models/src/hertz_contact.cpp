// Hertz contact from both surfaces' curvatures (docs/model.md section 8).
#include "softfinger/models/hertz_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "elliptic.hpp"
#include "softfinger/models/hertz_shape_table.hpp"

namespace softfinger::models {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void refuse(std::string_view what, std::string_view reason, double value) {
  std::ostringstream message;
  message << what << ": " << reason << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

// A principal radius: > 0, or infinite for a straight direction (NaN compares false). The name
// is built only for the message: the solver calls this every step it solves a curved contact.
void require_radius(double radius, std::string_view surface, std::string_view direction) {
  if (!(radius > 0.0))
    refuse(std::string(surface) + "." + std::string(direction), "must be > 0 (infinity for a straight direction)",
           radius);
}

void require_radii(const PrincipalRadii& radii, std::string_view surface) {
  require_radius(radii.along, surface, "along");
  require_radius(radii.across, surface, "across");
}

// Curvature 1/R; a straight direction (R = infinity) gives exactly 0.
double curvature(double radius) { return 1.0 / radius; }

// The relative curvature tensor S = K_fingertip + Rot(alpha) K_object Rot(alpha)^T in the
// fingertip's principal frame (x its reference direction), with its determinant summed from
// non-negative terms: for convex surfaces this keeps det S (and so the small eigenvalue A)
// accurate when the two surfaces are nearly parallel cylinders, where p r - q^2 cancels.
struct CurvatureTensor {
  double xx, yy, xy, det;
};

CurvatureTensor summed_curvature(const HertzGeometry& g) {
  const double f_along = curvature(g.fingertip.along), f_across = curvature(g.fingertip.across);
  const double o_along = curvature(g.object.along), o_across = curvature(g.object.across);
  const double c = std::cos(g.crossing_angle), s = std::sin(g.crossing_angle);
  const double object_xx = o_along * c * c + o_across * s * s;
  const double object_yy = o_along * s * s + o_across * c * c;
  const double object_xy = (o_along - o_across) * c * s;
  const double det =
      f_along * f_across + o_along * o_across + f_along * object_yy + f_across * object_xx;
  return {f_along + object_xx, f_across + object_yy, object_xy, det};
}

// The angle of a tangent direction folded into [0, pi).
double fold_angle(double angle) {
  double folded = std::fmod(angle, kPi);
  if (folded < 0.0) folded += kPi;
  return folded >= kPi ? 0.0 : folded;
}

// (K(e) - E(e)) / e^2 with m = e^2 = 1 - k^2, k = b/a given exactly: the AGM keeps K - E free of
// cancellation; below m = 1e-8 the series pi/4 (1 + 3m/8) is exact to rounding and covers m = 0,
// the disc, where the quotient is 0/0.
double k_minus_e_over_m(double m, double k) {
  if (m < 1e-8) return 0.25 * kPi * (1.0 + 0.375 * m);
  return detail::complete_elliptic(m, k).K_minus_E / m;
}

// B/A as a function of k = b/a (section 8): ((a/b)^2 E - K) / (K - E), written as
// (K - q) / (k^2 q) with q = (K - E)/m, since (a/b)^2 E - K = (m K - (K - E)) / k^2: no
// difference of nearly equal terms anywhere in (0, 1), and the value 1 at k = 1.
double curvature_ratio_of(double k) {
  const double m = (1.0 - k) * (1.0 + k);
  const double q = k_minus_e_over_m(m, k);
  return (detail::complete_elliptic(m, k).K - q) / (k * k * q);
}

// Section 3's line contact over the length L, its half-width a = sqrt(4 N R / (pi L E*)) with
// R = 1 / (2 across), `across` the relative curvature across the line (the gap across y^2).
HertzContact line_contact(const RelativeCurvatures& rc, double across, double angle, double length,
                          double e_star, double normal_force) {
  HertzContact contact;
  contact.shape = HertzShape::line;
  contact.curvatures = rc;
  contact.semi_major = 0.5 * length;
  contact.semi_minor = std::sqrt(2.0 * normal_force / (across * kPi * length * e_star));
  contact.major_axis_angle = angle;
  if (normal_force > 0.0)
    contact.peak_pressure = 2.0 * normal_force / (kPi * contact.semi_minor * length);
  return contact;
}

// The relative curvature across the fingertip's reference direction, by Euler's theorem: half
// the two surfaces' normal curvatures there.
double curvature_across_reference(const HertzGeometry& g) {
  const double s = std::sin(g.crossing_angle), c = std::cos(g.crossing_angle);
  // The fingertip's across direction is at 90 deg - alpha from the object's reference direction.
  const double object = s * s / g.object.along + c * c / g.object.across;
  return 0.5 * (1.0 / g.fingertip.across + object);
}

// B/A within rounding of 1: the disc (the ratio moves by ~3(1 - k)/2 near k = 1).
bool is_disc(double curvature_ratio) {
  return curvature_ratio - 1.0 <= 4.0 * std::numeric_limits<double>::epsilon();
}

// b/a and q = (K - E)/e^2 of the ellipse with the curvature ratio B/A >= 1 (finite): from the
// table within its range but for the disc, which both ways get exactly (k = 1, q = pi/4).
HertzShapeTable::Shape ellipse_shape(double curvature_ratio, HertzSolution solution) {
  if (solution == HertzSolution::table && !is_disc(curvature_ratio)) {
    const double log_ratio = std::log(curvature_ratio);
    if (log_ratio <= HertzShapeTable::kMaxLogRatio) return HertzShapeTable::shared()(log_ratio);
  }
  const double k = hertz_axis_ratio(curvature_ratio);
  return {k, k_minus_e_over_m((1.0 - k) * (1.0 + k), k)};
}

// The disc or ellipse of section 8.
HertzContact elliptic_contact(const RelativeCurvatures& rc, double e_star, double normal_force,
                              HertzSolution solution) {
  const HertzShapeTable::Shape shape = ellipse_shape(rc.B / rc.A, solution);
  const double k = shape.axis_ratio;
  HertzContact contact;
  contact.shape = k == 1.0 ? HertzShape::disc : HertzShape::ellipse;
  contact.curvatures = rc;
  contact.semi_major =
      std::cbrt(3.0 * normal_force * shape.size_factor / (2.0 * kPi * e_star * rc.A));
  contact.semi_minor = contact.semi_major * k;
  contact.major_axis_angle = contact.shape == HertzShape::disc ? 0.0 : rc.major_axis_angle;
  if (normal_force > 0.0)
    contact.peak_pressure =
        3.0 * normal_force / (2.0 * kPi * contact.semi_major * contact.semi_minor);
  return contact;
}

// Half the ellipse's extent along the fingertip's reference direction (its support function
// there): what must fit within half the fingertip's length.
double extent_along_reference(double a, double b, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return std::sqrt(a * a * c * c + b * b * s * s);
}

}  // namespace

PrincipalRadii flat_face() { return {kStraight, kStraight}; }

PrincipalRadii sphere_surface(double radius) {
  require_positive(radius, "radius");
  return {radius, radius};
}

PrincipalRadii cylinder_surface(double radius) {
  require_positive(radius, "radius");
  return {kStraight, radius};
}

PrincipalRadii cone_surface(double section_radius, double half_angle) {
  require_positive(section_radius, "section_radius");
  if (!(half_angle >= 0.0 && half_angle < 0.5 * kPi))
    refuse("half_angle", "must be in [0, pi/2) rad", half_angle);
  return {kStraight, section_radius / std::cos(half_angle)};
}

std::string_view to_string(HertzShape shape) {
  switch (shape) {
    case HertzShape::disc:
      return "disc";
    case HertzShape::ellipse:
      return "ellipse";
    case HertzShape::line:
      return "line";
  }
  return "unknown";
}

RelativeCurvatures relative_curvatures(const HertzGeometry& g) {
  require_radii(g.fingertip, "fingertip");
  require_radii(g.object, "object");
  if (!std::isfinite(g.crossing_angle))
    refuse("crossing_angle", "must be finite", g.crossing_angle);
  const CurvatureTensor S = summed_curvature(g);
  // Eigenvalues of S: mean +- hypot((xx - yy)/2, xy); the smaller one as det / larger. A and B
  // are half of them (the gap is A x^2 + B y^2 = (1/2) x^T S x).
  const double larger = 0.5 * (S.xx + S.yy) + std::hypot(0.5 * (S.xx - S.yy), S.xy);
  if (!(larger > 0.0)) refuse("object", "two flat surfaces have no Hertz contact", larger);
  const double smaller = S.det / larger;
  // The larger eigenvalue's direction is atan2(2 xy, xx - yy) / 2; the major axis is across it.
  const double b_direction = 0.5 * std::atan2(2.0 * S.xy, S.xx - S.yy);
  return {0.5 * smaller, 0.5 * larger, fold_angle(b_direction + 0.5 * kPi)};
}

double hertz_axis_ratio(double curvature_ratio) {
  if (!(curvature_ratio >= 1.0)) refuse("curvature_ratio", "B/A must be >= 1", curvature_ratio);
  if (curvature_ratio == kStraight) return 0.0;
  if (is_disc(curvature_ratio)) return 1.0;
  // B/A falls monotonically from infinity (k -> 0) to 1 (k = 1). Start from the asymptote
  // b/a ~ (A/B)^(2/3) and widen by factors of 4 until the root is bracketed.
  double lo = std::min(0.5, std::pow(curvature_ratio, -2.0 / 3.0)) * 0.25;
  while (curvature_ratio_of(lo) < curvature_ratio) lo *= 0.25;
  double hi = std::min(1.0, 16.0 * lo);
  while (hi < 1.0 && curvature_ratio_of(hi) > curvature_ratio) {
    lo = hi;
    hi = std::min(1.0, 4.0 * hi);
  }
  // ratio(lo) >= target >= ratio(hi); hi = 1 is never evaluated (ratio 1 there by the limit).
  // The root of g(k) = ln(ratio(k) / target), falling through 0 in [lo, hi], by the Illinois
  // variant of regula falsi: the bracket is kept, and halving the weight of an end that stays
  // put keeps the convergence superlinear (about 10 evaluations instead of bisection's 50; the
  // solver's table of the shape, HertzShapeTable, solves this at each of its nodes, and the
  // solver itself beyond the table).
  const double log_target = std::log(curvature_ratio);
  const auto g = [&](double k) { return std::log(curvature_ratio_of(k)) - log_target; };
  double g_lo = g(lo), g_hi = hi < 1.0 ? g(hi) : -log_target;
  int kept = 0;  // +1: lo moved last, -1: hi moved last
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    double k = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    if (!(k > lo && k < hi)) k = 0.5 * (lo + hi);
    const double g_k = g(k);
    if (g_k == 0.0) return k;
    if (g_k > 0.0) {
      lo = k, g_lo = g_k;
      if (kept == 1) g_hi *= 0.5;
      kept = 1;
    } else {
      hi = k, g_hi = g_k;
      if (kept == -1) g_lo *= 0.5;
      kept = -1;
    }
  }
  return 0.5 * (lo + hi);
}

double hertz_size_factor(double axis_ratio) {
  if (!(axis_ratio > 0.0 && axis_ratio <= 1.0)) refuse("axis_ratio", "b/a must be in (0, 1]", axis_ratio);
  return k_minus_e_over_m((1.0 - axis_ratio) * (1.0 + axis_ratio), axis_ratio);
}

HertzContact hertz_contact(const HertzGeometry& geometry, double e_star, double normal_force,
                           HertzSolution solution) {
  const RelativeCurvatures rc = relative_curvatures(geometry);
  require_positive(e_star, "effective_modulus");
  require_non_negative(normal_force, "force");
  const double length = geometry.fingertip_length;
  if (!(length > 0.0)) refuse("fingertip_length", "must be > 0 (infinity: unbounded)", length);
  // Both surfaces straight along one direction (A = 0): the line lies along it, B across it.
  if (rc.A == 0.0) {
    if (length == kStraight)
      refuse("fingertip_length", "a line contact needs the fingertip's finite length", length);
    return line_contact(rc, rc.B, rc.major_axis_angle, length, e_star, normal_force);
  }
  const HertzContact ellipse = elliptic_contact(rc, e_star, normal_force, solution);
  // An ellipse longer than the fingertip cannot form: the fingertip's ends bound it, and the
  // contact is the line contact along the fingertip over its whole length (docs/model.md
  // section 8), with the gap's curvature across the fingertip.
  const double extent =
      extent_along_reference(ellipse.semi_major, ellipse.semi_minor, ellipse.major_axis_angle);
  if (extent > 0.5 * length) {
    // A fingertip straight across its own reference direction (not a hemicylinder) on an object
    // straight there too has no curvature across: B is then the nearest curvature it has.
    const double across = curvature_across_reference(geometry);
    return line_contact(rc, across > 0.0 ? across : rc.B, 0.0, length, e_star, normal_force);
  }
  return ellipse;
}

double effective_modulus(double modulus1, double poisson1, double modulus2, double poisson2) {
  const double compliance1 = 1.0 / effective_modulus(modulus1, poisson1);
  if (!(modulus2 > 0.0)) refuse("modulus", "must be > 0 (infinity: rigid)", modulus2);
  const double compliance2 =
      modulus2 == kStraight ? 0.0 : 1.0 / effective_modulus(modulus2, poisson2);
  return 1.0 / (compliance1 + compliance2);
}

namespace {

// The object's compliance (1 - nu^2)/E, 0 for a rigid object; checks its fields.
double object_compliance(const ObjectSurface& object) {
  if (!(object.modulus > 0.0))
    refuse("object.modulus", "must be > 0 (infinity: rigid)", object.modulus);
  if (!(object.poisson >= 0.0 && object.poisson <= 0.5))
    refuse("object.poisson", "must be in [0, 0.5]", object.poisson);
  return object.modulus == kStraight ? 0.0
                                     : (1.0 - object.poisson * object.poisson) / object.modulus;
}

// The fingertip's side of E*: its material, or the fit's apparent modulus at this force, the
// modulus with which section 3's flat-face Hertz law gives the fit's a at this N.
double fingertip_modulus(const FingertipDescription& f, double normal_force) {
  const ContactSizeSpec& s = f.contact_size;
  if (s.kind == ContactSizeSpec::Kind::hertz) return effective_modulus(s.modulus, s.poisson);
  const double a = contact_size_law(f).half_width(normal_force);
  if (f.shape == FingertipShape::hemisphere)  // a^3 = 3 N R / (4 E*)
    return 3.0 * normal_force * f.radius / (4.0 * a * a * a);
  return 4.0 * normal_force * f.radius / (kPi * f.length * a * a);  // a^2 = 4 N R / (pi L E*)
}

}  // namespace

HertzGeometry hertz_geometry(const FingertipDescription& fingertip, const ObjectSurface& object) {
  const bool cylinder = fingertip.shape == FingertipShape::hemicylinder;
  HertzGeometry geometry;
  geometry.fingertip = {cylinder ? kStraight : fingertip.radius, fingertip.radius};
  geometry.fingertip_length = cylinder ? fingertip.length : kStraight;
  geometry.object = object.radii;
  geometry.crossing_angle = object.crossing_angle;
  return geometry;
}

HertzContact curved_contact(const FingertipDescription& fingertip, const ObjectSurface& object,
                            double normal_force, HertzSolution solution) {
  validate(fingertip);
  const double object_side = object_compliance(object);
  require_non_negative(normal_force, "force");
  const HertzGeometry geometry = hertz_geometry(fingertip, object);
  // No load: the shape of the geometry with zero size; any modulus gives it (and the fit's
  // apparent modulus is 0/0 there).
  if (normal_force == 0.0) return hertz_contact(geometry, 1.0, 0.0, solution);
  const double e_star = 1.0 / (1.0 / fingertip_modulus(fingertip, normal_force) + object_side);
  return hertz_contact(geometry, e_star, normal_force, solution);
}

}  // namespace softfinger::models
