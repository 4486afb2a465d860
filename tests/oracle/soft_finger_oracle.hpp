#pragma once
// The simulation accuracy tests' oracle: the soft-finger model of docs/model.md computed again,
// from the inputs' own values, by code that shares nothing with the library.
//
// - Inputs are read from the URDF files' text with TinyXML2 (not the loader), or taken from the
//   options a test sets; nothing is read back from a loaded body or from a scenario's result.
// - The contact half-width is the closed form of docs/model.md section 3 (Hertz) or the fit,
//   written here again (not models::ContactSizeLaw).
// - The pressure is the profile w of section 2 normalised here by quadrature (not the library's
//   C_k), and every limit comes from the patch's friction power D(t) = mu * integral p |v| dA for
//   a rigid twist t of the patch, by adaptive Simpson (tests/models/reference_quadrature.hpp;
//   the library integrates along centres of rotation with tanh-sinh and elliptic integrals).
//   D is the support function of the limit surface (the largest power any friction wrench on
//   the surface can take from the twist), so
//     m_z,max = D(pure spin),   mu N = D(pure slide),
//   and the integrated surface's radius along a load q is min over twists t with t.q > 0 of
//   D(t) / (t . q / |q|) (a convex set is the intersection of its supporting half-spaces).
// - The scenario predictions of docs/model.md section 6 are solved here again (bisection).
//
// Slow by the library's standards (milliseconds to a second per call); tests call it a few
// times each.
#include <filesystem>
#include <optional>

namespace softfinger::oracle {

// The scenes' gravity (docs/model.md section 6 and the scenarios' documentation: 9.81 m/s^2).
inline constexpr double kGravity = 9.81;

enum class Shape { hemicylinder, hemisphere };

// A fingertip as its input states it.
struct Fingertip {
  Shape shape = Shape::hemicylinder;
  double radius = 0.0;  // R (m)
  double length = 0.0;  // hemicylinder: full length L (m)
  double mu = 0.0;
  double k = 2.0;  // pressure shape factor; infinity allowed
  // Contact size: Hertz from (E, nu) against a rigid object, or a fit a = c N^gamma.
  bool hertz = true;
  double modulus = 0.0, poisson = 0.0;
  double c = 0.0, gamma = 0.0;
};

// The fingertip of a gripper URDF: the attributes of its softfinger:fingertip elements (all of
// them must agree, as in the project's grippers). Throws std::runtime_error naming the file.
Fingertip fingertip_from_urdf(const std::filesystem::path& gripper_urdf);
// The sum of the <mass value> of the links of an object URDF.
double mass_from_urdf(const std::filesystem::path& object_urdf);

// One fingertip's patch at normal force N.
struct Patch {
  Shape shape = Shape::hemicylinder;
  double half_width = 0.0;   // a (m): the rectangle's half-width across the axis, or the disc's radius
  double half_length = 0.0;  // l (m): the rectangle's half-length along the axis; 0 for a disc
  double k = 2.0;
  double mu = 0.0;
  double normal_force = 0.0;  // N
};
Patch patch_at(const Fingertip& fingertip, double normal_force);

// A rigid twist of the patch in its plane: velocity of the patch centre (x along the hemicylinder's
// axis, y across it) and spin about the normal.
struct Twist {
  double vx = 0.0, vy = 0.0, omega = 0.0;
};
// D(t) = mu * integral of p |v| dA (W): the friction power of the sliding patch.
double friction_power(const Patch& patch, const Twist& twist);

double force_limit(const Patch& patch);   // mu N, from D of a unit slide (checks the normalisation)
double moment_limit(const Patch& patch);  // m_z,max, from D of a unit spin

// The load's level on a limit surface: 1 on its boundary, below 1 inside. Force components along
// and across the hemicylinder's axis (any split for a disc), moment about the normal.
double ellipse_level(const Patch& patch, double force, double moment);
double integrated_level(const Patch& patch, double force_along, double force_across, double moment);

// The scenario predictions on the ellipse (docs/model.md section 6), each patch carrying half of
// the weight W (N) and, for the bar held at offset e (m), half of its moment.
double release_onset_grip_force(double mass, double mu);
double hold_utilisation(double mass, double mu, double grip_force);
double pivot_onset_grip_force(const Fingertip& fingertip, double weight, double offset);
// The wrist angle from hanging at which the ellipse is reached; empty if the bar holds to level.
std::optional<double> wrist_rotate_onset_angle(const Fingertip& fingertip, double weight,
                                               double offset, double grip_force);

}  // namespace softfinger::oracle
