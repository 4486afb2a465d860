// The tabulated integrated limit surface against the integration it is built from
// (limit_surface.hpp): radial error, where it meets the ellipse, convexity and normals.
//
// The oracle is LimitSurface::wrench at sliding twists the table was not built at (random
// twists and betas between the nodes): each is a point of the true surface, at distance |W| from
// the origin along W, with outward normal along the twist.
#include "softfinger/models/integrated_limit_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "softfinger/models/limit_surface.hpp"
#include "random_draws.hpp"

namespace softfinger::models {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Measured {
  double radial = 0.0;  // largest |r_table / r_true - 1|
  double normal_deg = 0.0;
  double point = 0.0;  // largest |P_table(u) - P(u)| / |P(u)|, the point table's error
};

// Random twists, a quarter nearly pure translations and a quarter nearly pure spins (where the
// surfaces of long and short patches bend most), at betas log-uniform over [0.05, 50].
Measured measure(FingertipShape shape, double k, int samples) {
  const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(shape, k);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> component(-1.0, 1.0), log_beta(std::log(0.05), std::log(50.0));
  Measured m;
  for (int n = 0; n < samples; ++n) {
    const double lb = shape == FingertipShape::hemicylinder ? log_beta(rng) : 0.0;
    const LimitSurface truth = LimitSurface::for_shape(shape, k, std::exp(lb));
    const double lambda = truth.pitch();
    Eigen::Vector3d u = testing::draw_vector3(component, rng);
    if (n % 4 == 0) u.z() *= 0.05;
    if (n % 4 == 1) u.head<2>() *= 0.05;
    const Wrench w = truth.wrench(Twist{u.x(), u.y(), u.z() / lambda});
    const Eigen::Vector3d q(w.fx, w.fy, w.mz / lambda);
    m.radial = std::max(m.radial, std::abs(table.radius(q, lb) / q.norm() - 1.0));
    m.point = std::max(m.point, (table.point(u, lb) - q).norm() / q.norm());
    Eigen::Vector3d normal;
    table.level(q, lb, &normal);
    const double cosine = std::clamp(normal.normalized().dot(u.normalized()), -1.0, 1.0);
    m.normal_deg = std::max(m.normal_deg, std::acos(cosine) * 180.0 / std::numbers::pi);
  }
  return m;
}

// Every direction of (f_x, f_y, m_z): the boundary point along random wrench directions, found by
// integration alone (LimitSurface::boundary_along), against the table's radius there. The
// requirement is 0.5 %; measured (default grid, 1000 directions each): up to 0.23 % for the
// rectangle (k = 1, 2, inf) and 0.011 % for the disc. The bound sits just above the measurement.
TEST(IntegratedLimitSurface, RadialErrorInEveryDirection) {
  for (const FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (const double k : {1.0, 2.0, kInf}) {
      const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(shape, k);
      std::mt19937 rng(21);
      std::uniform_real_distribution<double> component(-1.0, 1.0), log_beta(std::log(0.05), std::log(50.0));
      double worst = 0.0;
      for (int n = 0; n < 1000; ++n) {
        const double lb = shape == FingertipShape::hemicylinder ? log_beta(rng) : 0.0;
        const LimitSurface truth = LimitSurface::for_shape(shape, k, std::exp(lb));
        const double lambda = truth.pitch();
        const Eigen::Vector3d q = testing::draw_vector3(component, rng).normalized();
        const Wrench w = truth.boundary_along(Wrench{q.x(), q.y(), q.z() * lambda});
        const double r_true = Eigen::Vector3d(w.fx, w.fy, w.mz / lambda).norm();
        worst = std::max(worst, std::abs(table.radius(q, lb) / r_true - 1.0));
      }
      RecordProperty(std::string(to_string(shape)) + "_k" + std::to_string(k) + "_every_direction_pct",
                     std::to_string(100 * worst));
      EXPECT_LE(worst, shape == FingertipShape::hemicylinder ? 0.003 : 0.00015) << to_string(shape) << " k " << k;
    }
  }
}

// The same at the boundary points of random sliding twists (weighted where the surface bends).
// Measured (500 twists each): up to 0.19 % (rectangle), 0.010 % (disc).
TEST(IntegratedLimitSurface, RadialErrorAgainstIntegration) {
  for (const FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (const double k : {1.0, 2.0, kInf}) {
      const Measured m = measure(shape, k, 500);
      RecordProperty(std::string(to_string(shape)) + "_k" + std::to_string(k) + "_radial_pct", std::to_string(100 * m.radial));
      EXPECT_LE(m.radial, shape == FingertipShape::hemicylinder ? 0.0025 : 0.00015) << to_string(shape) << " k " << k;
    }
  }
}

// The table's normals (the gradient of its gauge) against the twists: measured up to 9.5 degrees
// for the rectangle (where the surface of a long patch bends sharply, near translation across its
// axis) and 0.08 for the disc, 2000 twists each. The solver's sliding direction comes from the
// point table instead (surface_projection.hpp); these are the normals of the stick test's surface.
TEST(IntegratedLimitSurface, NormalsAlongTheSlidingTwist) {
  const Measured rectangle = measure(FingertipShape::hemicylinder, 2.0, 2000);
  const Measured disc = measure(FingertipShape::hemisphere, 2.0, 2000);
  RecordProperty("rectangle_normal_deg", std::to_string(rectangle.normal_deg));
  RecordProperty("disc_normal_deg", std::to_string(disc.normal_deg));
  EXPECT_LE(rectangle.normal_deg, 12.0);
  EXPECT_LE(disc.normal_deg, 0.1);
}

// The point table (the sliding solve's P(u)) against integration at the same twists. Where the
// centre of rotation crosses the patch's boundary (for a rectangle translating across its axis, at
// elevation atan(lambda / beta); for the disc at atan(lambda)) P sweeps a large arc of the surface
// for a few degrees of twist, sharply so for long rectangles, whose surface is nearly flat there,
// and the 17 twist elevations per quadrant do not resolve it (docs/model.md section 10). Measured,
// 2000 twists: up to 3.4 % (rectangle, k = 2; a scan along that face at beta = 25 finds 6.5 %),
// 0.43 % (disc). A regression bound, not a requirement met; the stick test and the onset take the
// radial table, and the projection falls back to it where Newton finds no KKT point.
TEST(IntegratedLimitSurface, PointTableAgainstIntegration) {
  const Measured rectangle = measure(FingertipShape::hemicylinder, 2.0, 2000);
  const Measured disc = measure(FingertipShape::hemisphere, 2.0, 2000);
  RecordProperty("rectangle_point_pct", std::to_string(100 * rectangle.point));
  RecordProperty("disc_point_pct", std::to_string(100 * disc.point));
  EXPECT_LE(rectangle.point, 0.06);
  EXPECT_LE(disc.point, 1e-2);
}

// In these coordinates the paper's ellipse is the unit sphere, and the integrated surface meets
// it at pure spin (lambda is its moment) and at pure translation (mu N) in every direction.
TEST(IntegratedLimitSurface, MeetsTheEllipseAtPureSpinAndPureTranslation) {
  const IntegratedLimitSurface& rectangle = IntegratedLimitSurface::shared(FingertipShape::hemicylinder, 2.0);
  for (const double beta : {0.05, 0.3, 1.0, 7.2, 50.0}) {
    const double lb = std::log(beta);
    EXPECT_NEAR(rectangle.radius({0, 0, 1}, lb), 1.0, 1e-6) << beta;
    EXPECT_NEAR(rectangle.radius({1, 0, 0}, lb), 1.0, 1e-6) << beta;
    EXPECT_NEAR(rectangle.radius({0, -1, 0}, lb), 1.0, 1e-6) << beta;
  }
  const IntegratedLimitSurface& disc = IntegratedLimitSurface::shared(FingertipShape::hemisphere, 2.0);
  EXPECT_NEAR(disc.radius({0, 0, -1}, 0.0), 1.0, 1e-6);
  EXPECT_NEAR(disc.radius({1, 0, 0}, 0.0), 1.0, 1e-6);
  // Between the tangent planes' azimuths (64 over a quadrant) they meet outside the surface: on
  // the unit circle of translations by at most 1 / cos(h / 2) - 1; the interpolation between the
  // table's nodes adds its own 1e-5.
  const double envelope = 1.0 / std::cos(0.5 * (0.5 * std::numbers::pi / 64.0)) - 1.0;
  for (const double azimuth : {0.2, 0.6, 0.93, 1.3}) {
    const double r = disc.radius({std::cos(azimuth), std::sin(azimuth), 0.0}, 0.0);
    EXPECT_GE(r, 1.0 - 1e-5) << azimuth;
    EXPECT_LE(r, 1.0 + envelope + 1e-5) << azimuth;
  }
}

// The ellipse against the integrated surface at the default fingertip's beta (7.2 at 4 N): the
// moment the ellipse allows over the one the pressure distribution allows, at f_t = 0.9 mu N.
// Computed here by integration alone (the COR along an axis found by bisection); the values are
// the ones docs/model.md section 10 tabulates.
TEST(IntegratedLimitSurface, EllipseOverestimatesTwistAcrossTheAxisAtHighForce) {
  const LimitSurface truth = LimitSurface::rectangle(2.0, 7.2);
  const double lambda = truth.pitch();
  const auto integrated_moment = [&](CorAxis axis, double ft) {
    double low = 1e-9, high = 1e9;  // ft grows with the COR distance d
    for (int i = 0; i < 200; ++i) {
      const double d = std::sqrt(low * high);
      (truth.point(axis, d).ft > ft ? high : low) = d;
    }
    return truth.point(axis, std::sqrt(low * high)).mz;
  };
  const double ellipse = lambda * std::sqrt(1.0 - 0.81);
  EXPECT_NEAR(ellipse / integrated_moment(CorAxis::x, 0.9), 2.179, 0.001);  // force across the axis
  EXPECT_NEAR(ellipse / integrated_moment(CorAxis::y, 0.9), 0.898, 0.001);  // force along it
  // The table at the same two points (radially, as it is specified).
  const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(FingertipShape::hemicylinder, 2.0);
  const Eigen::Vector3d across(0.0, 0.9, integrated_moment(CorAxis::x, 0.9) / lambda);
  const Eigen::Vector3d along(0.9, 0.0, integrated_moment(CorAxis::y, 0.9) / lambda);
  EXPECT_NEAR(table.level(across, std::log(7.2)), 1.0, 0.0035);
  EXPECT_NEAR(table.level(along, std::log(7.2)), 1.0, 0.0035);
}

// Convex, so that a projection onto it has one answer: the midpoint of two nearby points of the
// surface lies inside it. Cubic interpolation does not guarantee that; measured, the midpoints
// stay within 5.8e-4 of the surface for the rectangle and inside it for the disc (20000 pairs 0.1
// to 6 degrees apart).
TEST(IntegratedLimitSurface, ConvexToTheInterpolation) {
  for (const FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(shape, 2.0);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> component(-1.0, 1.0), log_beta(std::log(0.05), std::log(50.0)),
        apart(0.002, 0.1);
    double worst = 0.0;
    for (int n = 0; n < 20000; ++n) {
      const double lb = log_beta(rng);
      const Eigen::Vector3d d1 = testing::draw_vector3(component, rng).normalized();
      Eigen::Vector3d t = testing::draw_vector3(component, rng);
      t = (t - t.dot(d1) * d1).normalized();
      const Eigen::Vector3d d2 = (d1 + apart(rng) * t).normalized();
      const Eigen::Vector3d mid = 0.5 * (table.radius(d1, lb) * d1 + table.radius(d2, lb) * d2);
      worst = std::max(worst, table.level(mid, lb) - 1.0);
    }
    EXPECT_LE(worst, shape == FingertipShape::hemicylinder ? 7e-4 : 1e-6) << to_string(shape);
  }
}

TEST(IntegratedLimitSurface, GradientIsTheDerivativeOfTheLevel) {
  const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(FingertipShape::hemicylinder, 2.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q = testing::draw_vector3(component, rng);
    const double lb = std::log(0.05) + (n % 20) * 0.36;
    Eigen::Vector3d gradient;
    table.level(q, lb, &gradient);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      Eigen::Vector3d up = q, down = q;
      up(i) += h;
      down(i) -= h;
      const double numeric = (table.level(up, lb) - table.level(down, lb)) / (2.0 * h);
      EXPECT_NEAR(gradient(i), numeric, 1e-5 * (1.0 + std::abs(numeric))) << "q " << q.transpose() << " i " << i;
    }
  }
  // Homogeneous of degree one: the level of 2 q is twice that of q, zero at the origin.
  EXPECT_NEAR(table.level({0.4, -0.2, 0.3}, 1.0) * 2.0, table.level({0.8, -0.4, 0.6}, 1.0), 1e-14);
  EXPECT_EQ(table.level(Eigen::Vector3d::Zero(), 1.0), 0.0);
}

TEST(IntegratedLimitSurface, RefusesBadInput) {
  EXPECT_THROW(IntegratedLimitSurface(FingertipShape::hemisphere, 0.05), std::invalid_argument);
  IntegratedLimitSurface::Grid grid;
  grid.azimuths = 3;
  EXPECT_THROW(IntegratedLimitSurface(FingertipShape::hemisphere, 2.0, grid), std::invalid_argument);
  const IntegratedLimitSurface& table = IntegratedLimitSurface::shared(FingertipShape::hemisphere, 2.0);
  EXPECT_THROW(table.radius(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(table.radius({std::nan(""), 0.0, 1.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
