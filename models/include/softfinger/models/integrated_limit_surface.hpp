#pragma once
// The limit surface of the pressure distribution itself, tabulated for the solver
// (docs/model.md section 10): the set of friction wrenches (f_x, f_y, m_z) a patch can transmit,
// whose boundary points are the wrenches of sliding twists (limit_surface.hpp, Eqs. 7-9), not the
// paper's ellipse (Eq. 19) fitted through its two ends.
//
// Coordinates. q = (f_x / (mu N), f_y / (mu N), m_z / (lambda a mu N)), x along the cylinder axis,
// lambda = lambda(k, beta) the characteristic pitch: the paper's ellipse is then the unit sphere,
// and the integrated surface touches it at pure rotation (0, 0, +-1) and pure translation
// (|f| = 1, m_z = 0). Twists are taken in the dual coordinates u = (v_x / a, v_y / a, lambda
// omega), so that u . q is the power over a mu N. For a sliding twist u the friction wrench is the
// boundary point P(u) whose outward normal is u (maximum dissipation): P is the gradient of the
// support function D(u) = u . P(u), the patch's dissipation.
//
// Representation (docs/model.md section 10). Per shape and k, over ln(beta) in
// [ln kBetaMin, ln kBetaMax] for the rectangle (the disc has no beta), in one octant (the surface
// is symmetric under each sign flip of q), two tables:
//   radial   r(q / |q|), the distance from the origin to the surface along q, over wrench
//            directions: the stick test and the level;
//   point    P(u), the boundary point of a sliding twist u, over twist directions: the sliding
//            solve (surface_projection.hpp in the plugin).
// Both come from a grid of sliding twists, each integrated: each gives the true point P(u) and the
// tangent plane {q : u . q = D(u)}. r at a node direction omega is min over the planes of
// D(u) / (u . omega), their envelope from outside; where the surface is nearly flat the grid's
// edges are halved with more integrated twists until neighbouring planes meet within
// kEnvelopeError of it. Interpolation: cubic Lagrange in each angle (the grids extended across the
// octant's faces and the pole by the symmetry) and in ln(beta); outside the beta range the end of
// the table is used.
#include <Eigen/Core>
#include <vector>

#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::models {

class IntegratedLimitSurface {
 public:
  static constexpr double kBetaMin = 0.05;
  static constexpr double kBetaMax = 50.0;

  struct Grid {
    int twist_azimuths = 17;     // integrated twists per octant: azimuths over [0, pi/2], >= 2
    int twist_elevations = 17;   // and elevations over [0, pi/2], >= 2 (edges refined)
    int azimuths = 25;           // radial table nodes over [0, pi/2] of the azimuth, >= 4
    int elevations = 25;         // and of the elevation, >= 4
    int betas_per_decade = 3;    // rectangle only, >= 2
    double tolerance = 1e-8;     // of each integration
  };

  // Builds the table by integration (limit_surface.hpp). Throws std::invalid_argument on a k
  // outside [0.1, inf] or a grid below the minimums.
  IntegratedLimitSurface(FingertipShape shape, double k, Grid grid);
  IntegratedLimitSurface(FingertipShape shape, double k) : IntegratedLimitSurface(shape, k, Grid{}) {}
  // The surface of (shape, k) with the default grid, built on first use and kept for the life of
  // the program (thread-safe).
  static const IntegratedLimitSurface& shared(FingertipShape shape, double k);

  FingertipShape shape() const { return shape_; }
  double k() const { return k_; }

  // The boundary point whose outward normal is the twist u (any non-zero vector; only its direction
  // counts) at ln(beta) (ignored for the disc): the integrated wrench of that sliding twist,
  // interpolated between the twists the table was built from (cubic in their azimuth and
  // elevation and in ln(beta)). With jacobian: dP/du (3x3; u in its null space). For the solver's
  // projection (the twist is its unknown); the stick test and the level take the radial table.
  Eigen::Vector3d point(const Eigen::Vector3d& twist, double log_beta, Eigen::Matrix3d* jacobian = nullptr) const;
  // The radial function along q (any non-zero vector) at ln(beta) (ignored for the disc).
  double radius(const Eigen::Vector3d& q, double log_beta) const;
  // The gauge |q| / r(q): below 1 inside (the patch sticks), 1 on the surface; 0 for q = 0.
  // With gradient: its gradient, the outward normal direction of the surface through q (the
  // direction of sliding, maximum dissipation). No allocation.
  double level(const Eigen::Vector3d& q, double log_beta, Eigen::Vector3d* gradient = nullptr) const;

 private:
  struct Slice {
    std::vector<double> radii;            // [elevation][azimuth] of the radial table
    std::vector<Eigen::Vector3d> points;  // [elevation][azimuth] of the integrated twists
  };
  Slice build_slice(double beta) const;
  // P at the octant angles, blended over the beta slices first_slice .. first_slice + 3 with the
  // given weights (zero weights skipped), and its derivatives in the two angles.
  Eigen::Vector3d blended_point(int first_slice, const double slice_weights[4], double azimuth, double elevation,
                                Eigen::Vector3d* d_azimuth, Eigen::Vector3d* d_elevation) const;
  // The (up to four) beta slices around ln(beta) and their weights.
  int beta_stencil(double log_beta, double weights[4]) const;
  // r at a direction with non-negative components, and its derivatives in the octant angles.
  double octant_radius(const Eigen::Vector3d& a, double log_beta, double* d_azimuth, double* d_elevation) const;

  FingertipShape shape_;
  double k_;
  Grid grid_;
  double log_beta0_ = 0.0, log_beta_step_ = 1.0;
  std::vector<Slice> slices_;  // per beta node
};

}  // namespace softfinger::models
