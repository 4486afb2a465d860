#include "softfinger/plugin/surface_projection.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace softfinger::plugin {

SurfaceProjection project_onto_integrated_surface(const models::IntegratedLimitSurface& surface, double log_beta,
                                                  const Eigen::Matrix3d& K, const Eigen::Vector3d& t, double F,
                                                  double M) {
  SurfaceProjection result;
  if (!(F > 0.0) || !(M > 0.0)) {
    result.clamped = t.squaredNorm() > 0.0;
    return result;  // no friction available: p* = 0
  }
  const Eigen::Vector3d scale(F, F, M);
  const Eigen::Vector3d z = t.cwiseQuotient(scale);
  const double level = surface.level(z, log_beta);
  if (level <= 1.0) {
    result.impulse = t;  // inside: the patch sticks
    return result;
  }
  result.clamped = true;
  const Eigen::Matrix3d Ks = scale.asDiagonal() * K * scale.asDiagonal();  // K' = S K S

  // Start: the solution for a trial just outside. There q* is near the radial point z / level,
  // the twist is along that point's normal n and z - q* = c K'^-1 n, whose component along n is
  // n . (z - z / level): c = n . (z - z / level) / (n^T K'^-1 n). (Starting from K' (z - z / level)
  // instead, the twist's direction is K' z's, which for an anisotropic K' can be far from any
  // normal nearby: Newton then lands on the far side of the surface.)
  Eigen::Vector3d normal;
  surface.level(z, log_beta, &normal);
  const Eigen::Vector3d radial = z / level;
  const Eigen::LDLT<Eigen::Matrix3d> Ks_factor(Ks);
  const double normal_mobility = normal.dot(Ks_factor.solve(normal));
  Eigen::Vector3d v = normal * (normal.dot(z - radial) / normal_mobility);
  if (!(normal_mobility > 0.0) || !(v.squaredNorm() > 0.0)) v = Ks * (z - radial);
  Eigen::Matrix3d dP;
  Eigen::Vector3d P = surface.point(v, log_beta, &dP);
  Eigen::Vector3d R = v + Ks * (P - z);
  // |R| relative to |K' z|, the size of the twists involved: 1e-12 is far below float Bullet.
  const double tolerance = 1e-12 * (Ks * z).norm();
  constexpr int kMaxSteps = 30;
  for (int step = 0; step < kMaxSteps && R.norm() > tolerance; ++step) {
    result.newton_steps = step + 1;
    const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() + Ks * dP;
    const Eigen::Vector3d change = J.partialPivLu().solve(-R);
    // Backtracking: halve the step until |R| falls (at most 20 times); v must stay non-zero.
    double fraction = 1.0;
    Eigen::Vector3d v_next, P_next, R_next;
    Eigen::Matrix3d dP_next;
    bool improved = false;
    for (int halving = 0; halving < 20; ++halving, fraction *= 0.5) {
      v_next = v + fraction * change;
      if (!(v_next.squaredNorm() > 0.0)) continue;
      P_next = surface.point(v_next, log_beta, &dP_next);
      R_next = v_next + Ks * (P_next - z);
      // A solution has v . (z - P) = (z - P)^T K' (z - P) > 0: a point with v pointing back
      // towards z is the far side of the surface, however small its |R|.
      if (R_next.norm() < R.norm() && v_next.dot(z - P_next) > 0.0) {
        improved = true;
        break;
      }
    }
    if (!improved) break;  // at the table's resolution: keep the best point found
    v = v_next;
    P = P_next;
    dP = dP_next;
    R = R_next;
  }
  result.impulse = P.cwiseProduct(scale);
  return result;
}

}  // namespace softfinger::plugin
