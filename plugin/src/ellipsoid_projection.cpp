#include "softfinger/plugin/ellipsoid_projection.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace softfinger::plugin {

EllipsoidProjection project_onto_limit_ellipsoid(const Eigen::Matrix3d& K, const Eigen::Vector3d& t,
                                                 double F, double M) {
  EllipsoidProjection result;
  if (!(F > 0.0) || !(M > 0.0)) {
    result.clamped = t.squaredNorm() > 0.0;
    return result;  // no friction available: p* = 0
  }
  if (limit_ellipsoid_level(t, F, M) <= 1.0) {
    result.impulse = t;  // inside: the patch sticks
    return result;
  }
  result.clamped = true;
  const Eigen::Vector3d scale(F, F, M);
  const Eigen::Vector3d z = t.cwiseQuotient(scale);
  const Eigen::Matrix3d Ks = scale.asDiagonal() * K * scale.asDiagonal();  // K' = S K S
  const Eigen::Vector3d rhs = Ks * z;

  // Newton on psi(s) = 1 - 1/|q(s)|, from s = 0 where |q| = |z| > 1.
  double s = 0.0;
  Eigen::Vector3d q = z;
  constexpr int kMaxSteps = 60;
  // |q| = 1 to 1e-12 relative: far below float Bullet's resolution, and reached in a few steps.
  constexpr double kTolerance = 1e-12;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double norm = q.norm();
    if (std::abs(norm - 1.0) <= kTolerance) break;
    Eigen::Matrix3d A = Ks;
    A.diagonal().array() += s;
    const Eigen::LLT<Eigen::Matrix3d> llt(A);
    const Eigen::Vector3d Ainv_q = llt.solve(q);
    const double dpsi = q.dot(Ainv_q) / (norm * norm * norm);  // -psi'(s) > 0
    if (!(dpsi > 0.0)) break;
    const double next = s + (1.0 - 1.0 / norm) / dpsi;
    if (!(next > s)) break;  // converged to rounding
    s = next;
    A = Ks;
    A.diagonal().array() += s;
    q = A.llt().solve(rhs);
    result.newton_steps = step + 1;
  }
  // Rounding can leave |q| a hair above 1; put the result exactly on the surface.
  const double norm = q.norm();
  if (norm > 0.0) q /= norm;
  result.impulse = q.cwiseProduct(scale);
  return result;
}

}  // namespace softfinger::plugin
