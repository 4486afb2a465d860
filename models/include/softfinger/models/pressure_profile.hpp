#pragma once
// Pressure profiles over the contact patch (docs/model.md section 2; paper Eqs. 3, 5, 6;
// Xydas & Kao 1999 for the disc).
//
//   rectangle (hemicylinder): p(x, y) = C_k N / (pi a L) (1 - |y/a|^k)^(1/k),  |x| <= l, |y| <= a
//                             C_k  = pi k Gamma(2/k) / Gamma(1/k)^2            (Eq. 5)
//   disc      (hemisphere):   p(r)   = C'_k N / (pi a^2) (1 - (r/a)^k)^(1/k),   r <= a
//                             C'_k = 3 k Gamma(3/k) / (2 Gamma(1/k) Gamma(2/k))
//
// k is the shape factor, 0.1 <= k <= infinity (std::numeric_limits<double>::infinity() is the
// uniform profile: C_k = pi/2, C'_k = 1). Both integrate to N for every k.
#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

// C_k of the rectangular patch (dimensionless, between pi/2 and +inf as k goes inf..0).
double rectangle_pressure_coefficient(double k);
// C'_k of the circular patch (dimensionless; 1.5 at k = 2, 1 for the uniform profile).
double disc_pressure_coefficient(double k);
// C_k or C'_k for the patch a fingertip shape makes.
double pressure_coefficient(FingertipShape shape, double k);

// The profile's shape w(s) = (1 - |s|^k)^(1/k) for |s| <= 1, 0 outside; s = y/a or r/a.
double pressure_shape(double k, double s);
// The same, given also t = 1 - |s| computed without cancellation (accurate next to the edge).
double pressure_shape_near_edge(double k, double s, double t);

// Rectangular patch of half-width a (m, > 0) and half-length l (m, > 0) under normal force
// N (N, >= 0). Pressure in Pa at (x, y) in the patch frame (x along the cylinder axis).
struct RectangularPressure {
  double k;
  double coefficient;  // C_k
  explicit RectangularPressure(double shape_factor);
  double at(double normal_force, double half_width, double half_length, double x, double y) const;
};

// Circular patch of radius a (m, > 0). Pressure in Pa at (x, y).
struct DiscPressure {
  double k;
  double coefficient;  // C'_k
  explicit DiscPressure(double shape_factor);
  double at(double normal_force, double radius, double x, double y) const;
};

}  // namespace softfinger::models
