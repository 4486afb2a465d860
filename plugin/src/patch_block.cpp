#include "softfinger/plugin/patch_block.hpp"

#include <Eigen/LU>
#include <cmath>

#include "softfinger/plugin/ellipsoid_projection.hpp"
#include "softfinger/plugin/surface_projection.hpp"

namespace softfinger::plugin {

Eigen::Matrix<double, 3, 6> patch_jacobian(const PatchFrame& f, const Eigen::Vector3d& arm) {
  Eigen::Matrix<double, 3, 6> J;
  J.block<1, 3>(0, 0) = f.tangent1.transpose();
  J.block<1, 3>(0, 3) = arm.cross(f.tangent1).transpose();
  J.block<1, 3>(1, 0) = f.tangent2.transpose();
  J.block<1, 3>(1, 3) = arm.cross(f.tangent2).transpose();
  J.block<1, 3>(2, 0).setZero();
  J.block<1, 3>(2, 3) = f.normal.transpose();
  return J;
}


namespace {

// The linear (3 x 3) and angular (3 x 3) halves of the patch Jacobian (patch_jacobian).
struct JacobianHalves {
  Eigen::Matrix3d linear, angular;
};
JacobianHalves jacobian_halves(const PatchFrame& f, const Eigen::Vector3d& arm) {
  JacobianHalves h;
  h.linear.row(0) = f.tangent1.transpose();
  h.linear.row(1) = f.tangent2.transpose();
  h.linear.row(2).setZero();
  h.angular.row(0) = arm.cross(f.tangent1).transpose();
  h.angular.row(1) = arm.cross(f.tangent2).transpose();
  h.angular.row(2) = f.normal.transpose();
  return h;
}

}  // namespace

// J_i W J_j^T with W = diag(inverse mass) (+) inverse inertia, by its two 3x3 halves: the 6x6
// product would multiply W's zero blocks too.
Eigen::Matrix3d patch_coupling_mass(const PatchFrame& frame_i, const Eigen::Vector3d& arm_i,
                                    const PatchFrame& frame_j, const Eigen::Vector3d& arm_j,
                                    const BodyAtPatch& body) {
  const JacobianHalves i = jacobian_halves(frame_i, arm_i), j = jacobian_halves(frame_j, arm_j);
  const Eigen::Matrix3d linear = i.linear * body.inverse_mass.asDiagonal() * j.linear.transpose();
  const Eigen::Matrix3d angular = i.angular * body.inverse_inertia * j.angular.transpose();
  return linear + angular;
}

Eigen::Matrix3d patch_effective_mass(const PatchFrame& f, const BodyAtPatch& object,
                                     const BodyAtPatch& fingertip) {
  const Eigen::Matrix3d K = patch_coupling_mass(f, object.arm, f, object.arm, object) +
                            patch_coupling_mass(f, fingertip.arm, f, fingertip.arm, fingertip);
  return 0.5 * (K + K.transpose());
}

void PatchBlock::prepare(const Eigen::Matrix3d& K) {
  const double largest = K.diagonal().maxCoeff();
  active = largest > 0.0 && std::isfinite(largest);
  if (!active) {
    effective_mass = K;
    inverse_effective_mass.setZero();
    return;
  }
  Eigen::Matrix3d regularised = K;
  regularised.diagonal().array() += 1e-9 * largest;
  effective_mass = regularised;  // the projection metric must be positive definite too
  inverse_effective_mass = regularised.inverse();
}

double PatchBlock::Limit::level(const Eigen::Vector3d& p) const {
  if (surface != nullptr) return integrated_surface_level(*surface, log_beta, p, force, moment);
  return std::sqrt(limit_ellipsoid_level(p, force, moment));
}

bool PatchBlock::Limit::inside(const Eigen::Vector3d& p) const {
  if (surface != nullptr) return integrated_surface_level(*surface, log_beta, p, force, moment) <= 1.0;
  return limit_ellipsoid_level(p, force, moment) <= 1.0;
}

Eigen::Vector3d PatchBlock::warm_start(const Eigen::Vector3d& previous, const Limit& limit) {
  impulse.setZero();
  clamped = false;
  if (!active || !(limit.force > 0.0) || !(limit.moment > 0.0)) return impulse;
  // Radial clamp, not the K-metric projection: there is no twist to be normal to yet.
  const double level = limit.level(previous);
  impulse = level > 1.0 ? Eigen::Vector3d(previous / level) : previous;
  return impulse;
}

Eigen::Vector3d PatchBlock::solve(const Eigen::Vector3d& twist, const Limit& limit) {
  if (!active) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d trial = impulse - inverse_effective_mass * twist;
  Eigen::Vector3d projected;
  if (limit.surface != nullptr) {
    // The projection makes the stick test itself (one level of the radial table).
    const SurfaceProjection p = project_onto_integrated_surface(*limit.surface, limit.log_beta, effective_mass, trial,
                                                                limit.force, limit.moment, sliding_twist);
    projected = p.impulse;
    clamped = p.clamped;
    if (p.twist.squaredNorm() > 0.0) sliding_twist = p.twist;
  } else if (limit.force > 0.0 && limit.moment > 0.0 && limit.inside(trial)) {  // stick: the common case
    projected = trial;
    clamped = false;
  } else {
    const EllipsoidProjection p = project_onto_limit_ellipsoid(effective_mass, trial, limit.force, limit.moment);
    projected = p.impulse;
    clamped = p.clamped;
  }
  const Eigen::Vector3d delta = projected - impulse;
  impulse = projected;
  return delta;
}

}  // namespace softfinger::plugin
