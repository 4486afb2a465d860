// lambda(k, beta) from the table against the converged integration (models/limit_surface).
#include "softfinger/models/pitch_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {
namespace {

// Worst relative error at points between the nodes (where interpolation is worst), over the
// whole tabulated range, for the default k and the profiles of docs/model.md (1, 4, uniform).
double worst_error(double k, int samples) {
  const PitchTable& table = PitchTable::shared(k);
  double worst = 0.0;
  const double u0 = std::log(PitchTable::kBetaMin), u1 = std::log(PitchTable::kBetaMax);
  for (int i = 0; i < samples; ++i) {
    // Irrational stride: samples fall at every position between nodes.
    const double u = u0 + (u1 - u0) * std::fmod(0.5 + i * 0.6180339887498949, 1.0);
    const double beta = std::exp(u);
    const double exact = rectangle_pitch(k, beta);
    worst = std::max(worst, std::abs(table(beta) / exact - 1.0));
  }
  return worst;
}

TEST(PitchTable, AccurateOverRangeForDefaultProfile) {
  const double worst = worst_error(2.0, 300);
  std::printf("k = 2: worst relative error %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);  // the accuracy the header states; 1e-4 is required
}

TEST(PitchTable, AccurateForOtherProfiles) {
  for (double k : {1.0, 4.0, std::numeric_limits<double>::infinity()}) {
    const double worst = worst_error(k, 120);
    std::printf("k = %g: worst relative error %.3g\n", k, worst);
    EXPECT_LT(worst, 1e-6) << "k = " << k;
  }
}

TEST(PitchTable, ExactAtNodesWithinIntegrationTolerance) {
  const PitchTable& table = PitchTable::shared(2.0);
  EXPECT_NEAR(table(1.0) / rectangle_pitch(2.0, 1.0), 1.0, 1e-9);  // beta = 1 is a node
}

// models/ integrates only for beta in [1e-3, 1e3], the table's range; outside it the table
// extrapolates, and these tests bound the error of doing so from the integrated values at the
// ends of the range.
TEST(PitchTable, BelowRangeIsTheStripLimit) {
  // lambda(beta) - lambda(0) = O(beta^2 log beta): the change from 2e-3 to 1e-3 is about three
  // times the change left below 1e-3, so a change under 3e-5 bounds the clamping error by 1e-5.
  const double at_min = rectangle_pitch(2.0, PitchTable::kBetaMin);
  const double at_twice = rectangle_pitch(2.0, 2.0 * PitchTable::kBetaMin);
  EXPECT_LT(std::abs(at_twice / at_min - 1.0), 3e-5);
  EXPECT_EQ(PitchTable::shared(2.0)(0.0), PitchTable::shared(2.0)(PitchTable::kBetaMin));
}

TEST(PitchTable, AboveRangeFollowsLongPatchAsymptote) {
  // m_z -> mu N l / 2 for a long patch: d lambda / d beta -> 1/2, which the table continues.
  const double slope = (rectangle_pitch(2.0, 1000.0) - rectangle_pitch(2.0, 900.0)) / 100.0;
  EXPECT_NEAR(slope, 0.5, 1e-4);
  const PitchTable& table = PitchTable::shared(2.0);
  EXPECT_NEAR(table(2000.0) - table(1000.0), 500.0, 1e-9);
}

TEST(PitchTable, RefusesBadShapeFactor) {
  EXPECT_THROW(PitchTable(0.0), std::invalid_argument);
  EXPECT_THROW(PitchTable(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
