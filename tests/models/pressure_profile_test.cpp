// Pressure profiles (docs/model.md section 2): closed-form coefficients, Table I, normalisation.
#include "softfinger/models/pressure_profile.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "reference_quadrature.hpp"

namespace softfinger::models {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

TEST(PressureCoefficient, ClosedFormsAtKnownShapeFactors) {
  // Triangle, Hertz ellipse and uniform (paper Section 2.3); 1e-14: a few ulps of lgamma/exp.
  EXPECT_NEAR(rectangle_pressure_coefficient(1.0), kPi, 1e-14);
  EXPECT_NEAR(rectangle_pressure_coefficient(2.0), 2.0, 1e-14);
  EXPECT_DOUBLE_EQ(rectangle_pressure_coefficient(kInf), kPi / 2.0);
  EXPECT_NEAR(disc_pressure_coefficient(2.0), 1.5, 1e-14);
  EXPECT_DOUBLE_EQ(disc_pressure_coefficient(kInf), 1.0);
  // Large finite k tends to the uniform limit like 1/k: 1e-5 at k = 1e6 is a loose bound.
  EXPECT_NEAR(rectangle_pressure_coefficient(1e6), kPi / 2.0, 1e-5);
  EXPECT_NEAR(disc_pressure_coefficient(1e6), 1.0, 1e-5);
}

TEST(PressureCoefficient, ReproducesTableIExactly) {
  // Table I prints 4 decimals: rounded, except k = 3, where 1.7782 is cut (docs/model.md section 7).
  auto rounded = [](double v) { return std::round(v * 1e4) / 1e4; };
  auto cut = [](double v) { return std::trunc(v * 1e4) / 1e4; };
  EXPECT_DOUBLE_EQ(rounded(rectangle_pressure_coefficient(1.0)), 3.1416);
  EXPECT_DOUBLE_EQ(rounded(rectangle_pressure_coefficient(2.0)), 2.0);
  EXPECT_DOUBLE_EQ(cut(rectangle_pressure_coefficient(3.0)), 1.7782);
  EXPECT_DOUBLE_EQ(rounded(rectangle_pressure_coefficient(3.0)), 1.7783);  // the erratum
  EXPECT_DOUBLE_EQ(rounded(rectangle_pressure_coefficient(4.0)), 1.6944);
  EXPECT_DOUBLE_EQ(rounded(rectangle_pressure_coefficient(kInf)), 1.5708);
}

class Normalisation : public ::testing::TestWithParam<double> {};

TEST_P(Normalisation, RectangleIntegratesToTheNormalForce) {
  // int_{-l}^{l} int_{-a}^{a} p dy dx = N, by an independent adaptive Simpson rule in y.
  const double k = GetParam();
  const RectangularPressure pressure(k);
  const double force = 3.7, a = 2.5e-3, l = 7.0e-3;
  // p does not depend on x: the x integral is the length 2l exactly.
  const double integral = 2.0 * l * test::adaptive_simpson(
      [&](double y) { return pressure.at(force, a, l, 0.0, y); }, -a, a, 1e-13 * force / l);
  EXPECT_NEAR(integral / force, 1.0, 1e-9) << "k = " << k;
}

TEST_P(Normalisation, DiscIntegratesToTheNormalForce) {
  const double k = GetParam();
  const DiscPressure pressure(k);
  const double force = 0.42, a = 1.3e-3;
  const double integral = test::adaptive_simpson(
      [&](double r) { return 2.0 * kPi * r * pressure.at(force, a, r, 0.0); }, 0.0, a,
      1e-13 * force);
  EXPECT_NEAR(integral / force, 1.0, 1e-9) << "k = " << k;
}

// 1e-9: the Simpson reference is asked for 1e-13 but converges slowly next to the edge, where
// the profile has an infinite slope; 1e-9 is what it reliably delivers there.
INSTANTIATE_TEST_SUITE_P(ShapeFactors, Normalisation,
                         ::testing::Values(0.1, 0.5, 1.0, 1.8, 2.0, 3.0, 4.0, 50.0, kInf));

TEST(PressureShape, IsAccurateNextToTheEdge) {
  // With t = 1 - |s| given exactly, w = (1 - (1-t)^k)^(1/k) ~ (k t)^(1/k) for small t.
  const double t = 1e-14;
  EXPECT_NEAR(pressure_shape_near_edge(3.0, 1.0 - t, t), std::cbrt(3.0 * t), 1e-9 * std::cbrt(3.0 * t));
  EXPECT_NEAR(pressure_shape_near_edge(2.0, 1.0 - t, t), std::sqrt(t * (2.0 - t)), 1e-20);
  EXPECT_DOUBLE_EQ(pressure_shape(2.0, 0.6), 0.8);
  EXPECT_DOUBLE_EQ(pressure_shape(kInf, 0.999), 1.0);
  EXPECT_DOUBLE_EQ(pressure_shape(4.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(pressure_shape(4.0, -1.5), 0.0);
}

TEST(PressureProfile, RefusesBadShapeFactorsWithAMessage) {
  using ::testing::HasSubstr;
  for (double k : {0.0, -1.0, 0.05, std::nan("")}) {
    try {
      rectangle_pressure_coefficient(k);
      FAIL() << "k = " << k << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("k:"));
    }
    EXPECT_THROW(disc_pressure_coefficient(k), std::invalid_argument);
  }
  EXPECT_THROW(RectangularPressure(2.0).at(-1.0, 1e-3, 1e-3, 0, 0), std::invalid_argument);
  EXPECT_THROW(DiscPressure(2.0).at(1.0, 0.0, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
