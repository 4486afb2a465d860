// Limit surfaces by numerical integration (docs/model.md sections 4 and 5), checked against closed
// forms, an independent 2-D reference integration, the paper's Table II and the geometry a
// limit surface must have (end points, symmetry, convexity, normality of the twist).
#include "softfinger/models/limit_surface.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "reference_quadrature.hpp"
#include "softfinger/models/pressure_profile.hpp"

namespace softfinger::models {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

double relative_error(double value, double reference) {
  return std::abs(value - reference) / std::max(std::abs(reference), 1e-300);
}

// ---- Independent reference: the 2-D twist-form integral (Eqs. 7-9) by nested adaptive
// Simpson, split at the COR and the profile's non-smooth points. No closed-form inner
// integral, no elliptic integral, no tanh-sinh: nothing shared with the library but the
// pressure shape w.
Wrench reference_rectangle(double k, double beta, double cx, double cy, double tolerance) {
  const double coefficient = rectangle_pressure_coefficient(k);
  auto component = [&](int which) {
    auto inner = [&](double y) {
      auto integrand = [&](double x) {
        const double vx = -(y - cy);
        const double vy = x - cx;
        const double speed = std::hypot(vx, vy);
        if (speed == 0.0) return 0.0;
        if (which == 0) return vx / speed;
        if (which == 1) return vy / speed;
        return (x * vy - y * vx) / speed;
      };
      double sum = 0.0;
      if (cx > -beta && cx < beta) {
        sum = test::adaptive_simpson(integrand, -beta, cx, tolerance) +
              test::adaptive_simpson(integrand, cx, beta, tolerance);
      } else {
        sum = test::adaptive_simpson(integrand, -beta, beta, tolerance);
      }
      return pressure_shape(k, y) * sum;
    };
    double total = 0.0;
    std::vector<double> ends{-1.0, 0.0, 1.0};
    if (cy > -1.0 && cy < 1.0 && cy != 0.0) ends.insert(cy < 0 ? ends.begin() + 1 : ends.begin() + 2, cy);
    for (std::size_t i = 0; i + 1 < ends.size(); ++i)
      total += test::adaptive_simpson(inner, ends[i], ends[i + 1], tolerance);
    return coefficient / (2.0 * kPi * beta) * total;
  };
  return {component(0), component(1), component(2)};
}

// COR at (d, 0) on the disc, in polar coordinates; by symmetry f_x = 0 and phi in [0, pi].
// The pressure then enters only the radial integral (its infinite slope at r = 1 is cheap
// there); the angular integrand peaks over a width ~ |r - d| at phi = 0, so it is split there.
Wrench reference_disc(double k, double d, double tolerance) {
  const double coefficient = disc_pressure_coefficient(k);
  auto component = [&](int which) {
    auto inner = [&](double r) {
      auto integrand = [&](double phi) {
        const double x = r * std::cos(phi), y = r * std::sin(phi);
        const double vx = -y, vy = x - d;
        const double speed = std::hypot(vx, vy);
        if (speed == 0.0) return 0.0;
        return which == 1 ? vy / speed : (x * vy - y * vx) / speed;
      };
      const double peak = std::min(kPi / 2.0, 2.0 * std::abs(r - d) / std::max(r, d));
      const double angular = test::adaptive_simpson(integrand, 0.0, peak, tolerance) +
                             test::adaptive_simpson(integrand, peak, kPi, tolerance);
      return 2.0 * r * pressure_shape(k, r) * angular;
    };
    double total = 0.0;
    if (d > 0.0 && d < 1.0)
      total = test::adaptive_simpson(inner, 0.0, d, tolerance) +
              test::adaptive_simpson(inner, d, 1.0, tolerance);
    else
      total = test::adaptive_simpson(inner, 0.0, 1.0, tolerance);
    return coefficient / kPi * total;
  };
  return {0.0, component(1), component(2)};
}

// ---- Closed forms -----------------------------------------------------------------------

TEST(CharacteristicPitch, DiscMatchesItsClosedForm) {
  // 3 pi / 16 at k = 2 (Hertz), 2/3 uniform; the integration is asked for 1e-12.
  EXPECT_NEAR(disc_pitch_closed_form(2.0), 3.0 * kPi / 16.0, 1e-15);
  EXPECT_NEAR(disc_pitch_closed_form(kInf), 2.0 / 3.0, 1e-15);
  for (double k : {0.1, 0.3, 0.5, 1.0, 2.0, 3.0, 4.0, 7.5, 50.0, 1e4, kInf}) {
    const double integrated = disc_pitch(k, {1e-12, 8});
    EXPECT_LT(relative_error(integrated, disc_pitch_closed_form(k)), 1e-11) << "k = " << k;
  }
}

// The mean distance from the centre of a uniformly loaded rectangle, in closed form:
// int_0^p int_0^q sqrt(x^2 + y^2) dy dx = p q d / 3 + p^3 ln((q + d) / p) / 6
//                                          + q^3 ln((p + d) / q) / 6,  d = sqrt(p^2 + q^2).
double uniform_rectangle_pitch(double beta) {
  const double p = beta, q = 1.0, d = std::hypot(p, q);
  const double quarter = p * q * d / 3.0 + p * p * p * std::log((q + d) / p) / 6.0 +
                         q * q * q * std::log((p + d) / q) / 6.0;
  return quarter / beta;  // C_inf / (2 pi beta) * 4 * quarter, C_inf = pi / 2
}

TEST(CharacteristicPitch, UniformRectangleMatchesItsClosedForm) {
  for (double beta : {0.05, 0.2, 1.0, 2.0, 5.0, 20.0})
    EXPECT_LT(relative_error(rectangle_pitch(kInf, beta, {1e-12, 8}), uniform_rectangle_pitch(beta)),
              1e-11)
        << "beta = " << beta;
}

TEST(CharacteristicPitch, ReproducesTableIIWithinThePapersPrecision) {
  // The paper's coarse numerics: 1e-4 for the hemicylinder column, 1e-3 for the hemisphere's.
  const double ks[] = {2.0, 4.0, 50.0};
  const double hemicylinder[] = {0.711375, 0.744213, 0.76494};
  const double hemisphere[] = {0.589018, 0.63535, 0.6654};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rectangle_pitch(ks[i], 1.0), hemicylinder[i], 1e-4) << "k = " << ks[i];
    EXPECT_NEAR(disc_pitch(ks[i]), hemisphere[i], 1e-3) << "k = " << ks[i];
  }
}

TEST(CharacteristicPitch, GrowsWithTheAspectRatio) {
  // A longer patch has more area far from the centre: lambda rises monotonically with beta.
  double previous = 0.0;
  for (double beta : {0.1, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    const double lambda = rectangle_pitch(2.0, beta);
    EXPECT_GT(lambda, previous) << "beta = " << beta;
    previous = lambda;
  }
}

TEST(SupportedRange, ExtremesOfKAndBetaStayNormalisedAndConverge) {
  // At the ends of the supported ranges pure translation still gives f_t = mu N (the profile
  // integrates to N: 1e-11, the worst measured is 2e-12 at k = 0.1) and every summary converges.
  for (double k : {kMinShapeFactor, 2.0, kInf}) {
    for (double beta : {kMinAspectRatio, 1.0, kMaxAspectRatio}) {
      const LimitSurface surface = LimitSurface::rectangle(k, beta);
      EXPECT_NEAR(surface.point(CorAxis::x, kInf).ft, 1.0, 1e-11) << k << " " << beta;
      EXPECT_NEAR(surface.point(CorAxis::y, kInf).ft, 1.0, 1e-11) << k << " " << beta;
      EXPECT_NO_THROW(surface.summary(CorAxis::x));
      EXPECT_NO_THROW(surface.summary(CorAxis::y));
    }
    EXPECT_NEAR(LimitSurface::disc(k).point(CorAxis::x, kInf).ft, 1.0, 1e-11);
    EXPECT_NO_THROW(LimitSurface::disc(k).summary(CorAxis::x));
  }
}

// ---- Against the independent reference ------------------------------------------------------

struct CorCase {
  double k, beta, cx, cy;
};

class RectangleAgainstReference : public ::testing::TestWithParam<CorCase> {};

TEST_P(RectangleAgainstReference, AgreesToOneInAHundredMillion) {
  const CorCase c = GetParam();
  const Wrench value = LimitSurface::rectangle(c.k, c.beta).wrench_at_cor(c.cx, c.cy);
  const Wrench reference = reference_rectangle(c.k, c.beta, c.cx, c.cy, 1e-12);
  // 1e-8 of the wrench's size: the accuracy requirement. The reference itself is good
  // to ~1e-10 here (it converges slowly at the profile's infinite slope).
  const double size = std::hypot(reference.fx, reference.fy, reference.mz);
  EXPECT_NEAR(value.fx, reference.fx, 1e-8 * size);
  EXPECT_NEAR(value.fy, reference.fy, 1e-8 * size);
  EXPECT_NEAR(value.mz, reference.mz, 1e-8 * size);
}

INSTANTIATE_TEST_SUITE_P(
    Cors, RectangleAgainstReference,
    ::testing::Values(CorCase{2.0, 1.0, 0.0, 0.0}, CorCase{2.0, 1.0, 0.5, 0.0},
                      CorCase{2.0, 1.0, 1.0, 0.0}, CorCase{2.0, 1.0, 3.0, 0.0},
                      CorCase{4.0, 2.0, 0.0, 0.7}, CorCase{3.0, 0.5, 0.3, -0.4},
                      CorCase{50.0, 1.0, 1.7, 2.5}, CorCase{1.0, 3.0, 9.0, 6.0},
                      CorCase{kInf, 1.0, 0.2, 0.9}));

class DiscAgainstReference : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(DiscAgainstReference, AgreesToOneInAHundredMillion) {
  const auto [k, d] = GetParam();
  const Wrench value = LimitSurface::disc(k).wrench_at_cor(d, 0.0);
  const Wrench reference = reference_disc(k, d, 1e-12);
  const double size = std::hypot(reference.fy, reference.mz);
  EXPECT_NEAR(value.fx, 0.0, 1e-12);
  EXPECT_NEAR(value.fy, reference.fy, 1e-8 * size);
  EXPECT_NEAR(value.mz, reference.mz, 1e-8 * size);
}

INSTANTIATE_TEST_SUITE_P(Cors, DiscAgainstReference,
                         ::testing::Values(std::pair{2.0, 0.0}, std::pair{2.0, 0.3},
                                           std::pair{2.0, 1.0}, std::pair{4.0, 0.9},
                                           std::pair{50.0, 2.0}, std::pair{1.0, 6.0}));

// ---- Convergence ------------------------------------------------------------------------

TEST(Convergence, TighterToleranceConvergesOntoTheReference) {
  // The converged reference is the library at 1e-14; each looser tolerance must be met, and
  // the error must fall as the tolerance does (a rule that stopped converging would not).
  const LimitSurface reference = LimitSurface::rectangle(3.0, 1.5, {1e-14, 10});
  const CurvePoint exact = reference.point(CorAxis::x, 0.8);
  double previous_error = kInf;
  for (double tolerance : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    const CurvePoint p = LimitSurface::rectangle(3.0, 1.5, {tolerance, 10}).point(CorAxis::x, 0.8);
    const double error = std::max(relative_error(p.ft, exact.ft), relative_error(p.mz, exact.mz));
    EXPECT_LE(error, tolerance) << "tolerance " << tolerance;
    EXPECT_LE(error, previous_error);
    previous_error = error;
  }
}

TEST(Convergence, EveryQuantityMeetsOneInAHundredMillionAtTheDefaultTolerance) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (double k : {1.0, 2.0, 4.0, 50.0}) {
      const LimitSurface fast = LimitSurface::for_shape(shape, k, 2.0);
      const LimitSurface exact = LimitSurface::for_shape(shape, k, 2.0, {1e-14, 10});
      const CurveSummary a = fast.summary(CorAxis::x);
      const CurveSummary b = exact.summary(CorAxis::x);
      EXPECT_LT(relative_error(a.lambda, b.lambda), 1e-8);
      EXPECT_LT(relative_error(a.area_ni, b.area_ni), 1e-8);
      EXPECT_LT(relative_error(a.max_radial_gap_pct, b.max_radial_gap_pct), 1e-8);
      const auto curve_a = fast.curve(CorAxis::x, 33);
      const auto curve_b = exact.curve(CorAxis::x, 33);
      for (std::size_t i = 0; i < curve_a.size(); ++i) {
        EXPECT_LT(std::abs(curve_a[i].ft - curve_b[i].ft), 1e-8 * std::max(curve_b[i].ft, 1e-3));
        EXPECT_LT(std::abs(curve_a[i].mz - curve_b[i].mz), 1e-8 * std::max(curve_b[i].mz, 1e-3));
      }
    }
  }
}

TEST(Convergence, BenchmarkedSettingsDeliverTheirAccuracy) {
  // limit_surface_bench times lambda at tolerance 1e-9 and the 256-point curve at 1e-8; this
  // is the evidence that those settings deliver what they are timed for, on the bench's grid.
  for (double k : {1.0, 2.0, 3.0, 4.0, 50.0}) {
    for (double beta : {0.5, 1.0, 2.0, 5.0, 10.0}) {
      const double exact = rectangle_pitch(k, beta, {1e-14, 10});
      EXPECT_LT(relative_error(rectangle_pitch(k, beta, {1e-9, 8}), exact), 1e-9)
          << "k = " << k << ", beta = " << beta;
    }
    const auto fast = LimitSurface::rectangle(k, 1.0, {1e-8, 8}).curve(CorAxis::x, 256);
    const auto exact = LimitSurface::rectangle(k, 1.0, {1e-14, 10}).curve(CorAxis::x, 256);
    // The end points are exact zeros by construction (ft at d = 0) or by symmetry (mz at
    // d = inf, rounding noise ~1e-17): compare them absolutely, the rest relatively.
    EXPECT_EQ(fast.front().ft, 0.0);
    EXPECT_LT(std::abs(fast.back().mz), 1e-15);
    for (std::size_t i = 1; i + 1 < fast.size(); ++i) {
      EXPECT_LE(std::abs(fast[i].ft - exact[i].ft), 1e-8 * exact[i].ft) << i;
      EXPECT_LE(std::abs(fast[i].mz - exact[i].mz), 1e-8 * exact[i].mz) << i;
    }
  }
}

// ---- Geometry of the curve ----------------------------------------------------------------

TEST(BoundaryCurve, EndsAtPureRotationAndPureTranslation) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const LimitSurface surface = LimitSurface::for_shape(shape, 2.0, 1.0);
    const auto curve = surface.curve(CorAxis::x, 17);
    // Pure rotation: no net force, the full moment lambda.
    EXPECT_EQ(curve.front().d, 0.0);
    EXPECT_NEAR(curve.front().ft, 0.0, 1e-15);
    EXPECT_NEAR(curve.front().mz, surface.pitch(), 1e-15);
    // The COR at the centre computed as a COR, not by definition, agrees.
    EXPECT_NEAR(surface.point(CorAxis::x, 0.0).mz, surface.pitch(), 1e-12);
    // Pure translation: f_t = mu N exactly, no moment (the profile integrates to N).
    EXPECT_TRUE(std::isinf(curve.back().d));
    EXPECT_NEAR(curve.back().ft, 1.0, 1e-12);
    EXPECT_NEAR(curve.back().mz, 0.0, 1e-12);
    // Far away the curve tends to translation continuously.
    const CurvePoint far = surface.point(CorAxis::x, 1e6);
    EXPECT_NEAR(far.ft, 1.0, 1e-9);
    EXPECT_NEAR(far.mz, 0.0, 1e-5);
  }
}

TEST(BoundaryCurve, IsSymmetricAndScaleFree) {
  const LimitSurface surface = LimitSurface::rectangle(4.0, 2.0);
  for (double d : {0.3, 1.1, 2.5, 7.0}) {
    // Mirror: the COR on the other side reverses the force and keeps the moment.
    const CurvePoint p = surface.point(CorAxis::x, d);
    const CurvePoint q = surface.point(CorAxis::x, -d);
    EXPECT_NEAR(q.ft, -p.ft, 1e-13);
    EXPECT_NEAR(q.mz, p.mz, 1e-13);
    // A twist and any positive multiple give the same wrench; the opposite twist the opposite.
    const Wrench w1 = surface.wrench({0.0, -d, 1.0});
    const Wrench w2 = surface.wrench({0.0, -3.0 * d, 3.0});
    const Wrench w3 = surface.wrench({0.0, d, -1.0});
    EXPECT_NEAR(w1.fy, w2.fy, 1e-13);
    EXPECT_NEAR(w1.mz, w2.mz, 1e-13);
    EXPECT_NEAR(w1.fy, -w3.fy, 1e-13);
    EXPECT_NEAR(w1.mz, -w3.mz, 1e-13);
  }
}

TEST(BoundaryCurve, DiscIsRotationallySymmetric) {
  const LimitSurface disc = LimitSurface::disc(3.0);
  const Wrench on_axis = disc.wrench_at_cor(0.7, 0.0);
  const double angle = 0.9;
  const Wrench turned = disc.wrench_at_cor(0.7 * std::cos(angle), 0.7 * std::sin(angle));
  EXPECT_NEAR(turned.fx, std::cos(angle) * on_axis.fx - std::sin(angle) * on_axis.fy, 1e-13);
  EXPECT_NEAR(turned.fy, std::sin(angle) * on_axis.fx + std::cos(angle) * on_axis.fy, 1e-13);
  EXPECT_NEAR(turned.mz, on_axis.mz, 1e-13);
  // The far-field twist form (COR 10 radii away) and the elliptic near field agree across the
  // switch: continuity at |c| = 4 to 1e-9 over a step of 1e-9.
  const CurvePoint inside = disc.point(CorAxis::x, 4.0 - 1e-9);
  const CurvePoint outside = disc.point(CorAxis::x, 4.0 + 1e-9);
  EXPECT_NEAR(inside.ft, outside.ft, 1e-9);
  EXPECT_NEAR(inside.mz, outside.mz, 1e-9);
}

TEST(BoundaryCurve, IsConvexAndMonotone) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (CorAxis axis : {CorAxis::x, CorAxis::y}) {
      const auto curve = LimitSurface::for_shape(shape, 2.0, 2.0).curve(axis, 129);
      for (std::size_t i = 1; i < curve.size(); ++i) {
        EXPECT_GT(curve[i].ft, curve[i - 1].ft);  // force grows as the COR moves out
        EXPECT_LT(curve[i].mz, curve[i - 1].mz);  // and the moment falls
      }
      for (std::size_t i = 1; i + 1 < curve.size(); ++i) {
        // Turning clockwise at every point: cross product of successive chords negative.
        const double ax = curve[i].ft - curve[i - 1].ft, ay = curve[i].mz - curve[i - 1].mz;
        const double bx = curve[i + 1].ft - curve[i].ft, by = curve[i + 1].mz - curve[i].mz;
        EXPECT_LT(ax * by - ay * bx, 0.0) << "point " << i;
      }
    }
  }
}

TEST(BoundaryCurve, TwistIsNormalToTheCurve) {
  // Maximum dissipation (docs/model.md section 6): the twist (d, 1) for a COR at d is normal to the
  // curve in the (f_t, m_z) plane. Checked with a centred difference of the curve itself.
  const LimitSurface surface = LimitSurface::rectangle(2.0, 1.0, {1e-13, 10});
  for (double d : {0.2, 0.8, 1.5, 3.0}) {
    const double h = 1e-4 * d;
    const CurvePoint a = surface.point(CorAxis::x, d - h);
    const CurvePoint b = surface.point(CorAxis::x, d + h);
    const double tangent_ft = b.ft - a.ft, tangent_mz = b.mz - a.mz;
    const double cosine = (tangent_ft * d + tangent_mz * 1.0) /
                          (std::hypot(tangent_ft, tangent_mz) * std::hypot(d, 1.0));
    EXPECT_NEAR(cosine, 0.0, 1e-6) << "d = " << d;  // O(h^2) of the centred difference
  }
}

// ---- Anisotropy of the rectangle ----------------------------------------------------------

TEST(Anisotropy, RectangleDiffersAlongAndAcrossItsAxis) {
  const LimitSurface surface = LimitSurface::rectangle(2.0, 2.0);
  const CurveSummary along = surface.summary(CorAxis::x);
  const CurveSummary across = surface.summary(CorAxis::y);
  EXPECT_DOUBLE_EQ(along.lambda, across.lambda);  // the same COR at the centre
  EXPECT_GT(std::abs(along.area_ni - across.area_ni), 1e-2 * along.area_ni);
  const CurvePoint x = surface.point(CorAxis::x, 1.0);
  const CurvePoint y = surface.point(CorAxis::y, 1.0);
  EXPECT_GT(std::abs(x.mz - y.mz), 1e-2);
}

TEST(Anisotropy, UniformRectangleTurnedByAQuarterIsTheInverseAspect) {
  // With uniform pressure the (beta, 1) patch turned by 90 degrees is the (1/beta, 1) patch in
  // units of a' = beta a: the y-axis curve of one is the x-axis curve of the other, with
  // d' = d / beta and moments scaled by beta.
  const double beta = 2.5;
  const LimitSurface patch = LimitSurface::rectangle(kInf, beta);
  const LimitSurface turned = LimitSurface::rectangle(kInf, 1.0 / beta);
  for (double d : {0.0, 0.4, 1.0, 2.0, 6.0}) {
    const CurvePoint across = patch.point(CorAxis::y, d);
    const CurvePoint along = turned.point(CorAxis::x, d / beta);
    EXPECT_NEAR(across.ft, along.ft, 1e-9);
    EXPECT_NEAR(across.mz, beta * along.mz, 1e-9);
  }
}

TEST(Anisotropy, SquareUniformPatchIsIsotropicOnTheAxes) {
  const LimitSurface square = LimitSurface::rectangle(kInf, 1.0);
  for (double d : {0.3, 1.0, 3.0}) {
    EXPECT_NEAR(square.point(CorAxis::x, d).ft, square.point(CorAxis::y, d).ft, 1e-10);
    EXPECT_NEAR(square.point(CorAxis::x, d).mz, square.point(CorAxis::y, d).mz, 1e-10);
  }
}

// ---- Ellipse, areas, gap --------------------------------------------------------------------

TEST(EllipticalApproximation, AreasAndGapAgreeWithADenseCurve) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    const LimitSurface surface = LimitSurface::for_shape(shape, 4.0, 1.0);
    const CurveSummary summary = surface.summary(CorAxis::x);
    EXPECT_NEAR(summary.area_ellipse, kPi * summary.lambda / 4.0, 1e-15);
    // Independent area: the trapezoidal rule on a dense curve (error ~ 1/n^2, < 1e-5 here).
    const auto curve = surface.curve(CorAxis::x, 2049);
    double area = 0.0;
    double largest_gap = 0.0;
    for (std::size_t i = 1; i < curve.size(); ++i)
      area += 0.5 * (curve[i].mz + curve[i - 1].mz) * (curve[i].ft - curve[i - 1].ft);
    for (const CurvePoint& p : curve) {
      const double gap = 100.0 * (std::hypot(p.ft, p.mz / summary.lambda) - 1.0);
      if (std::abs(gap) > std::abs(largest_gap)) largest_gap = gap;
    }
    EXPECT_NEAR(summary.area_ni, area, 1e-5);
    EXPECT_LT(summary.area_ni, summary.area_ellipse);  // the curve lies inside its ellipse
    // The refined gap is at least the sampled one and within the sampling error of it.
    EXPECT_GE(std::abs(summary.max_radial_gap_pct), std::abs(largest_gap) - 1e-12);
    EXPECT_NEAR(summary.max_radial_gap_pct, largest_gap, 1e-4);
    EXPECT_LT(summary.max_radial_gap_pct, 0.0);
  }
}

TEST(EllipticalApproximation, MomentOnTheEllipse) {
  EXPECT_DOUBLE_EQ(ellipse_moment(0.7, 0.0), 0.7);
  EXPECT_DOUBLE_EQ(ellipse_moment(0.7, 1.0), 0.0);
  EXPECT_NEAR(ellipse_moment(0.7, 0.6), 0.7 * 0.8, 1e-15);
}

// ---- Bad input ---------------------------------------------------------------------------

TEST(LimitSurfaceInput, RefusesBadParametersByName) {
  using ::testing::HasSubstr;
  auto message_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(0.0, 1.0); }), HasSubstr("k:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(std::nan(""), 1.0); }), HasSubstr("k:"));
  EXPECT_THAT(message_of([] { LimitSurface::disc(-2.0); }), HasSubstr("k:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(2.0, 0.0); }), HasSubstr("beta:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(2.0, -1.0); }), HasSubstr("beta:"));
  // Outside the supported ranges (fingertip_shape.hpp) a clear refusal, not a failed integral.
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(0.05, 1.0); }), HasSubstr("k:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(2.0, 1e4); }), HasSubstr("beta:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(2.0, 1e-300); }), HasSubstr("beta:"));
  EXPECT_THAT(message_of([] { LimitSurface::rectangle(2.0, 1.0, {0.0, 8}); }),
              HasSubstr("tolerance"));
  const LimitSurface surface = LimitSurface::rectangle(2.0, 1.0);
  EXPECT_THAT(message_of([&] { surface.wrench({0.0, 0.0, 0.0}); }), HasSubstr("twist"));
  EXPECT_THAT(message_of([&] { surface.point(CorAxis::x, std::nan("")); }), HasSubstr("cor"));
  EXPECT_THAT(message_of([&] { surface.curve(CorAxis::x, 1); }), HasSubstr("points"));
}

}  // namespace
}  // namespace softfinger::models
