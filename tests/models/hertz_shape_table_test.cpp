// The Hertz ellipse's shape from its table (hertz_shape_table.hpp) against the exact solution of
// the elliptic-integral equation (hertz_axis_ratio, hertz_size_factor), over the whole tabulated
// range and through hertz_contact for the contacts the solver meets.
#include "softfinger/models/hertz_shape_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "softfinger/models/hertz_contact.hpp"

namespace softfinger::models {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
const double kEStar = 1.0e6 / 0.75;  // the default silicone against a rigid object

struct Worst {
  double axis_ratio = 0.0, size_factor = 0.0;
};

// Worst relative errors of k and q at `samples` points of ln(B/A) in [from, to], placed by an
// irrational stride so that they fall at every position between the nodes.
Worst worst_error(double from, double to, int samples) {
  const HertzShapeTable& table = HertzShapeTable::shared();
  Worst worst;
  for (int i = 0; i < samples; ++i) {
    const double u = from + (to - from) * std::fmod(0.5 + i * 0.6180339887498949, 1.0);
    const double k = hertz_axis_ratio(std::exp(u));
    const HertzShapeTable::Shape shape = table(u);
    worst.axis_ratio = std::max(worst.axis_ratio, std::abs(shape.axis_ratio / k - 1.0));
    worst.size_factor = std::max(worst.size_factor, std::abs(shape.size_factor / hertz_size_factor(k) - 1.0));
  }
  return worst;
}

TEST(HertzShapeTable, AccurateOverTheWholeRange) {
  // Near the disc, where both curve most, more densely; then the rest of the range.
  const Worst near_disc = worst_error(0.0, 2.0, 4000);
  const Worst rest = worst_error(2.0, HertzShapeTable::kMaxLogRatio, 4000);
  std::printf("ln(B/A) in [0, 2]: k %.3g, q %.3g; [2, %g]: k %.3g, q %.3g\n", near_disc.axis_ratio,
              near_disc.size_factor, HertzShapeTable::kMaxLogRatio, rest.axis_ratio, rest.size_factor);
  // Measured 1.03e-10 and 4.64e-10 near the disc, 7.3e-11 and 5.4e-11 beyond: four or five times
  // those, and all within the header's 1e-9 but q near the disc (2e-9).
  EXPECT_LT(near_disc.axis_ratio, 5e-10);
  EXPECT_LT(near_disc.size_factor, 2e-9);
  EXPECT_LT(rest.axis_ratio, 3e-10);
  EXPECT_LT(rest.size_factor, 2.5e-10);
}

// The slopes the header states, on which the solver's reuse of a patch's size rests (its
// kSameCurvature): |d ln k / d ln(B/A)| <= 2/3 and |d ln q / d ln(B/A)| <= 1/2, both reached at
// the disc. By central differences of the exact solution.
TEST(HertzShapeTable, SlopesAreBoundedByTheDiscs) {
  double slope_k = 0.0, slope_q = 0.0;
  for (double u = 1e-3; u < HertzShapeTable::kMaxLogRatio; u *= 1.05) {
    const double h = 1e-5 * std::max(u, 1.0);
    const double k_lo = hertz_axis_ratio(std::exp(u - h)), k_hi = hertz_axis_ratio(std::exp(u + h));
    slope_k = std::max(slope_k, std::abs(std::log(k_hi / k_lo)) / (2.0 * h));
    slope_q = std::max(slope_q, std::abs(std::log(hertz_size_factor(k_hi) / hertz_size_factor(k_lo))) / (2.0 * h));
  }
  std::printf("largest slopes: ln k %.9f, ln q %.9f\n", slope_k, slope_q);
  EXPECT_LE(slope_k, 2.0 / 3.0 + 1e-6);
  EXPECT_LE(slope_q, 0.5 + 1e-6);
  EXPECT_GT(slope_k, 2.0 / 3.0 - 1e-3);  // reached next to the disc
  EXPECT_GT(slope_q, 0.5 - 1e-3);
}

TEST(HertzShapeTable, NodesAreTheExactSolution) {
  const HertzShapeTable& table = HertzShapeTable::shared();
  for (int i = 0; i < HertzShapeTable::kNodes; i += 37) {
    const double u = double(i) / HertzShapeTable::kNodesPerUnit;
    const double k = hertz_axis_ratio(std::exp(u));
    EXPECT_NEAR(table(u).axis_ratio / k, 1.0, 1e-14) << "node " << i;
    EXPECT_NEAR(table(u).size_factor / hertz_size_factor(k), 1.0, 1e-14) << "node " << i;
  }
}

TEST(HertzShapeTable, StartsAtTheDisc) {
  const HertzShapeTable::Shape disc = HertzShapeTable::shared()(0.0);
  EXPECT_EQ(disc.axis_ratio, 1.0);
  EXPECT_NEAR(disc.size_factor, 0.25 * kPi, 1e-15);
  EXPECT_NEAR(hertz_size_factor(1.0), 0.25 * kPi, 1e-16);
}

TEST(HertzShapeTable, RefusesOutsideItsRangeNamingTheValue) {
  const HertzShapeTable& table = HertzShapeTable::shared();
  for (const double u : {-1e-9, HertzShapeTable::kMaxLogRatio + 1e-9, std::nan("")}) {
    try {
      table(u);
      ADD_FAILURE() << "accepted " << u;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("log_curvature_ratio"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(hertz_size_factor(0.0), std::invalid_argument);
  EXPECT_THROW(hertz_size_factor(1.5), std::invalid_argument);
}

// Through hertz_contact, what the solver gets: the default hemicylinder crossing cylinders of 5 to
// 100 mm at 1 to 90 deg and a hemisphere on them, 0.1 to 20 N, and a sphere on a sphere (the
// disc). The same shape and major axis as the exact solution, a and b within 5e-10 (the table's
// errors in q^(1/3) and k at these ratios).
TEST(HertzShapeTable, HertzContactFromTheTableIsTheExactOne) {
  double worst_a = 0.0, worst_b = 0.0;
  int ellipses = 0;
  for (const bool hemisphere : {false, true})
    for (const double radius : {0.005, 0.02, 0.1})
      for (const double force : {0.1, 5.0, 20.0})
        for (double degrees = 1.0; degrees <= 90.0; degrees += 1.0) {
          HertzGeometry g;
          g.fingertip = hemisphere ? sphere_surface(0.01) : cylinder_surface(0.01);
          g.fingertip_length = hemisphere ? kStraight : 0.02;
          g.object = cylinder_surface(radius);
          g.crossing_angle = degrees * kDegree;
          const HertzContact exact = hertz_contact(g, kEStar, force, HertzSolution::exact);
          const HertzContact table = hertz_contact(g, kEStar, force, HertzSolution::table);
          ASSERT_EQ(table.shape, exact.shape) << degrees << " deg, " << force << " N";
          EXPECT_EQ(table.major_axis_angle, exact.major_axis_angle);
          worst_a = std::max(worst_a, std::abs(table.semi_major / exact.semi_major - 1.0));
          worst_b = std::max(worst_b, std::abs(table.semi_minor / exact.semi_minor - 1.0));
          ellipses += exact.shape == HertzShape::ellipse;
        }
  std::printf("%d ellipses: a within %.3g, b within %.3g\n", ellipses, worst_a, worst_b);
  EXPECT_GT(ellipses, 1000);
  EXPECT_LT(worst_a, 5e-10);  // measured 9.8e-11
  EXPECT_LT(worst_b, 5e-10);  // measured 5.4e-11
  const HertzGeometry spheres{sphere_surface(0.01), kStraight, sphere_surface(0.02), 0.0};
  const HertzContact disc = hertz_contact(spheres, kEStar, 5.0, HertzSolution::table);
  EXPECT_EQ(disc.shape, HertzShape::disc);
  EXPECT_EQ(disc.semi_major, hertz_contact(spheres, kEStar, 5.0).semi_major);
}

// Beyond the table (B/A above e^24: two cylinders crossed at a microradian, unbounded) and for the
// line contact hertz_contact solves, as the exact path does, to the bit.
TEST(HertzShapeTable, OutsideTheTableHertzContactSolves) {
  const HertzGeometry crossed{cylinder_surface(0.01), kStraight, cylinder_surface(0.02), 1e-6};
  const HertzContact exact = hertz_contact(crossed, kEStar, 5.0);
  ASSERT_EQ(exact.shape, HertzShape::ellipse);
  ASSERT_GT(std::log(exact.curvatures.B / exact.curvatures.A), HertzShapeTable::kMaxLogRatio);
  const HertzContact table = hertz_contact(crossed, kEStar, 5.0, HertzSolution::table);
  EXPECT_EQ(table.semi_major, exact.semi_major);
  EXPECT_EQ(table.semi_minor, exact.semi_minor);
  const HertzGeometry along{cylinder_surface(0.01), 0.02, cylinder_surface(0.02), 0.0};
  EXPECT_EQ(hertz_contact(along, kEStar, 5.0, HertzSolution::table).semi_minor,
            hertz_contact(along, kEStar, 5.0).semi_minor);
}

}  // namespace
}  // namespace softfinger::models
