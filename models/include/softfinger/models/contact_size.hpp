#pragma once
// Contact size against normal force, a = c N^gamma (docs/model.md section 3; paper Eq. 2).
//   hemicylinder: gamma = n/(n+1)  in (0, 1/2];  Hertz line contact a = sqrt(4 N R / (pi L_f E*))
//   hemisphere:   gamma = n/(2n+1) in (0, 1/3];  Hertz             a = (3 N R / (4 E*))^(1/3)
//   E* = E / (1 - nu^2), the fingertip against a rigid object.
// SI throughout: N in newtons, a in metres, c in m / N^gamma.
#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

struct ContactSizeLaw {
  FingertipShape shape;
  double c;      // m / N^gamma, > 0
  double gamma;  // (0, 1/2] hemicylinder, (0, 1/3] hemisphere

  // A measured fit; throws std::invalid_argument if c <= 0 or gamma is out of range for shape.
  static ContactSizeLaw from_fit(FingertipShape shape, double c, double gamma);
  // Hertz for a hemisphere of radius R (m) of modulus E (Pa) and Poisson ratio nu in [0, 0.5].
  static ContactSizeLaw hertz_hemisphere(double radius, double modulus, double poisson);
  // Hertz line contact for a hemicylinder of radius R (m) with contact length L_f (m).
  static ContactSizeLaw hertz_hemicylinder(double radius, double modulus, double poisson,
                                           double contact_length);

  // a (m) for N (N, >= 0; throws on negative or NaN).
  double half_width(double normal_force) const;
  // The inverse N(a) (N) for a (m, >= 0).
  double normal_force(double half_width) const;
};

// E* = E / (1 - nu^2) (Pa); throws on E <= 0 or nu outside [0, 0.5].
double effective_modulus(double modulus, double poisson);

}  // namespace softfinger::models
