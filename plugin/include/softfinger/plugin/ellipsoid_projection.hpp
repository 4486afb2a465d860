#pragma once
// Projection of a trial friction impulse onto the elliptical limit surface, in the metric of the
// patch's effective mass (docs/model.md sections 5 and 6; paper Eq. 19).
//
// Notation. A patch impulse is p = (p_1, p_2, p_z): the two tangential components (N s) and the
// spin about the patch normal (N m s). The limit set is the ellipsoid
//
//     E = { p : (p_1^2 + p_2^2) / F^2 + p_z^2 / M^2 <= 1 },   F = mu N dt,  M = m_z,max dt,
//
// and K (3x3, symmetric positive definite) is the effective mass of the patch: a change dp of
// the impulse changes the relative twist by K dp.
//
// What is solved. Given the trial impulse t that would stop the relative twist, find
//
//     p* = argmin_{p in E} (p - t)^T K (p - t).
//
// Then the twist left after applying p*, K (p* - t), is -s grad g(p*) with s >= 0 (KKT): the
// patch slides along the outward normal of the ellipsoid, the maximum-dissipation rule of
// docs/model.md section 6. Scaling p = S q, S = diag(F, F, M), maps E to the unit ball and K to
// K' = S K S; q(s) = (K' + s I)^-1 K' z with z = S^-1 t, and s solves |q(s)| = 1. We take
// Newton steps on psi(s) = 1 - 1/|q(s)| (the Hebden / More-Sorensen form): psi is convex and
// decreasing, so Newton from s = 0 rises monotonically to the root without overshooting.
//
// Degenerate limits (F <= 0 or M <= 0, i.e. no normal force or no friction) give p* = 0.
#include <Eigen/Core>

namespace softfinger::plugin {

struct EllipsoidProjection {
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  // p* (N s, N s, N m s)
  bool clamped = false;  // true if t was outside E and p* lies on its boundary (sliding)
  int newton_steps = 0;  // for tests and diagnostics
};

// force_limit F (N s, >= 0), moment_limit M (N m s, >= 0), K symmetric positive definite.
// No allocation; about ten 3x3 solves in the worst case.
EllipsoidProjection project_onto_limit_ellipsoid(const Eigen::Matrix3d& effective_mass,
                                                 const Eigen::Vector3d& trial, double force_limit,
                                                 double moment_limit);

// g(p) = (p_1^2 + p_2^2) / F^2 + p_z^2 / M^2: 1 on the boundary of E. F, M > 0.
inline double limit_ellipsoid_level(const Eigen::Vector3d& p, double F, double M) {
  return (p.x() * p.x() + p.y() * p.y()) / (F * F) + (p.z() * p.z()) / (M * M);
}

}  // namespace softfinger::plugin
