#pragma once
// A fingertip description: what the soft-finger law (soft_finger_law.hpp) and the plugin need to
// know about a fingertip to turn its contacts into soft-finger patches (docs/model.md sections 3
// and 6). Plain data, no Bullet: the plugin keeps the body frame's axis, models/ the rest.
//
//   shape         hemisphere, or hemicylinder with its length and axis in the body frame
//   radius R      m, > 0
//   mu            friction coefficient, >= 0
//   k             pressure-profile shape factor, 0.1 <= k <= inf (docs/model.md section 2)
//   contact size  a = c N^gamma, either a measured fit (c, gamma) or Hertz from (E, nu)
//                 (docs/model.md section 3; for a hemicylinder Hertz uses the full length as L_f)
//
// The struct is plain data with the project defaults (docs/model.md section 3: R = 10 mm, E = 1 MPa,
// nu = 0.5, mu = 0.8, k = 2, hemicylinder length 20 mm, Hertz contact size). Fill it (from a
// URDF, the command line, code), then validate() it, or let register_fingertip() do so; it
// throws std::invalid_argument "fingertip <name>.<field>: <reason> (got <value>)".
#include <array>
#include <string>
#include <string_view>

#include "softfinger/models/contact_size.hpp"
#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

// How the contact half-width a grows with the normal force N.
struct ContactSizeSpec {
  enum class Kind { hertz, fit };
  Kind kind = Kind::hertz;
  // Kind::hertz: the fingertip material against a rigid object.
  double modulus = 1.0e6;  // E, Pa, > 0
  double poisson = 0.5;    // nu, [0, 0.5]
  // Kind::fit: a = c N^gamma measured.
  double c = 0.0;      // m / N^gamma, > 0
  double gamma = 0.0;  // (0, 1/2] hemicylinder, (0, 1/3] hemisphere

  static ContactSizeSpec hertz(double modulus, double poisson) {
    ContactSizeSpec s;
    s.kind = Kind::hertz;
    s.modulus = modulus;
    s.poisson = poisson;
    return s;
  }
  static ContactSizeSpec fit(double c, double gamma) {
    ContactSizeSpec s;
    s.kind = Kind::fit;
    s.c = c;
    s.gamma = gamma;
    return s;
  }
};

// Which limit surface a fingertip's patches slide on (docs/model.md sections 5, 6 and 10).
//   ellipse     the paper's Eq. 19 through pure spin and pure translation: the default, to
//               reproduce the paper;
//   integrated  the surface of the pressure distribution itself (integrated_limit_surface.hpp).
enum class LimitSurfaceKind { ellipse, integrated };
std::string_view to_string(LimitSurfaceKind kind);
// "ellipse" or "integrated"; throws std::invalid_argument naming the value otherwise.
LimitSurfaceKind parse_limit_surface(std::string_view name);

struct FingertipDescription {
  FingertipShape shape = FingertipShape::hemicylinder;
  double radius = 0.010;  // R, m, > 0
  // Hemicylinder only: full length of the cylinder (m, > 0) and its axis in the body frame
  // (any non-zero vector; normalised on use). Ignored for a hemisphere.
  double length = 0.020;
  std::array<double, 3> axis = {0.0, 0.0, 1.0};
  double mu = 0.8;  // >= 0
  double k = 2.0;   // 0.1 <= k <= inf (kMinShapeFactor, fingertip_shape.hpp)
  ContactSizeSpec contact_size = ContactSizeSpec::hertz(1.0e6, 0.5);
  LimitSurfaceKind limit_surface = LimitSurfaceKind::ellipse;
  std::string name;  // optional, used in messages and reports
};

// Throws std::invalid_argument naming the field if the description is not usable: radius <= 0,
// length <= 0 or a zero axis (hemicylinder), mu < 0, k < 0.1 (or NaN), Hertz E <= 0 or nu outside
// [0, 0.5], fit c <= 0, gamma outside (0, 1/2] (hemicylinder) or (0, 1/3] (hemisphere); NaN
// anywhere.
void validate(const FingertipDescription& fingertip);

// The contact-size law a = c N^gamma of the fingertip (validates first).
ContactSizeLaw contact_size_law(const FingertipDescription& fingertip);

// Hemicylinder: the axis normalised (validates first). Hemisphere: {0, 0, 1}, unused.
std::array<double, 3> unit_axis(const FingertipDescription& fingertip);

}  // namespace softfinger::models
