#pragma once
// Elliptical contact patches (docs/model.md section 5, "Elliptical patches"): the pressure
// family of section 2 over an ellipse of semi-axes a >= b, x along the major axis,
//
//   p(x, y) = C_k N / (pi a b) (1 - rho^k)^(1/k),   rho^2 = (x/a)^2 + (y/b)^2 <= 1,
//
// with C_k the disc's C'_k (pressure_profile.hpp): in the coordinates x = a rho cos(phi),
// y = b rho sin(phi) the area element is a b rho drho dphi and the profile depends on rho
// alone, so the normalisation is the disc's. The disc is the aspect b/a = 1.
//
// Units as in limit_surface.hpp, with a the semi-major axis: lengths in units of a, forces
// divided by mu N, moments by a mu N; the same twist and wrench conventions.
#include <string_view>
#include <vector>

#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {

// The aspect ratio b/a of an elliptical patch: 0 < b/a <= 1 (a is the semi-major axis). Throws
// std::invalid_argument "<what>: ... (got <value>)" otherwise (NaN included).
void require_ellipse_aspect(double aspect, std::string_view what = "aspect");

// C_k of the ellipse (dimensionless): disc_pressure_coefficient(k), 1.5 at k = 2.
double ellipse_pressure_coefficient(double k);

// Elliptical patch of semi-major axis a (m, > 0) and aspect b/a. Pressure in Pa at (x, y) in the
// patch frame (x along the major axis).
struct EllipticalPressure {
  double k;
  double aspect;       // b / a
  double coefficient;  // C_k
  EllipticalPressure(double shape_factor, double aspect_ratio);
  double at(double normal_force, double semi_major, double x, double y) const;
};

// The limit surface of an elliptical patch by converged numerical integration over the ellipse
// (docs/model.md sections 4 and 5). In the coordinates (rho, phi) above, the inner integral over
// phi is split at the angles where the sliding speed is stationary (its minima are where the
// COR's near-singularity is) and the outer one over rho at the COR's own rho and where the
// rho-ellipse touches the line x = c_x; both by tanh-sinh quadrature, so the COR may be anywhere
// in the plane, inside the patch or out.
class EllipticalLimitSurface {
 public:
  // Throws std::invalid_argument naming k or the aspect when out of range (k in [0.1, inf],
  // 0 < aspect <= 1), or the quadrature options.
  EllipticalLimitSurface(double k, double aspect, QuadratureOptions options = {});

  double k() const { return k_; }
  double aspect() const { return aspect_; }  // b / a
  double pressure_coefficient() const { return coefficient_; }

  // The normalised wrench for any planar twist (not all zero); pure translation included.
  Wrench wrench(const Twist& twist) const;
  // The normalised wrench for a COR at (cx, cy) (finite, units of a) turning with omega = +1.
  Wrench wrench_at_cor(double cx, double cy) const;
  // One point of the boundary curve for a COR at distance d in [0, inf] along an axis
  // (x: the major axis, y: the minor axis).
  CurvePoint point(CorAxis axis, double d) const;

  // lambda(k, b/a) = m_z,max / (a mu N), the COR at the centre. There the radial and angular
  // integrals separate (docs/model.md section 8): lambda = lambda_disc(k) times the mean over
  // phi of sqrt(cos^2 phi + (b/a)^2 sin^2 phi), each by tanh-sinh quadrature; the radial one is
  // the disc's own, so b/a = 1 gives the disc's pitch to rounding.
  double pitch() const;

  // As LimitSurface::curve and LimitSurface::summary (the COR crosses the edge at d = 1 along x
  // and d = b/a along y).
  std::vector<CurvePoint> curve(CorAxis axis, int points) const;
  CurveSummary summary(CorAxis axis) const;

 private:
  double k_;
  double aspect_;
  double coefficient_;
  QuadratureOptions options_;
};

// lambda(k, b/a) by integration (EllipticalLimitSurface::pitch).
double ellipse_pitch(double k, double aspect, QuadratureOptions options = {});

}  // namespace softfinger::models
