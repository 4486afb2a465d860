#pragma once
// The soft-finger law of one fingertip: from its description and a patch (the normal force N and,
// for a hemicylinder, the half-length l in contact), the contact size, the pitch and the limit
// surface the patch can hold (docs/model.md sections 3, 5 and 6):
//
//   a = c N^gamma                      contact half-width (radius of the disc), Eq. 2
//   beta = l / a                       rectangle only (1 for the disc)
//   lambda(k, beta)                    characteristic pitch m_z,max / (a mu N), Eq. 18
//   f_t,max = mu N,  m_z,max = lambda a mu N
//   (f_t / f_t,max)^2 + (m_z / m_z,max)^2 <= 1      the elliptical limit surface, Eq. 19
//
// Everything that needs these (the solver's limits, the scenario predictions, the pinch
// capacity, compare's curves) asks this class, so the law is written once. Where lambda comes
// from is the one choice: PitchSource::table interpolates the tabulated integration (pitch_table.hpp,
// relative error below 1e-6, no integration per call: the solver's choice), PitchSource::integration
// integrates at every call (limit_surface.hpp, 1e-10: the predictions', so that they check the
// solver's table rather than share it). The same choice takes a Hertz ellipse's shape on a curved
// object (patch_on) from its table (hertz_shape_table.hpp, below 1e-9) or solves it exactly.
//
// Outside the rectangle's integrated range beta in [1e-3, 1e3] both sources continue the same way:
// below, lambda(1e-3) (the strip limit); above, lambda(1e3) + (beta - 1e3) / 2 (the long patch,
// m_z,max -> mu N l / 2).
#include <string_view>

#include "softfinger/models/contact_size.hpp"
#include "softfinger/models/fingertip.hpp"
#include "softfinger/models/hertz_contact.hpp"

namespace softfinger::models {

class PitchTable;
class IntegratedLimitSurface;

enum class PitchSource { table, integration };

// The elliptical limit surface of a patch in physical units (Eq. 19).
struct EllipticLimitSurface {
  double force_limit = 0.0;   // mu N, N (or N s for impulses: the surface scales with N)
  double moment_limit = 0.0;  // lambda a mu N, N m

  // sqrt((f_t / f_t,max)^2 + (m_z / m_z,max)^2): below 1 the patch sticks, 1 on the surface.
  // A patch without normal force holds nothing: 0 for a zero load, infinity otherwise.
  double level(double tangential_force, double moment) const;
  // The largest |m_z| the patch holds together with |f_t| (0 from f_t,max on).
  double moment_at(double tangential_force) const;
};

// The shape of a patch and its size law (docs/model.md section 8). On a flat face it is the
// fingertip's own: the rectangle (hemicylinder) or the disc (hemisphere), a = c N^gamma of
// section 3. On a curved object the Hertz contact decides: a disc, an ellipse, or a rectangle (a
// line contact) with its own c, and for a hemicylinder crossing a cylinder its own gamma (an
// ellipse grows as N^(1/3), a line contact as N^(1/2)).
enum class PatchShape { rectangle, disc, ellipse };
std::string_view to_string(PatchShape shape);  // "rectangle", "disc", "ellipse"

struct PatchSize {
  PatchShape shape = PatchShape::disc;
  // a = exp(log_c) N^gamma (m): the rectangle's half-width, the disc's radius, the ellipse's
  // major semi-axis.
  double log_c = 0.0;
  double gamma = 0.0;
  double aspect = 1.0;      // b / a: the ellipse's (1 for the disc, 0 for the rectangle)
  double log_pitch = 0.0;   // ln lambda of the disc or the ellipse (the rectangle's depends on beta)
  // The ellipse's major axis from the fingertip's reference direction (rad, [0, pi)); 0 otherwise.
  double major_axis_angle = 0.0;
  bool operator==(const PatchSize&) const = default;
};

// One patch under the law.
struct PatchLimits {
  PatchShape shape = PatchShape::disc;

  double normal_force = 0.0;  // N, N
  double half_width = 0.0;    // a, m
  double half_length = 0.0;   // l, m (the rectangle's, as given; a for the disc and the ellipse)
  double semi_minor = 0.0;    // b, m: the ellipse's minor semi-axis (a for the disc, 0 for the rectangle)
  double beta = 1.0;          // l / a (1 for the disc)
  double pitch = 0.0;         // lambda
  double log_beta = 0.0;      // ln(beta), for the integrated surface (0 for the disc)
  EllipticLimitSurface surface;  // the limits, and the ellipse through them
  double force_limit() const { return surface.force_limit; }
  double moment_limit() const { return surface.moment_limit; }
};

class SoftFingerLaw {
 public:
  // Validates the description (validate(), fingertip.hpp: the exception names the fingertip and
  // the field). With PitchSource::table a hemicylinder's table is built on first use of its k
  // (about 0.2 s) and shared for the program's life.
  explicit SoftFingerLaw(const FingertipDescription& fingertip, PitchSource pitch = PitchSource::table);

  const FingertipDescription& fingertip() const { return fingertip_; }
  const ContactSizeLaw& contact_size() const { return size_; }
  bool rectangular() const { return fingertip_.shape == FingertipShape::hemicylinder; }
  // The integrated surface of the fingertip's shape and k if its limit_surface is integrated
  // (built on first use of that shape and k, about 20 ms), else null: the ellipse.
  const IntegratedLimitSurface* integrated_surface() const { return integrated_; }

  // lambda(k, beta) for beta >= 0 (the rectangle's; the disc's ignores beta).
  double pitch(double beta) const;
  // The patch at normal force N >= 0 with half-length l >= 0 (m; the rectangle's, ignored for
  // the disc). Throws std::invalid_argument naming normal_force or half_length otherwise.
  PatchLimits patch(double normal_force, double half_length) const;
  // The same for a patch of the given shape and size (flat_patch() or patch_on()).
  PatchLimits patch(double normal_force, double half_length, const PatchSize& size) const;

  // The fingertip's own patch on a flat face: section 3's c and gamma, the rectangle or the disc.
  const PatchSize& flat_patch() const { return flat_; }
  // A hemicylinder on a flat face touching over L_c of its length L only (an edge, a narrow
  // object: docs/model.md section 8, "Edges"): the same load over the shorter line, a = c (N L /
  // L_c)^gamma (Hertz: sqrt(4 N R / (pi L_c E*))). The flat patch for L_c >= L or a hemisphere.
  // Throws std::invalid_argument naming contact_length unless 0 < L_c (finite).
  PatchSize flat_patch_over(double contact_length) const;
  // The patch on a curved object (hertz_contact.hpp: the object's radii and crossing angle from
  // the fingertip's axis, its material) near normal force N > 0: the Hertz contact's shape at N
  // (a hemicylinder's ellipse becomes a line contact where it would be longer than the
  // fingertip, at an N that depends on the crossing) and its size law a = c N^gamma through N.
  // A rectangle's l stays the caller's (the length in contact). An ellipse's lambda(k, b/a) is
  // that of docs/model.md section 5, "Elliptical patches" (from the table or the integration, as
  // the rectangle's), its b/a and size factor from HertzSolution::table or ::exact likewise.
  // Throws std::invalid_argument
  // naming the bad value (curved_contact's messages, or normal_force).
  PatchSize patch_on(const ObjectSurface& object, double normal_force) const;
  // The solver's form, without pow: ln(lambda a) at ln N, for ln l (rectangle; ignored for the
  // disc; -inf or very negative for l = 0). With exponent: also d ln(lambda a) / d ln N =
  // gamma (1 - d ln lambda / d ln beta) there. No allocation; with PitchSource::table one
  // interpolation and no transcendental call.
  // With log_beta: also ln(beta) = ln l - ln a (0 for the disc).
  double log_pitch_times_half_width(double log_normal_force, double log_half_length,
                                    double* exponent = nullptr, double* log_beta = nullptr) const;
  // The same for a patch of the given shape and size.
  double log_pitch_times_half_width(double log_normal_force, double log_half_length, const PatchSize& size,
                                    double* exponent = nullptr, double* log_beta = nullptr) const;

 private:
  double log_pitch(double log_beta, double* slope) const;

  FingertipDescription fingertip_;
  ContactSizeLaw size_;
  PitchSource source_;
  const PitchTable* table_ = nullptr;  // rectangle with PitchSource::table
  const IntegratedLimitSurface* integrated_ = nullptr;
  double disc_pitch_ = 0.0;            // the disc's lambda(k), for either shape (curved objects)
  PatchSize flat_;
};

}  // namespace softfinger::models
