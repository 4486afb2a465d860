#pragma once
// Hertz contact between a fingertip and a curved object, from the principal radii of curvature
// of both surfaces (docs/model.md section 8): a disc, an ellipse, or a line contact.
//
//   relative curvatures  A <= B, half the eigenvalues of the two surfaces' summed curvature tensors
//   disc                 A = B:  a^3 = 3 N / (8 E* A)             (= 3 N R / (4 E*), section 3)
//   ellipse              A < B:  B/A = ((a/b)^2 E(e) - K(e)) / (K(e) - E(e)) for e,
//                                a^3 = 3 N (K - E) / (2 pi E* e^2 A),  b = a sqrt(1 - e^2)
//   line                 A = 0, or an ellipse longer than the fingertip: section 3's line contact
//                                over the fingertip length L_f, a = sqrt(4 N R / (pi L_f E*)) with
//                                R = 1 / (2 B)  (= R Ro / (R + Ro) along a parallel cylinder);
//                                for an ellipse cut by the fingertip's ends, along the fingertip's
//                                axis with the relative curvature across the axis for B
//
// Angles are in the common tangent plane, measured from the fingertip's reference direction (a
// hemicylinder's axis; any fixed tangent direction of a hemisphere). SI throughout. The solver's
// patches on curved objects come from here through SoftFingerLaw::patch_on.
#include <limits>
#include <string_view>

#include "softfinger/models/fingertip.hpp"

namespace softfinger::models {

inline constexpr double kStraight = std::numeric_limits<double>::infinity();

// The principal radii of curvature of a convex surface at the contact point (m, > 0, or
// kStraight along a straight direction). `along` is the radius in the surface's reference
// direction (the axis of a cylinder, cone or hemicylinder), `across` the radius perpendicular
// to it in the tangent plane.
struct PrincipalRadii {
  double along = kStraight;
  double across = kStraight;
};

// The usual surfaces; each checks its radius (> 0, finite) and names it in the exception.
PrincipalRadii flat_face();                      // straight both ways
PrincipalRadii sphere_surface(double radius);    // R, R: a hemisphere, a sphere, a capsule's caps
PrincipalRadii cylinder_surface(double radius);  // straight along the axis, R across: a
                                                 // hemicylinder, a cylinder, a capsule's side
// A cone's side where its circular section has radius r, half-angle phi in [0, pi/2): straight
// along the generator, r / cos(phi) across (Meusnier: the section circle is tilted by phi from
// the normal section). phi = 0 is a cylinder.
PrincipalRadii cone_surface(double section_radius, double half_angle);

// A fingertip against an object, both as principal radii.
struct HertzGeometry {
  PrincipalRadii fingertip;
  // The fingertip's extent L_f along its reference direction (m, > 0): a hemicylinder's length;
  // kStraight for a hemisphere. Bounds the contact (line contacts).
  double fingertip_length = kStraight;
  PrincipalRadii object;
  // alpha (rad): from the fingertip's reference direction to the object's.
  double crossing_angle = 0.0;
};

struct RelativeCurvatures {
  double A = 0.0;  // the smaller, 1/m: along the contact's major axis
  double B = 0.0;  // the larger, 1/m
  // The direction of A (the major axis) from the fingertip's reference direction, in [0, pi).
  double major_axis_angle = 0.0;
};

// A and B of docs/model.md section 8 for a geometry (checks the radii, throws
// std::invalid_argument naming the bad one: "fingertip.across: ... (got -0.01)").
RelativeCurvatures relative_curvatures(const HertzGeometry& geometry);

// b/a of the Hertz ellipse whose relative curvatures have the ratio B/A >= 1 (1 gives 1: the
// disc; kStraight gives 0: the line). Bracketed regula falsi (Illinois) in b/a, to 1e-15 relative.
double hertz_axis_ratio(double curvature_ratio);
// The ellipse's size factor q = (K(e) - E(e)) / e^2 of its axis ratio b/a in (0, 1], e^2 = 1 -
// (b/a)^2: a^3 = 3 N q / (2 pi E* A). pi/4 at b/a = 1 (the disc). Throws std::invalid_argument
// naming axis_ratio outside (0, 1] or NaN.
double hertz_size_factor(double axis_ratio);

// How an ellipse's b/a and size factor are found from B/A: `exact` solves the elliptic-integral
// equation (hertz_axis_ratio, to 1e-15: models' callers and the scenarios' predictions); `table`
// interpolates HertzShapeTable (hertz_shape_table.hpp: within 1e-9, without the solve's twenty or
// so elliptic integrals, the solver's choice), and solves outside the table's range.
enum class HertzSolution { exact, table };

enum class HertzShape { disc, ellipse, line };
std::string_view to_string(HertzShape shape);  // "disc", "ellipse", "line"

struct HertzContact {
  HertzShape shape = HertzShape::disc;
  // disc: the radius a; ellipse: the major semi-axis a; line: the half-length L_f / 2.
  double semi_major = 0.0;
  // disc: a; ellipse: the minor semi-axis b; line: the half-width (section 3's a).
  double semi_minor = 0.0;
  // The direction of semi_major from the fingertip's reference direction, [0, pi); 0 for a disc
  // and for a line contact cut by the fingertip's ends (it lies along the fingertip).
  double major_axis_angle = 0.0;
  // p0 (Pa): disc and ellipse p0 sqrt(1 - (x/a)^2 - (y/b)^2), p0 = 3 N / (2 pi a b); line
  // p0 sqrt(1 - (y/a)^2) along L_f, p0 = 2 N / (pi a L_f) (section 2, k = 2). 0 at N = 0.
  double peak_pressure = 0.0;
  RelativeCurvatures curvatures;
};

// The Hertz contact of a geometry pressed by N (N, >= 0) with the effective modulus E* (Pa, > 0).
// Throws std::invalid_argument naming the value: a negative, zero or NaN radius or length, a
// non-finite angle, N < 0 or NaN, E* <= 0 or NaN, two flat surfaces (no curvature: no Hertz
// contact), or a contact along a straight line of a fingertip without a finite length.
HertzContact hertz_contact(const HertzGeometry& geometry, double effective_modulus,
                           double normal_force, HertzSolution solution = HertzSolution::exact);

// E* = [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]^-1 (Pa) of two elastic bodies; E2 = infinity is a rigid
// second body (E* = E1 / (1 - nu1^2)). Throws on E <= 0, NaN, nu outside [0, 0.5], or both rigid.
double effective_modulus(double modulus1, double poisson1, double modulus2, double poisson2);

// The object's surface at the contact, relative to the fingertip, and its material.
struct ObjectSurface {
  PrincipalRadii radii;
  double crossing_angle = 0.0;  // alpha, rad, from the fingertip's reference direction (its axis)
  double modulus = std::numeric_limits<double>::infinity();  // E (Pa); infinity: rigid
  double poisson = 0.0;                                      // nu, [0, 0.5]
};

// A fingertip description (fingertip.hpp) on a curved object (docs/model.md section 8):
// - Hertz contact size (E, nu): hertz_contact with the fingertip's shape and the two materials.
// - A measured fit a = c N^gamma, measured on a flat face: the fit's apparent modulus at this N
//   (the E* with which Hertz on a flat face gives the fit's a at this N) stands for the
//   fingertip, in series with the object's compliance; then Hertz as above. A hemisphere's disc
//   is then c N^gamma (R_eff / R)^(1/3), its ellipse Hertz's shape scaled by the fit, and a
//   hemicylinder's line contact c N^gamma (R_eff / R)^(1/2).
// Validates the fingertip and the object (the object's fields named "object.<field>").
HertzContact curved_contact(const FingertipDescription& fingertip, const ObjectSurface& object,
                            double normal_force, HertzSolution solution = HertzSolution::exact);
// The fingertip's surface against the object's as hertz_contact takes them (the hemicylinder's
// length bounding its contacts), without checking either.
HertzGeometry hertz_geometry(const FingertipDescription& fingertip, const ObjectSurface& object);

}  // namespace softfinger::models
