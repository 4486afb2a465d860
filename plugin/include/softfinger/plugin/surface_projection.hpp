#pragma once
// Projection of a trial friction impulse onto the integrated limit surface
// (models::IntegratedLimitSurface, docs/model.md section 10) in the metric of the patch's
// effective mass: the integrated counterpart of ellipsoid_projection.hpp, with the same notation.
//
// In the surface's coordinates q = S^-1 p, S = diag(F, F, M) (F = mu N dt, M = lambda a mu N dt),
// the trial is z = S^-1 t and the metric K' = S K S. We seek q* on the surface minimising
// (q - z)^T K' (q - z). Its KKT condition, K' (q* - z) = -v with v along the outward normal at
// q*, is solved for the sliding twist v instead of q*: the surface point with normal v is the
// table's P(v), so
//
//     R(v) = v + K' (P(v) - z) = 0,   dR/dv = I + K' dP/dv,
//
// three equations in three unknowns, by Newton's method with backtracking on |R|, started from
// the radial projection. The twist left after the impulse, K (p* - t) = -S^-1 v, is then along
// the normal of the table's surface at P(v): sliding is normal to it (maximum dissipation).
// Whether the trial sticks (level(z) <= 1) comes from the surface's radial table. Where Newton
// finds no KKT point (the two tables disagree, or the point table does not resolve a nearly flat
// face of a long patch's surface: docs/model.md section 10) q* is the metric's nearest point of
// the radial table's surface instead, by Gauss-Newton over its direction, if that is nearer.
#include <Eigen/Core>

#include "softfinger/models/integrated_limit_surface.hpp"

namespace softfinger::plugin {

struct SurfaceProjection {
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  // p* (N s, N s, N m s)
  bool clamped = false;  // true if t was outside and p* lies on the surface (sliding)
  int newton_steps = 0;  // for tests and diagnostics
  // True if Newton found no KKT point on the point table's surface and p* is instead the nearest
  // point of the radial table's surface (its sliding twist normal to that surface), found in
  // radial_steps Gauss-Newton steps. For tests and diagnostics.
  bool radial_fallback = false;
  int radial_steps = 0;
  // The sliding twist v found (in the surface's dual coordinates), zero if the trial sticks: the
  // next projection of the same patch may start from its direction.
  Eigen::Vector3d twist = Eigen::Vector3d::Zero();
};

// log_beta: ln(l / a) of the patch (ignored for the disc). F, M >= 0; K symmetric positive
// definite. No allocation. twist_guess: a previous projection's twist for the same patch (zero:
// none). A sliding patch's twist turns little from one solver iteration to the next, so Newton
// started from its direction needs one or two steps; it is used only if it leads towards the
// trial (v . (z - P(v)) > 0), else the start is the one described above.
SurfaceProjection project_onto_integrated_surface(const models::IntegratedLimitSurface& surface, double log_beta,
                                                  const Eigen::Matrix3d& effective_mass, const Eigen::Vector3d& trial,
                                                  double force_limit, double moment_limit,
                                                  const Eigen::Vector3d& twist_guess = Eigen::Vector3d::Zero());

// The level of an impulse: |q| / r(q) with q = S^-1 p (1 on the surface). F, M > 0.
inline double integrated_surface_level(const models::IntegratedLimitSurface& surface, double log_beta,
                                       const Eigen::Vector3d& p, double F, double M) {
  return surface.level(Eigen::Vector3d(p.x() / F, p.y() / F, p.z() / M), log_beta);
}

}  // namespace softfinger::plugin
