// lambda(k, b/a) from the table against the converged integration (models/elliptical_patch).
#include "softfinger/models/ellipse_pitch_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Worst relative error at points between the nodes (where interpolation is worst), over the
// whole tabulated range.
double worst_error(double k, int samples) {
  const EllipsePitchTable& table = EllipsePitchTable::shared(k);
  double worst = 0.0;
  const double u0 = std::log(EllipsePitchTable::kAspectMin);
  for (int i = 0; i < samples; ++i) {
    // Irrational stride: samples fall at every position between nodes.
    const double u = u0 * std::fmod(0.5 + i * 0.6180339887498949, 1.0);
    const double aspect = std::exp(u);
    worst = std::max(worst, std::abs(table(aspect) / ellipse_pitch(k, aspect) - 1.0));
  }
  return worst;
}

TEST(EllipsePitchTable, AccurateOverRangeForDefaultProfile) {
  const double worst = worst_error(2.0, 400);
  std::printf("k = 2: worst relative error %.3g\n", worst);
  EXPECT_LT(worst, 5e-8);  // the accuracy the header states (measured 1.5e-8)
}

TEST(EllipsePitchTable, AccurateForOtherProfiles) {
  for (double k : {1.0, 4.0, kInf}) {
    const double worst = worst_error(k, 120);
    std::printf("k = %g: worst relative error %.3g\n", k, worst);
    EXPECT_LT(worst, 5e-8) << "k = " << k;
  }
}

TEST(EllipsePitchTable, AspectOneIsTheDisc) {
  for (double k : {2.0, 4.0}) {
    EXPECT_NEAR(EllipsePitchTable::shared(k)(1.0) / disc_pitch(k), 1.0, 1e-14) << "k = " << k;
  }
}

TEST(EllipsePitchTable, BelowRangeIsTheThinEllipseLimit) {
  // lambda(b/a) / lambda(0) - 1 = (b/a)^2 (ln(16 (a/b)^2) - 1) / 4 + ... (E(m) next to m = 1):
  // 5.05e-8 at 1e-4, and the table holds lambda(1e-4) below it.
  const EllipsePitchTable& table = EllipsePitchTable::shared(2.0);
  EXPECT_EQ(table(1e-7), table(EllipsePitchTable::kAspectMin));
  const double error = std::abs(table(1e-7) / ellipse_pitch(2.0, 1e-7) - 1.0);
  std::printf("b/a = 1e-7: relative error %.3g\n", error);
  EXPECT_LT(error, 6e-8);
}

TEST(EllipsePitchTable, SlopeIsTheDerivativeOfTheLogPitch) {
  const EllipsePitchTable& table = EllipsePitchTable::shared(2.0);
  for (double u : {-8.0, -2.3, -0.4, -1e-3}) {
    double slope;
    table.log_pitch(u, &slope);
    const double h = 1e-5;
    const double numeric = (table.log_pitch(u + h) - table.log_pitch(u - h)) / (2.0 * h);
    EXPECT_NEAR(slope, numeric, 1e-7) << "ln(b/a) = " << u;
    EXPECT_GT(slope, 0.0) << "lambda grows with b/a";
  }
  double slope = 1.0;
  table.log_pitch(-20.0, &slope);
  EXPECT_EQ(slope, 0.0);
}

TEST(EllipsePitchTable, RefusesBadInputNamingTheValue) {
  EXPECT_THROW(EllipsePitchTable{0.0}, std::invalid_argument);
  EXPECT_THROW(EllipsePitchTable{std::numeric_limits<double>::quiet_NaN()}, std::invalid_argument);
  const EllipsePitchTable& table = EllipsePitchTable::shared(2.0);
  for (double aspect : {0.0, -1.0, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(table(aspect), std::invalid_argument) << aspect;
  }
  try {
    table(1.25);
    ADD_FAILURE() << "b/a 1.25 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("1.25"), std::string::npos) << error.what();
  }
  EXPECT_THROW(table.log_pitch(0.1), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
