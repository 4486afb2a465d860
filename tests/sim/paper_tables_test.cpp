// The paper's Tables I-III (Bakhy 2014) recomputed by softfinger::sim against the printed
// values, and the two findings of docs/model.md section 5 about Table III: its areas are
// quarter-ellipse areas, and its improvement is relative to the hemicylinder.
#include "softfinger/sim/paper_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softfinger/models/limit_surface.hpp"

namespace {

using softfinger::sim::compute_table1;
using softfinger::sim::compute_table2;
using softfinger::sim::compute_table3;
using softfinger::sim::improvement_percent;

double rounded_to_4(double x) { return std::round(x * 1e4) / 1e4; }
double cut_to_4(double x) { return std::trunc(x * 1e4) / 1e4; }

TEST(PaperTableOne, EveryPrintedValueIsOursRoundedExceptKThreeWhichIsCut) {
  for (const auto& row : compute_table1()) {
    // Rounding/cutting to the printed 4 decimals and the printed literal are the same double
    // (one correctly rounded division), so these are exact comparisons.
    if (row.k == 3.0) {
      // docs/model.md section 7: C_3 = 1.778288 is printed as 1.7782, cut rather than rounded.
      EXPECT_EQ(cut_to_4(row.ck), row.paper);
      EXPECT_NE(rounded_to_4(row.ck), row.paper);
    } else {
      EXPECT_EQ(rounded_to_4(row.ck), row.paper) << "k = " << row.k;
    }
  }
}

TEST(PaperTableOne, ClosedFormsAtTriangularEllipticalAndUniform) {
  const auto rows = compute_table1();
  ASSERT_EQ(rows.size(), 5u);
  // Gamma-function evaluations: a few ulps of error, 1e-14 relative.
  EXPECT_NEAR(rows[0].ck, std::numbers::pi, 1e-14 * std::numbers::pi);  // k = 1
  EXPECT_NEAR(rows[1].ck, 2.0, 1e-14 * 2.0);                            // k = 2
  EXPECT_TRUE(std::isinf(rows[4].k));
  EXPECT_NEAR(rows[4].ck, std::numbers::pi / 2.0, 1e-14);  // uniform
}

TEST(PaperTableTwo, HemicylinderWithinOneInTheFourthDecimalOfThePaper) {
  for (const auto& row : compute_table2()) {
    // The paper's values come from a coarse grid (docs/model.md section 5: they differ from the
    // converged ones in the 4th or 5th digit); 1e-4 is that statement, no looser.
    EXPECT_NEAR(row.hemicylinder, row.paper_hemicylinder, 1e-4) << "k = " << row.k;
  }
}

TEST(PaperTableTwo, HemisphereWithinOneInTheThirdDecimalOfThePaper) {
  for (const auto& row : compute_table2()) {
    // The hemisphere column (from Xydas & Kao's numerics) is coarser: 1e-3.
    EXPECT_NEAR(row.hemisphere, row.paper_hemisphere, 1e-3) << "k = " << row.k;
  }
}

TEST(PaperTableTwo, HertzHemisphereIsThreePiOverSixteen) {
  const auto rows = compute_table2();
  ASSERT_EQ(rows[0].k, 2.0);
  // Converged to 1e-10 relative (QuadratureOptions), so 1e-9 absolute is a real check.
  EXPECT_NEAR(rows[0].hemisphere, 3.0 * std::numbers::pi / 16.0, 1e-9);
  EXPECT_NEAR(rows[0].hemisphere, softfinger::models::disc_pitch_closed_form(2.0), 1e-9);
}

TEST(PaperTableTwo, PitchGrowsWithKForBothShapes) {
  const auto rows = compute_table2();
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].hemicylinder, rows[i - 1].hemicylinder);
    EXPECT_GT(rows[i].hemisphere, rows[i - 1].hemisphere);
    EXPECT_GT(rows[i].hemicylinder, rows[i].hemisphere) << "the square beats the disc";
  }
}

TEST(PaperTableThree, EllipseAreasArePiLambdaOverFour) {
  const auto table2 = compute_table2();
  const auto table3 = compute_table3();
  ASSERT_EQ(table2.size(), table3.size());
  for (std::size_t i = 0; i < table3.size(); ++i) {
    // The same lambda through one multiplication: 1e-15 relative.
    EXPECT_NEAR(table3[i].area_ellipse_hemicylinder, std::numbers::pi * table2[i].hemicylinder / 4,
                1e-15);
    EXPECT_NEAR(table3[i].area_ellipse_hemisphere, std::numbers::pi * table2[i].hemisphere / 4,
                1e-15);
  }
}

TEST(PaperTableThree, PaperAreasAreQuarterEllipsesNotTheIntegratedAreas) {
  for (const auto& row : compute_table3()) {
    // Our ellipse areas sit within pi/4 * (Table II tolerance) of the paper's areas, plus the
    // paper's own ~2e-4 inconsistency between its Tables II and III: 1e-3.
    EXPECT_NEAR(row.area_ellipse_hemicylinder, row.paper_area_hemicylinder, 1e-3);
    EXPECT_NEAR(row.area_ellipse_hemisphere, row.paper_area_hemisphere, 1e-3);
    // ...and the integrated areas (inside the ellipse) are clearly further away.
    EXPECT_LT(row.area_ni_hemicylinder, row.area_ellipse_hemicylinder);
    EXPECT_LT(row.area_ni_hemisphere, row.area_ellipse_hemisphere);
    EXPECT_GT(std::abs(row.area_ni_hemicylinder - row.paper_area_hemicylinder),
              3.0 * std::abs(row.area_ellipse_hemicylinder - row.paper_area_hemicylinder))
        << "k = " << row.k;
    EXPECT_GT(std::abs(row.area_ni_hemisphere - row.paper_area_hemisphere),
              3.0 * std::abs(row.area_ellipse_hemisphere - row.paper_area_hemisphere))
        << "k = " << row.k;
  }
}

TEST(PaperTableThree, PaperImprovementIsRelativeToTheHemicylinder) {
  for (const auto& row : compute_table3()) {
    // From the paper's own areas (6 digits) the paper's definition gives its printed value
    // (4 decimals): 1e-3 percentage points covers both roundings.
    EXPECT_NEAR(improvement_percent(row.paper_area_hemicylinder, row.paper_area_hemisphere,
                                    row.paper_area_hemicylinder),
                row.paper_improvement_pct, 1e-3);
    // The other definition is off by more than a percentage point.
    EXPECT_GT(std::abs(improvement_percent(row.paper_area_hemicylinder, row.paper_area_hemisphere,
                                           row.paper_area_hemisphere) -
                       row.paper_improvement_pct),
              1.0);
  }
}

TEST(PaperTableThree, OurImprovementMatchesThePaperWithinTheAreaDifferences) {
  for (const auto& row : compute_table3()) {
    // Propagate the area differences: I = 100 (1 - S / C), |dI| <= 100 (S/C) (|dS|/S + |dC|/C)
    // to first order (1 % slack for the second), plus 1e-3 for the printed rounding.
    const double c = row.area_ellipse_hemicylinder, s = row.area_ellipse_hemisphere;
    const double dc = std::abs(c - row.paper_area_hemicylinder);
    const double ds = std::abs(s - row.paper_area_hemisphere);
    const double bound = 100.0 * (s / c) * (ds / s + dc / c);
    EXPECT_NEAR(row.improvement_paper_pct, row.paper_improvement_pct, bound * 1.01 + 1e-3)
        << "k = " << row.k;
    // 13 % to 17 %, as the paper says.
    EXPECT_GT(row.improvement_paper_pct, 12.5);
    EXPECT_LT(row.improvement_paper_pct, 17.5);
  }
}

TEST(PaperTableThree, TheTwoImprovementsAreTheSameRatioStatedTwoWays) {
  for (const auto& row : compute_table3()) {
    // (C - S)/S = [(C - S)/C] / (1 - (C - S)/C): algebra, rounding only (1e-12).
    const double relative_to_cylinder = row.improvement_paper_pct / 100.0;
    EXPECT_NEAR(row.improvement_pct / 100.0, relative_to_cylinder / (1.0 - relative_to_cylinder),
                1e-12);
    EXPECT_GT(row.improvement_pct, row.improvement_paper_pct);
    EXPECT_GT(row.improvement_ni_pct, 0.0);
  }
}

}  // namespace
