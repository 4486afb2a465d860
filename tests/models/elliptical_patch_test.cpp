// Elliptical patches (models/elliptical_patch): the pressure profile and its C_k, lambda(k, b/a)
// against two independent references (the closed form of docs/model.md section 8 and a
// brute-force Cartesian quadrature), the disc as b/a = 1, and the wrench for CORs anywhere.
#include "softfinger/models/elliptical_patch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "models/reference_quadrature.hpp"
#include "softfinger/models/pressure_profile.hpp"

namespace softfinger::models {
namespace {

using test::adaptive_simpson;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The profile written again from its definition, (1 - rho^k)^(1/k), not the library's code.
double profile(double k, double rho) {
  if (rho >= 1.0) return 0.0;
  if (std::isinf(k)) return 1.0;
  return std::pow(1.0 - std::pow(rho, k), 1.0 / k);
}

// Brute force over the ellipse x^2 + (y/e)^2 <= 1 (units of a) in Cartesian coordinates:
// y = e sin(s), x = X(y) sin(t) with X = cos(s), which takes the profile's infinite slope off
// the ends of both intervals. The integrand gets (x, y, w); s and t are split at the COR's
// coordinates, where the integrand is not smooth. Absolute tolerance, of the order of 1.
template <class F>
double cartesian_integral(double k, double e, F&& f, double cx, double cy, double tolerance) {
  auto inner = [&](double s) {
    const double y = e * std::sin(s);
    const double half_chord = std::cos(s);
    auto along_x = [&](double t) {
      const double x = half_chord * std::sin(t);
      const double rho = std::hypot(x, y / e);
      return f(x, y, profile(k, rho)) * half_chord * std::cos(t);
    };
    double sum = 0.0;
    const bool split = std::abs(cx) < half_chord;
    const double t_c = split ? std::asin(cx / half_chord) : 0.0;
    if (split) {
      sum += adaptive_simpson(along_x, -kPi / 2, t_c, tolerance);
      sum += adaptive_simpson(along_x, t_c, kPi / 2, tolerance);
    } else {
      sum += adaptive_simpson(along_x, -kPi / 2, kPi / 2, tolerance);
    }
    return sum * e * std::cos(s);
  };
  if (std::abs(cy) < e) {
    const double s_c = std::asin(cy / e);
    return adaptive_simpson(inner, -kPi / 2, s_c, tolerance) +
           adaptive_simpson(inner, s_c, kPi / 2, tolerance);
  }
  return adaptive_simpson(inner, -kPi / 2, kPi / 2, tolerance);
}

// The pitch's closed form (docs/model.md section 8): lambda_disc(k) (2/pi) E(m = 1 - (b/a)^2),
// with std::comp_ellint_2 taking the modulus sqrt(m).
double closed_form_pitch(double k, double e) {
  return disc_pitch_closed_form(k) * 2.0 / kPi * std::comp_ellint_2(std::sqrt(1.0 - e * e));
}

TEST(EllipticalPressure, CoefficientIsTheDiscs) {
  for (double k : {0.5, 1.0, 2.0, 3.0, kInf}) {
    EXPECT_EQ(ellipse_pressure_coefficient(k), disc_pressure_coefficient(k)) << "k = " << k;
  }
  EXPECT_DOUBLE_EQ(ellipse_pressure_coefficient(2.0), 1.5);
}

TEST(EllipticalPressure, IntegratesToTheNormalForce) {
  // N = 3 N on an ellipse a = 4 mm, b/a = 0.3: the integral over the patch, in m^2 times Pa.
  const double force = 3.0, a = 4e-3;
  for (double k : {1.0, 2.0, 4.0, kInf}) {
    const EllipticalPressure pressure(k, 0.3);
    // p dA / N with dA = a^2 dx dy (x, y in units of a): dimensionless, of the order of 1.
    auto p = [&](double x, double y, double) {
      return pressure.at(force, a, a * x, a * y) * a * a / force;
    };
    EXPECT_NEAR(cartesian_integral(k, 0.3, p, 0.0, 0.0, 1e-11), 1.0, 1e-8) << "k = " << k;
  }
}

TEST(EllipticalPressure, AspectOneIsTheDisc) {
  const EllipticalPressure ellipse(2.5, 1.0);
  const DiscPressure disc(2.5);
  for (auto [x, y] : {std::pair{0.0, 0.0}, {1e-3, 2e-3}, {-3e-3, 1e-3}}) {
    EXPECT_DOUBLE_EQ(ellipse.at(2.0, 4e-3, x, y), disc.at(2.0, 4e-3, x, y));
  }
  EXPECT_EQ(EllipticalPressure(2.0, 0.5).at(1.0, 1.0, 0.0, 0.51), 0.0);  // outside b = 0.5
}

TEST(EllipsePitch, AgreesWithTheClosedForm) {
  double worst = 0.0;
  for (double k : {1.0, 1.5, 2.0, 4.0, 50.0, kInf}) {
    for (double e : {1e-4, 1e-3, 0.05, 0.3, 0.63, 0.9, 0.999, 1.0}) {
      const double error = std::abs(ellipse_pitch(k, e) / closed_form_pitch(k, e) - 1.0);
      worst = std::max(worst, error);
      EXPECT_LT(error, 1e-10) << "k = " << k << ", b/a = " << e;
    }
  }
  std::printf("pitch against the closed form: worst relative error %.3g\n", worst);
}

TEST(EllipsePitch, AgreesWithBruteForceCartesianQuadrature) {
  for (auto [k, e] : {std::pair{2.0, 0.5}, {4.0, 0.2}, {1.0, 0.8}}) {
    // m_z / (a mu N) = C_k / (pi e) int w |q| dA, q in units of a (p = C_k N / (pi a b) w).
    auto moment = [](double x, double y, double w) { return w * std::hypot(x, y); };
    const double brute = disc_pressure_coefficient(k) / (kPi * e) *
                         cartesian_integral(k, e, moment, 0.0, 0.0, 1e-12);
    const double error = std::abs(ellipse_pitch(k, e) / brute - 1.0);
    std::printf("k = %g, b/a = %g: lambda %.12f, brute force off by %.3g\n", k, e,
                ellipse_pitch(k, e), error);
    EXPECT_LT(error, 2e-12) << "k = " << k << ", b/a = " << e;  // measured at most 4.3e-13
  }
}

TEST(EllipsePitch, AspectOneIsTheDiscExactly) {
  for (double k : {1.0, 2.0, 3.7, kInf}) {
    EXPECT_NEAR(ellipse_pitch(k, 1.0) / disc_pitch(k), 1.0, 1e-14) << "k = " << k;
  }
  EXPECT_NEAR(ellipse_pitch(2.0, 1.0), 3.0 * kPi / 16.0, 1e-10);
}

TEST(EllipsePitch, ConvergedAtTheDefaultTolerance) {
  // The default 1e-10 against a run two decades tighter: the quadrature has converged.
  QuadratureOptions tight;
  tight.tolerance = 1e-12;
  tight.max_level = 10;
  for (auto [k, e] : {std::pair{2.0, 0.63}, {1.5, 0.01}, {kInf, 0.3}}) {
    EXPECT_NEAR(ellipse_pitch(k, e) / ellipse_pitch(k, e, tight), 1.0, 1e-10);
  }
}

TEST(EllipsePitch, FallsWithTheAspectTowardsTwoOverPiOfTheDisc) {
  double previous = ellipse_pitch(2.0, 1.0);
  for (double e : {0.8, 0.5, 0.2, 0.01}) {
    const double lambda = ellipse_pitch(2.0, e);
    EXPECT_LT(lambda, previous) << "b/a = " << e;
    previous = lambda;
  }
  EXPECT_NEAR(ellipse_pitch(2.0, 1e-6) / (disc_pitch(2.0) * 2.0 / kPi), 1.0, 1e-9);
}

// The general integration (COR anywhere, phi split at the slowest points) against the disc's
// closed-form elliptic-integral path: a different code path for the same patch.
TEST(EllipticalLimitSurface, AspectOneMatchesTheDiscForCorsAnywhere) {
  double worst = 0.0;
  for (double k : {1.0, 2.0, kInf}) {
    const EllipticalLimitSurface ellipse(k, 1.0);
    const LimitSurface disc = LimitSurface::disc(k);
    for (auto [cx, cy] : {std::pair{0.0, 0.0}, {0.3, 0.0}, {0.4, -0.7}, {1.0, 0.0}, {1.3, 0.9}, {6.0, 2.0}}) {
      const Wrench e = ellipse.wrench_at_cor(cx, cy);
      const Wrench d = disc.wrench_at_cor(cx, cy);
      for (double difference : {e.fx - d.fx, e.fy - d.fy, e.mz - d.mz}) {
        worst = std::max(worst, std::abs(difference));
        // Measured at most 8.4e-13: both paths converge to 1e-10 relative and agree far better.
        EXPECT_LT(std::abs(difference), 3e-12) << "k " << k << " COR " << cx << ", " << cy;
      }
    }
  }
  std::printf("b/a = 1 against the disc's closed-form path: worst difference %.3g\n", worst);
}

TEST(EllipticalLimitSurface, CentreCorGivesThePitch) {
  for (auto [k, e] : {std::pair{2.0, 0.5}, {4.0, 0.05}, {1.0, 0.9}}) {
    const EllipticalLimitSurface surface(k, e);
    const Wrench w = surface.wrench_at_cor(0.0, 0.0);
    EXPECT_NEAR(w.mz, surface.pitch(), 1e-9) << "k " << k << " b/a " << e;
    EXPECT_NEAR(w.fx, 0.0, 1e-12);
    EXPECT_NEAR(w.fy, 0.0, 1e-12);
  }
}

TEST(EllipticalLimitSurface, OffAxisCorsAgreeWithBruteForce) {
  const double k = 2.0, e = 0.5;
  const EllipticalLimitSurface surface(k, e);
  const double scale = ellipse_pressure_coefficient(k) / (kPi * e);
  for (const std::pair<double, double>& cor : {std::pair{0.35, 0.2}, {-0.8, 0.4}, {1.5, -0.3}}) {
    const double cx = cor.first, cy = cor.second;  // plain names: clang 14 cannot capture bindings
    const Wrench w = surface.wrench_at_cor(cx, cy);
    auto component = [&](int i) {
      auto f = [&](double x, double y, double p) {
        const double vx = -(y - cy), vy = x - cx;  // omega = +1 about (cx, cy)
        const double speed = std::hypot(vx, vy);
        if (speed == 0.0) return 0.0;
        const double v[3] = {vx, vy, x * vy - y * vx};
        return p * v[i] / speed;
      };
      return scale * cartesian_integral(k, e, f, cx, cy, 1e-10);
    };
    const double fx = component(0), fy = component(1), mz = component(2);
    std::printf("COR (%g, %g): wrench (%.9f, %.9f, %.9f), brute force off by %.2g %.2g %.2g\n", cx,
                cy, w.fx, w.fy, w.mz, w.fx - fx, w.fy - fy, w.mz - mz);
    // Measured at most 8.7e-11, most of it the brute force's own (its tolerance is 1e-10).
    EXPECT_NEAR(w.fx, fx, 3e-10) << cx << ", " << cy;
    EXPECT_NEAR(w.fy, fy, 3e-10) << cx << ", " << cy;
    EXPECT_NEAR(w.mz, mz, 3e-10) << cx << ", " << cy;
  }
}

// Thin ellipses: the points either side of the line x = c_x move in opposite directions, so the
// integrand has a near-step along the whole line and, inside the ellipse's evolute (which for a
// thin one reaches far beyond the patch), two close minima of the speed on each rho-ellipse.
// The default tolerance against a run two decades tighter, for CORs on and next to that line.
TEST(EllipticalLimitSurface, ThinEllipsesConvergeForCorsNearThePatch) {
  QuadratureOptions tight;
  tight.tolerance = 1e-12;
  tight.max_level = 10;
  double worst = 0.0;
  for (double e : {1e-3, 0.01, 0.1}) {
    const EllipticalLimitSurface surface(2.0, e), reference(2.0, e, tight);
    for (auto [cx, cy_over_b] : {std::pair{0.2, 0.0}, {0.2, 0.5}, {0.2, 1.0001}, {0.0, 2.0}, {0.999, 0.0}}) {
      const Wrench w = surface.wrench_at_cor(cx, cy_over_b * e);
      const Wrench r = reference.wrench_at_cor(cx, cy_over_b * e);
      const double scale = std::sqrt(r.fx * r.fx + r.fy * r.fy + r.mz * r.mz);
      for (double difference : {w.fx - r.fx, w.fy - r.fy, w.mz - r.mz}) {
        worst = std::max(worst, std::abs(difference) / scale);
      }
    }
  }
  std::printf("thin ellipses, default against tight tolerance: worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-11);  // measured 2.7e-12
}

TEST(EllipticalLimitSurface, ThinEllipseAgreesWithBruteForce) {
  const double k = 2.0, e = 0.05;
  const EllipticalLimitSurface surface(k, e);
  const double scale = ellipse_pressure_coefficient(k) / (kPi * e);
  const double cx = 0.2, cy = 0.03;
  const Wrench w = surface.wrench_at_cor(cx, cy);
  auto component = [&](int i) {
    auto f = [&](double x, double y, double p) {
      const double vx = -(y - cy), vy = x - cx;
      const double speed = std::hypot(vx, vy);
      if (speed == 0.0) return 0.0;
      const double v[3] = {vx, vy, x * vy - y * vx};
      return p * v[i] / speed;
    };
    return scale * cartesian_integral(k, e, f, cx, cy, 1e-11);
  };
  const double fx = component(0), fy = component(1), mz = component(2);
  std::printf("b/a = 0.05, COR (0.2, 0.03): brute force off by %.2g %.2g %.2g\n", w.fx - fx,
              w.fy - fy, w.mz - mz);
  EXPECT_NEAR(w.fx, fx, 5e-11);  // measured at most 1.3e-11
  EXPECT_NEAR(w.fy, fy, 5e-11);
  EXPECT_NEAR(w.mz, mz, 5e-11);
}

TEST(EllipticalLimitSurface, TranslationCarriesTheWholeFrictionForce) {
  const EllipticalLimitSurface surface(2.0, 0.3);
  for (auto [vx, vy] : {std::pair{1.0, 0.0}, {0.0, -2.0}, {0.6, 0.8}}) {
    const Wrench w = surface.wrench(Twist{vx, vy, 0.0});
    const double speed = std::hypot(vx, vy);
    EXPECT_NEAR(w.fx, vx / speed, 1e-10);
    EXPECT_NEAR(w.fy, vy / speed, 1e-10);
    EXPECT_NEAR(w.mz, 0.0, 1e-12);
  }
}

TEST(EllipticalLimitSurface, ThinEllipseAlongItsMinorAxisIsDissipative) {
  // A COR just outside the minor axis's end and one on the major axis inside: the power
  // f . v + m omega of the wrench is positive for every sliding twist (Coulomb friction).
  const EllipticalLimitSurface surface(2.0, 0.05);
  for (const Twist& t : {Twist{0.051, 0.0, 1.0}, Twist{0.0, -0.5, 1.0}, Twist{0.3, -0.1, -2.0}}) {
    const Wrench w = surface.wrench(t);
    EXPECT_GT(w.fx * t.vx + w.fy * t.vy + w.mz * t.omega, 0.0);
  }
}

TEST(EllipticalLimitSurface, CurveRunsFromThePitchToTranslation) {
  const EllipticalLimitSurface surface(2.0, 0.6);
  for (CorAxis axis : {CorAxis::x, CorAxis::y}) {
    const auto curve = surface.curve(axis, 9);
    ASSERT_EQ(curve.size(), 9u);
    EXPECT_EQ(curve.front().mz, surface.pitch());
    EXPECT_NEAR(curve.back().ft, 1.0, 1e-10);
    EXPECT_NEAR(curve.back().mz, 0.0, 1e-12);
    for (std::size_t i = 1; i < curve.size(); ++i) {  // f_t rises and m_z falls along it
      EXPECT_GT(curve[i].ft, curve[i - 1].ft);
      EXPECT_LT(curve[i].mz, curve[i - 1].mz);
    }
  }
}

TEST(EllipticalLimitSurface, SummaryAtAspectOneIsTheDiscs) {
  const auto start = std::chrono::steady_clock::now();
  const CurveSummary ellipse = EllipticalLimitSurface(2.0, 1.0).summary(CorAxis::y);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const CurveSummary disc = LimitSurface::disc(2.0).summary(CorAxis::x);
  std::printf("summary of the ellipse: %.2f s (measured, not asserted)\n", seconds);
  EXPECT_NEAR(ellipse.lambda, disc.lambda, 1e-13);
  EXPECT_NEAR(ellipse.area_ni, disc.area_ni, 1e-9);
  EXPECT_NEAR(ellipse.max_radial_gap_pct, disc.max_radial_gap_pct, 1e-6);
}

TEST(EllipticalLimitSurface, RefusesBadInputNamingTheValue) {
  for (double aspect : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN(), kInf}) {
    try {
      EllipticalLimitSurface(2.0, aspect);
      ADD_FAILURE() << "aspect " << aspect << " accepted";
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      std::ostringstream value;
      value << "(got " << aspect << ")";
      EXPECT_NE(message.find("aspect"), std::string::npos) << message;
      EXPECT_NE(message.find(value.str()), std::string::npos) << message;
    }
    EXPECT_THROW(EllipticalPressure(2.0, aspect), std::invalid_argument);
    EXPECT_THROW(ellipse_pitch(2.0, aspect), std::invalid_argument);
  }
  try {
    EllipticalLimitSurface(0.05, 0.5);
    ADD_FAILURE() << "k 0.05 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("k: "), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("0.05"), std::string::npos) << error.what();
  }
  EXPECT_THROW(EllipticalLimitSurface(std::numeric_limits<double>::quiet_NaN(), 0.5),
               std::invalid_argument);
  EXPECT_THROW(EllipticalLimitSurface(2.0, 0.5).wrench(Twist{}), std::invalid_argument);
  EXPECT_THROW(EllipticalLimitSurface(2.0, 0.5).wrench_at_cor(kInf, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
