// The ellipsoid projection against an independent brute-force minimiser.
#include "softfinger/plugin/ellipsoid_projection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <numbers>
#include <random>

#include "random_draws.hpp"

namespace softfinger::plugin {
namespace {

double objective(const Eigen::Matrix3d& K, const Eigen::Vector3d& p, const Eigen::Vector3d& t) {
  return (p - t).dot(K * (p - t));
}

Eigen::Vector3d on_surface(double F, double M, double polar, double azimuth) {
  return {F * std::sin(polar) * std::cos(azimuth), F * std::sin(polar) * std::sin(azimuth),
          M * std::cos(polar)};
}

// Independent minimiser: grid over the boundary, then a shrinking pattern search in the
// (polar, azimuth) chart. Knows nothing of Newton or of the scaling used by the projection.
Eigen::Vector3d brute_force(const Eigen::Matrix3d& K, const Eigen::Vector3d& t, double F, double M) {
  double best_polar = 0, best_azimuth = 0, best = INFINITY;
  const int n = 200;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double polar = std::numbers::pi * i / n, azimuth = std::numbers::pi * j / n;
      const double value = objective(K, on_surface(F, M, polar, azimuth), t);
      if (value < best) best = value, best_polar = polar, best_azimuth = azimuth;
    }
  double step = std::numbers::pi / n;
  while (step > 1e-13) {
    bool improved = false;
    for (int dp = -1; dp <= 1; ++dp)
      for (int da = -1; da <= 1; ++da) {
        const double polar = best_polar + dp * step, azimuth = best_azimuth + da * step;
        const double value = objective(K, on_surface(F, M, polar, azimuth), t);
        if (value < best) best = value, best_polar = polar, best_azimuth = azimuth, improved = true;
      }
    if (!improved) step *= 0.5;
  }
  return on_surface(F, M, best_polar, best_azimuth);
}

Eigen::Matrix3d random_spd(std::mt19937& rng, double condition) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d A;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) A(r, c) = u(rng);
  const Eigen::Matrix3d Q = A.householderQr().householderQ();
  const Eigen::Vector3d eig(1.0, std::sqrt(condition), condition);
  return Q * eig.asDiagonal() * Q.transpose();
}

TEST(EllipsoidProjection, StickInsideIsUnchanged) {
  const Eigen::Matrix3d K = Eigen::Vector3d(3.0, 2.0, 50.0).asDiagonal();
  const Eigen::Vector3d t(0.3, -0.2, 0.01);
  const auto r = project_onto_limit_ellipsoid(K, t, 1.0, 0.05);
  EXPECT_FALSE(r.clamped);
  EXPECT_EQ(r.impulse, t);  // exactly: nothing is computed for a sticking patch
}

TEST(EllipsoidProjection, NoNormalForceGivesNoFriction) {
  const Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  const auto r = project_onto_limit_ellipsoid(K, Eigen::Vector3d(1, 2, 3), 0.0, 0.0);
  EXPECT_TRUE(r.impulse.isZero(0.0));
}

TEST(EllipsoidProjection, SlidePureForceIsRadialForIsotropicMass) {
  // K = identity on the tangent plane and decoupled spin: the projection of a pure tangential
  // trial is radial, onto (F, 0, 0) times its direction.
  const Eigen::Matrix3d K = Eigen::Vector3d(2.0, 2.0, 7.0).asDiagonal();
  const auto r = project_onto_limit_ellipsoid(K, Eigen::Vector3d(3.0, 4.0, 0.0), 1.0, 0.1);
  EXPECT_TRUE(r.clamped);
  EXPECT_NEAR(r.impulse.x(), 0.6, 1e-12);  // 1e-12: Newton stops at |q| - 1 <= 1e-12
  EXPECT_NEAR(r.impulse.y(), 0.8, 1e-12);
  EXPECT_NEAR(r.impulse.z(), 0.0, 1e-12);
}

TEST(EllipsoidProjection, SlidePureTorsionIsClampedToMomentLimit) {
  const Eigen::Matrix3d K = Eigen::Vector3d(2.0, 2.0, 7.0).asDiagonal();
  const auto r = project_onto_limit_ellipsoid(K, Eigen::Vector3d(0.0, 0.0, -0.5), 1.0, 0.1);
  EXPECT_NEAR(r.impulse.z(), -0.1, 1e-12);
  EXPECT_NEAR(r.impulse.head<2>().norm(), 0.0, 1e-12);
}

// Combined loads with random coupled K (condition numbers up to 1e4) and ellipse aspect ratios
// from 1e-3 to 1e1 (pitch a lambda from sub-millimetre to ten times the force scale).
TEST(EllipsoidProjection, SlideCombinedMatchesBruteForce) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_gap = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const double condition = std::pow(10.0, 4.0 * (trial % 5) / 4.0);
    const Eigen::Matrix3d K = random_spd(rng, condition);
    const double F = 1.0, M = std::pow(10.0, -3.0 + 4.0 * (trial % 7) / 6.0);
    Eigen::Vector3d t = testing::draw_vector3(u, rng);
    t.z() *= M;
    t *= 1.5 / std::sqrt(limit_ellipsoid_level(t, F, M));  // 1.5 times outside
    const auto ours = project_onto_limit_ellipsoid(K, t, F, M);
    const Eigen::Vector3d brute = brute_force(K, t, F, M);
    ASSERT_TRUE(ours.clamped);
    EXPECT_NEAR(limit_ellipsoid_level(ours.impulse, F, M), 1.0, 1e-12);
    // The minimum is unique (strictly convex objective on a convex set), so ours may not be
    // worse than the brute-force point; 1e-10 relative covers the brute force's own rounding.
    const double fo = objective(K, ours.impulse, t), fb = objective(K, brute, t);
    EXPECT_LE(fo, fb * (1.0 + 1e-10)) << "trial " << trial;
    // And the points agree: 1e-6 of the ellipsoid's size, the pattern search resolves ~1e-7
    // where the objective is flat (high condition numbers).
    const Eigen::Vector3d gap = (ours.impulse - brute).cwiseQuotient(Eigen::Vector3d(F, F, M));
    worst_gap = std::max(worst_gap, gap.norm());
    EXPECT_LT(gap.norm(), 1e-6) << "trial " << trial << " condition " << condition << " M " << M;
    EXPECT_LT(ours.newton_steps, 60);
  }
  std::printf("worst normalised gap to brute force: %.3g\n", worst_gap);
}

// Maximum dissipation: the twist left after the projection, K (p* - t), points along the outward
// normal of the ellipsoid at p* (docs/model.md section 6).
TEST(EllipsoidProjection, RemainingTwistIsNormalToTheEllipsoid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d K = random_spd(rng, 100.0);
    const double F = 2.0, M = 0.03;
    Eigen::Vector3d t = testing::draw_vector3(u, rng);
    t.z() *= M;
    t *= 3.0 / std::sqrt(limit_ellipsoid_level(t, F, M));
    const Eigen::Vector3d p = project_onto_limit_ellipsoid(K, t, F, M).impulse;
    const Eigen::Vector3d twist = K * (p - t);  // the object keeps this relative twist
    const Eigen::Vector3d gradient(p.x() / (F * F), p.y() / (F * F), p.z() / (M * M));
    const double cosine = -twist.dot(gradient) / (twist.norm() * gradient.norm());
    EXPECT_GT(cosine, 1.0 - 1e-10);  // anti-parallel: the twist opposes the friction impulse
  }
}

}  // namespace
}  // namespace softfinger::plugin
