// The 3x3 patch block on its own: Jacobian, effective mass, and one solve in each regime.
#include "softfinger/plugin/patch_block.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "softfinger/plugin/ellipsoid_projection.hpp"

namespace softfinger::plugin {
namespace {

// A free 1 kg cube-like body (inertia 0.01 kg m^2) under the patch, centre of mass 5 cm below the
// patch centre, against a static fingertip.
BodyAtPatch free_body() {
  BodyAtPatch b;
  b.inverse_mass = Eigen::Vector3d::Constant(1.0);
  b.inverse_inertia = Eigen::Matrix3d::Identity() * 100.0;
  b.arm = Eigen::Vector3d(0, 0, 0.05);
  return b;
}

// Twist of the body at the patch for body velocity (v, w): the Jacobian applied.
Eigen::Vector3d twist_of(const PatchFrame& f, const BodyAtPatch& b, const Eigen::Vector3d& v,
                         const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 6, 1> V;
  V << v, w;
  return patch_jacobian(f, b.arm) * V;
}

TEST(PatchBlock, JacobianGivesVelocityAtTheCentre) {
  const PatchFrame f;  // normal z, tangents x, y
  const BodyAtPatch b = free_body();
  // Spinning about x at 2 rad/s moves the patch centre (5 cm above the centre of mass) along -y.
  const Eigen::Vector3d t = twist_of(f, b, Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 0, 0));
  EXPECT_NEAR(t.y(), -0.1, 1e-15);
  EXPECT_NEAR(t.x(), 0.0, 1e-15);
  const Eigen::Vector3d spin = twist_of(f, b, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 3));
  EXPECT_NEAR(spin.z(), 3.0, 1e-15);
}

TEST(PatchBlock, EffectiveMassOfStaticPairIsInactive) {
  PatchBlock block;
  block.prepare(patch_effective_mass(PatchFrame{}, BodyAtPatch{}, BodyAtPatch{}));
  EXPECT_FALSE(block.active);
  EXPECT_TRUE(block.solve(Eigen::Vector3d(1, 1, 1), 1.0, 1.0).isZero(0.0));
}

TEST(PatchBlock, StickStopsTheTwistInOneSolve) {
  const PatchFrame f;
  const BodyAtPatch b = free_body();
  PatchBlock block;
  const Eigen::Matrix3d K = patch_effective_mass(f, b, BodyAtPatch{});
  block.prepare(K);
  const Eigen::Vector3d twist(0.01, -0.02, 0.1);
  const Eigen::Vector3d dp = block.solve(twist, 10.0, 1.0);  // generous limits
  EXPECT_FALSE(block.clamped);
  // The twist after the impulse, twist + K dp, is zero but for the 1e-9 regularisation of K,
  // amplified at most by K's condition number.
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(K).eigenvalues();
  EXPECT_LT((twist + K * dp).norm(), 1e-9 * eig.maxCoeff() / eig.minCoeff() * twist.norm());
}

TEST(PatchBlock, SlideSaturatesOnTheEllipsoid) {
  const PatchFrame f;
  const BodyAtPatch b = free_body();
  PatchBlock block;
  block.prepare(patch_effective_mass(f, b, BodyAtPatch{}));
  block.solve(Eigen::Vector3d(1.0, 0.5, 5.0), 0.01, 0.001);
  EXPECT_TRUE(block.clamped);
  EXPECT_NEAR(limit_ellipsoid_level(block.impulse, 0.01, 0.001), 1.0, 1e-12);
}

TEST(PatchBlock, WarmStartIsClampedToTheCurrentLimits) {
  PatchBlock block;
  block.prepare(Eigen::Matrix3d::Identity());
  const Eigen::Vector3d p = block.warm_start(Eigen::Vector3d(2.0, 0.0, 0.0), 1.0, 1.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-15);  // the normal force dropped: the old impulse is cut back
  EXPECT_EQ(block.impulse, p);
}

}  // namespace
}  // namespace softfinger::plugin
