// The projection onto the integrated limit surface against a brute-force minimiser over the same
// table's surface points, and its KKT condition (sliding along the surface normal).
#include "softfinger/plugin/surface_projection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <random>

#include "random_draws.hpp"

namespace softfinger::plugin {
namespace {

using models::FingertipShape;
using models::IntegratedLimitSurface;

Eigen::Matrix3d random_metric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i) A(i) = u(rng);
  return A * A.transpose() + 0.05 * Eigen::Matrix3d::Identity();
}

// min over many twists u of (P(u) - z)^T K' (P(u) - z): the same surface, searched exhaustively.
double brute_force(const IntegratedLimitSurface& s, double lb, const Eigen::Matrix3d& Ks, const Eigen::Vector3d& z) {
  double best = INFINITY;
  Eigen::Vector3d best_u(0, 0, 1);
  const int n = 60;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double el = -0.5 * M_PI + M_PI * i / n, az = M_PI * j / n;
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d d = s.point(u, lb) - z;
      if (d.dot(Ks * d) < best) {
        best = d.dot(Ks * d);
        best_u = u;
      }
    }
  // Refine around the best direction by shrinking random searches.
  double radius = M_PI / n;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int round = 0; round < 40; ++round, radius *= 0.8)
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d u = (best_u + radius * testing::draw_vector3(g, rng)).normalized();
      const Eigen::Vector3d d = s.point(u, lb) - z;
      if (d.dot(Ks * d) < best) {
        best = d.dot(Ks * d);
        best_u = u;
      }
    }
  return best;
}

TEST(SurfaceProjection, InsideSticksOutsideReachesTheNearestPointInTheMetric) {
  constexpr int kCases = 200;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), lb(std::log(0.05), std::log(50.0));
  for (const FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const IntegratedLimitSurface& s = IntegratedLimitSurface::shared(shape, 2.0);
    int steps = 0, radial_steps = 0, fallbacks = 0;
    double worst_excess = 0.0;
    for (int n = 0; n < kCases; ++n) {
      const double log_beta = lb(rng);
      const double F = 0.3, M = 0.004;
      const Eigen::Matrix3d K = random_metric(rng);
      const Eigen::Vector3d direction = testing::draw_vector3(u, rng).normalized();
      // Inside: returned unchanged.
      const Eigen::Vector3d inside_q = 0.97 * s.radius(direction, log_beta) * direction;
      const Eigen::Vector3d inside = inside_q.cwiseProduct(Eigen::Vector3d(F, F, M));
      const SurfaceProjection stick = project_onto_integrated_surface(s, log_beta, K, inside, F, M);
      EXPECT_FALSE(stick.clamped);
      EXPECT_EQ(stick.impulse, inside);
      // Outside: the metric's nearest point of the surface.
      const Eigen::Vector3d z = (1.2 + 2.0 * std::abs(u(rng))) * s.radius(direction, log_beta) * direction;
      const Eigen::Vector3d t = z.cwiseProduct(Eigen::Vector3d(F, F, M));
      const SurfaceProjection r = project_onto_integrated_surface(s, log_beta, K, t, F, M);
      ASSERT_TRUE(r.clamped);
      steps = std::max(steps, r.newton_steps);
      const Eigen::Vector3d scale(F, F, M);
      const Eigen::Matrix3d Ks = scale.asDiagonal() * K * scale.asDiagonal();
      const Eigen::Vector3d q = r.impulse.cwiseQuotient(scale);
      const double found = (q - z).dot(Ks * (q - z));
      const double best = brute_force(s, log_beta, Ks, z);
      // The table's P is not exactly the gradient of a convex support function, so its KKT point
      // and the nearest of its points differ: for the disc by up to 1.5e-5 of the distance^2
      // (measured over these 200 cases). For long rectangles (beta above about 10) the point table
      // does not resolve the nearly flat face the surface has where the centre of rotation leaves
      // the patch (P off the integrated wrench by up to 6.5 % there, docs/model.md section 10): the
      // KKT point Newton converges to is up to 3.8 % (measured) farther in the metric than the
      // nearest of the table's points.
      worst_excess = std::max(worst_excess, found / best - 1.0);
      EXPECT_LE(found, best * (1.0 + (shape == FingertipShape::hemicylinder ? 6e-2 : 5e-5)))
          << to_string(shape) << " case " << n;
      EXPECT_NEAR(s.level(q, log_beta), 1.0, 4e-3);  // on the surface (the two tables agree)
      // KKT: the twist left, -K'(q - z), has the same direction as the twist whose point q is
      // (point table: measured to 1.6e-8, Newton's tolerance on R being 1e-8 of |v|), or is the
      // normal of the surface through q (radial fallback: measured 0.067 rad, in the one case of
      // the 400 that falls back, at the edge of a cubic cell, where the interpolated normal turns).
      const Eigen::Vector3d v = Ks * (z - q);
      if (r.radial_fallback) {
        ++fallbacks;
        EXPECT_NEAR(s.level(q, log_beta), 1.0, 1e-12) << to_string(shape) << " case " << n;
        Eigen::Vector3d normal;
        s.level(q, log_beta, &normal);
        const double angle = std::acos(std::clamp(normal.normalized().dot(v.normalized()), -1.0, 1.0));
        EXPECT_LT(angle, 0.1) << to_string(shape) << " case " << n;
        radial_steps = std::max(radial_steps, r.radial_steps);
      } else {
        EXPECT_LT((s.point(v, log_beta) - q).norm(), 5e-8 * q.norm()) << to_string(shape) << " case " << n;
      }
    }
    RecordProperty(std::string(to_string(shape)) + "_newton_steps", steps);
    RecordProperty(std::string(to_string(shape)) + "_radial_fallbacks", fallbacks);
    RecordProperty(std::string(to_string(shape)) + "_excess", std::to_string(worst_excess));
    EXPECT_LE(steps, 20) << to_string(shape);         // measured 12 (rectangle), 9 (disc)
    EXPECT_LE(radial_steps, 60) << to_string(shape);  // measured 40 (the one fallback, a rectangle)
    if (shape == FingertipShape::hemicylinder) {
      EXPECT_GE(fallbacks, 1);  // the fallback is exercised
    }
  }
}

// A trial just outside the surface (the common case when a grasp reaches its limit: the load has
// grown by a fraction of a percent in one step) in the metrics of real patches, whose spin entry
// is hundreds of times the force entries and coupled to them: the projection lands next to the
// trial, at the metric's nearest point. (The first recorded failure, from a hemisphere holding an
// offset bar: a trial 1.0001 outside near the pure-moment pole was projected onto the pure-force
// equator, and the grasp let go at 0.992 of its capacity.)
TEST(SurfaceProjection, TrialJustOutsideLandsNextToIt) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), lb(std::log(0.05), std::log(50.0)),
      log_excess(std::log(1e-4), std::log(0.05)), log_spin(std::log(10.0), std::log(1000.0));
  for (const FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const IntegratedLimitSurface& s = IntegratedLimitSurface::shared(shape, 2.0);
    double worst_excess = 0.0, worst_move = 0.0, worst_kkt = 0.0, worst_fallback_angle = 0.0;
    int fallbacks = 0;
    for (int n = 0; n < 200; ++n) {
      const double log_beta = lb(rng);
      // A patch at about 8.6 N, lambda a = 2.3 mm (mu N dt and lambda a mu N dt at dt = 1 ms).
      const double F = 0.0086, M = 2.0e-5;
      Eigen::Matrix3d K = 5.0 * Eigen::Matrix3d::Identity() + random_metric(rng);
      K(2, 2) = std::exp(log_spin(rng));
      K(1, 2) = K(2, 1) = 0.5 * u(rng) * std::sqrt(K(1, 1) * K(2, 2));
      const Eigen::Vector3d direction = testing::draw_vector3(u, rng).normalized();
      const double excess = std::exp(log_excess(rng));
      const Eigen::Vector3d z = (1.0 + excess) * s.radius(direction, log_beta) * direction;
      const Eigen::Vector3d scale(F, F, M);
      const SurfaceProjection r = project_onto_integrated_surface(s, log_beta, K, z.cwiseProduct(scale), F, M);
      ASSERT_TRUE(r.clamped);
      const Eigen::Matrix3d Ks = scale.asDiagonal() * K * scale.asDiagonal();
      const Eigen::Vector3d q = r.impulse.cwiseQuotient(scale);
      const double found = (q - z).dot(Ks * (q - z));
      const double best = brute_force(s, log_beta, Ks, z);
      worst_excess = std::max(worst_excess, found / best - 1.0);
      worst_move = std::max(worst_move, (q - z).norm() / (excess * z.norm()));
      // Measured up to 3.0e-3 (the two tables' small disagreement, as above); the brute force often
      // finds a worse point than the projection here, its grid being coarse against the distance.
      EXPECT_LE(found, best * (1.0 + 1e-2)) << to_string(shape) << " case " << n << " excess " << excess;
      // Measured up to 44 times the radial excess (the metric's nearest point lies along the
      // surface when K' is anisotropic); the far side of the surface would be 1 / excess.
      EXPECT_LE((q - z).norm(), 100.0 * excess * z.norm()) << to_string(shape) << " case " << n;
      // KKT, as above: to 3.0e-5 (measured; Newton stops on the tables' interpolation at that
      // level, a millionth of the limit), or normal to the radial surface in a fallback (one
      // rectangle of the 200 falls back, normal to 1e-6 rad).
      const Eigen::Vector3d v = Ks * (z - q);
      if (r.radial_fallback) {
        ++fallbacks;
        Eigen::Vector3d normal;
        s.level(q, log_beta, &normal);
        const double angle = std::acos(std::clamp(normal.normalized().dot(v.normalized()), -1.0, 1.0));
        worst_fallback_angle = std::max(worst_fallback_angle, angle);
        EXPECT_LT(angle, 0.1) << to_string(shape) << " case " << n;
      } else {
        worst_kkt = std::max(worst_kkt, (s.point(v, log_beta) - q).norm() / q.norm());
        EXPECT_LT((s.point(v, log_beta) - q).norm(), 1e-4 * q.norm()) << to_string(shape) << " case " << n;
      }
    }
    RecordProperty(std::string(to_string(shape)) + "_excess", std::to_string(worst_excess));
    RecordProperty(std::string(to_string(shape)) + "_move_over_radial_excess", std::to_string(worst_move));
    RecordProperty(std::string(to_string(shape)) + "_kkt", std::to_string(worst_kkt));
    RecordProperty(std::string(to_string(shape)) + "_radial_fallbacks", fallbacks);
    RecordProperty(std::string(to_string(shape)) + "_fallback_angle", std::to_string(worst_fallback_angle));
  }
}

// Where the point table's surface lies outside the radial table's (the rectangle's two tables differ
// by up to about 1e-3 in level), a trial between the two has no KKT point on the point table's
// surface: it is outside for the stick test but inside every sliding point. The projection then
// takes the radial point, next to the trial, instead of wherever Newton drifted (in the pinch, a
// box along the hemicylinder's axis with strong torsion at 20 N was kicked 90 degrees off).
TEST(SurfaceProjection, TrialBetweenTheTwoTablesStaysNextToIt) {
  const IntegratedLimitSurface& s = IntegratedLimitSurface::shared(FingertipShape::hemicylinder, 2.0);
  std::mt19937 rng(5);
  const double F = 0.0086, M = 2.0e-5;
  int cases = 0;
  for (double log_beta : {std::log(1.0), std::log(3.2), std::log(14.5)}) {
    for (int e = 0; e <= 90; e += 3)
      for (int a = 0; a <= 90; a += 3) {
        const double el = e * M_PI / 180, az = a * M_PI / 180;
        const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const Eigen::Vector3d P = s.point(u, log_beta);
        const double outside = s.level(P, log_beta) - 1.0;
        if (outside < 4e-4) continue;
        // Halfway between the two surfaces along P's ray.
        const Eigen::Vector3d z = P * (1.0 - 0.5 * outside / (1.0 + outside));
        ASSERT_GT(s.level(z, log_beta), 1.0);
        Eigen::Matrix3d K = 5.0 * Eigen::Matrix3d::Identity() + random_metric(rng);
        K(2, 2) = 600.0;
        const Eigen::Vector3d scale(F, F, M);
        const SurfaceProjection r = project_onto_integrated_surface(s, log_beta, K, z.cwiseProduct(scale), F, M);
        const Eigen::Vector3d q = r.impulse.cwiseQuotient(scale);
        EXPECT_LT((q - z).norm(), 2.0 * outside * z.norm()) << "beta " << std::exp(log_beta) << " elevation " << e
                                                            << " azimuth " << a;
        EXPECT_LE(s.level(q, log_beta), 1.0 + outside + 1e-9);  // on one of the two surfaces
        ++cases;
      }
  }
  RecordProperty("cases", cases);
  EXPECT_GT(cases, 5);  // the tables do differ this way somewhere
}

TEST(SurfaceProjection, NoFrictionGivesNoImpulse) {
  const IntegratedLimitSurface& s = IntegratedLimitSurface::shared(FingertipShape::hemisphere, 2.0);
  const SurfaceProjection r =
      project_onto_integrated_surface(s, 0.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3), 0.0, 0.0);
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.impulse, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace softfinger::plugin
