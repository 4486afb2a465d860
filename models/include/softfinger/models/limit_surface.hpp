#pragma once
// Friction limit surfaces by converged numerical integration (docs/model.md sections 4 and 5;
// paper Eqs. 7-20 with the errata of docs/model.md section 7).
//
// Units and normalisation. Lengths are in units of a (the half-width of the rectangle, the
// radius of the disc); the rectangle spans |x| <= beta, |y| <= 1 with beta = l / a and x
// along the cylinder axis. Forces are divided by mu N, moments by a mu N.
//
// Sign convention. A planar twist of the patch is (vx, vy, omega): the velocity of the patch
// centre and the spin about the normal z. A point q moves with v(q) = (vx - omega y,
// vy + omega x) (Eq. 7) and carries the Coulomb force mu p v/|v| (Eq. 8): the wrench returned
// is the one the part applies to the support (Eq. 9 with the erratum m_z = x df_y - y df_x),
// so its power f.v + m omega is >= 0. The centre of rotation (COR) of a twist with omega != 0
// is c = (-vy, vx) / omega; a COR at distance d >= 0 along an axis, turning with omega > 0,
// gives m_z > 0 and a tangential force of magnitude f_t, and the curve points below report
// (f_t, m_z) as magnitudes, as the paper does.
//
// How it is computed (docs/model.md section 4). Near field (COR within a few patch sizes): the
// integral along x of the rectangle (and the angular integral of the disc, as complete
// elliptic integrals) is taken in closed form, and the remaining 1-D integral by tanh-sinh
// quadrature split at every kink (the COR's own coordinate, the profile's non-smooth points),
// which copes with the infinite slope of the profile at the patch edge. Far field and pure
// translation: the closed forms lose digits to cancellation, so the full 2-D integral is taken
// in the twist form, whose integrand is analytic across the patch in that regime. Levels of
// the tanh-sinh rule are added until the estimated relative error is below the tolerance.
#include <vector>

#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

struct QuadratureOptions {
  double tolerance = 1e-10;  // target relative error of every integral, in (0, 1e-3]
  int max_level = 8;         // tanh-sinh levels (step 2^-level); throws if not converged
};

struct Twist {
  double vx = 0.0;     // velocity of the patch centre, units of a per unit time
  double vy = 0.0;
  double omega = 0.0;  // spin about the patch normal
};

struct Wrench {
  double fx = 0.0;  // f_x / (mu N)
  double fy = 0.0;  // f_y / (mu N)
  double mz = 0.0;  // m_z / (a mu N)
};

enum class CorAxis { x, y };  // x: along the cylinder axis (the paper's case); y: across it

struct CurvePoint {
  double d;   // COR distance from the patch centre along the axis, units of a (inf: translation)
  double ft;  // |f_t| / (mu N)
  double mz;  // m_z / (a mu N)
};

// Summary of one boundary curve against its elliptical approximation (Eq. 19).
struct CurveSummary {
  double lambda;              // m_z,max / (a mu N) at the COR at the centre
  double area_ni;             // area under the integrated curve in (f_t/(mu N), m_z/(a mu N))
  double area_ellipse;        // quarter-ellipse area pi lambda / 4
  double max_radial_gap_pct;  // 100 (|point| / ellipse radius - 1) where its magnitude is
                              // largest; negative: the integrated curve is inside the ellipse
  double gap_at_d;            // COR distance (units of a) where that gap is found
};

// One contact patch: a rectangle (hemicylinder) of aspect ratio beta or a disc (hemisphere).
class LimitSurface {
 public:
  // Throws std::invalid_argument naming k or beta when they are out of range (k in [0.1, inf],
  // beta in [1e-3, 1e3]: see fingertip_shape.hpp).
  static LimitSurface rectangle(double k, double beta, QuadratureOptions options = {});
  static LimitSurface disc(double k, QuadratureOptions options = {});
  static LimitSurface for_shape(FingertipShape shape, double k, double beta,
                                QuadratureOptions options = {});

  FingertipShape shape() const { return shape_; }
  double k() const { return k_; }
  double beta() const { return beta_; }  // 1 for the disc
  double pressure_coefficient() const { return coefficient_; }

  // The normalised wrench for any planar twist (not all zero); pure translation included.
  Wrench wrench(const Twist& twist) const;
  // The normalised wrench for a COR at (cx, cy) turning with omega = +1.
  Wrench wrench_at_cor(double cx, double cy) const;
  // One point of the boundary curve for a COR at distance d in [0, inf] along an axis
  // (ignored for the disc, which is symmetric).
  CurvePoint point(CorAxis axis, double d) const;

  // lambda = m_z,max / (a mu N): the characteristic pitch (Eq. 18), COR at the centre.
  double pitch() const;

  // The boundary point along a wrench direction (not all zero; the units above): the wrench of
  // the sliding twist whose wrench points that way, found by Newton's method on the twist's two
  // angles with finite-difference derivatives (about 20 integrations). The radial function of the
  // integrated surface by integration alone, the oracle for its tables. Throws std::runtime_error
  // if it does not converge to 1e-9 in direction. With twist: that sliding twist, the surface's
  // outward normal there (in the dual of the coordinates with the moment divided by lambda:
  // (v_x, v_y, lambda omega)).
  Wrench boundary_along(const Wrench& direction, Twist* twist = nullptr) const;

  // The boundary curve from pure rotation (d = 0) to pure translation (d = inf), n >= 2
  // points. Points are spaced evenly in the direction of the twist in the ellipse's
  // normalised plane, d = lambda cot(theta), so both ends of the curve are resolved.
  std::vector<CurvePoint> curve(CorAxis axis, int points) const;
  // Converged area under the curve, quarter-ellipse area and the largest radial gap.
  CurveSummary summary(CorAxis axis) const;

 private:
  LimitSurface(FingertipShape shape, double k, double beta, QuadratureOptions options);
  FingertipShape shape_;
  double k_;
  double beta_;
  double coefficient_;
  QuadratureOptions options_;
};

// m_z / (a mu N) on the ellipse of pitch lambda at a normalised tangential force ft in [0, 1].
double ellipse_moment(double lambda, double ft);

// Shorthands for the characteristic pitch.
double rectangle_pitch(double k, double beta, QuadratureOptions options = {});
double disc_pitch(double k, QuadratureOptions options = {});
// The disc's closed form, 2 C'_k Gamma(3/k) Gamma(1 + 1/k) / (k Gamma(1 + 4/k)) (3 pi / 16 at
// k = 2, 2/3 uniform): an oracle for the integration, not used by it.
double disc_pitch_closed_form(double k);

}  // namespace softfinger::models
