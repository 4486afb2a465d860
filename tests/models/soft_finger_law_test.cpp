// The soft-finger law: the patch's size, pitch and limits from a fingertip, against formulas
// written out here (Hertz, Eq. 19) and against the integration, for both pitch sources.
#include "softfinger/models/soft_finger_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "softfinger/models/limit_surface.hpp"

namespace softfinger::models {
namespace {

FingertipDescription hemisphere() {
  FingertipDescription f;
  f.shape = FingertipShape::hemisphere;
  return f;
}

TEST(SoftFingerLaw, HemicylinderPatchFromHertzAndTheIntegratedPitch) {
  const FingertipDescription f;  // R 10 mm, L 20 mm, E 1 MPa, nu 0.5, mu 0.8, k 2
  const SoftFingerLaw law(f, PitchSource::integration);
  const double N = 4.0, l = 0.01;
  const PatchLimits p = law.patch(N, l);
  // docs/model.md section 3: line contact a = sqrt(4 N R / (pi L E*)), E* = E / (1 - nu^2).
  const double e_star = 1.0e6 / (1.0 - 0.25);
  const double a = std::sqrt(4.0 * N * 0.01 / (std::numbers::pi * 0.02 * e_star));
  EXPECT_NEAR(p.half_width, a, 1e-15);
  EXPECT_NEAR(p.beta, l / a, 1e-12);
  EXPECT_NEAR(p.beta, 7.2, 0.05);  // the regime docs/model.md section 5 discusses
  const double lambda = rectangle_pitch(2.0, l / a);
  EXPECT_NEAR(p.pitch, lambda, 1e-12 * lambda);
  EXPECT_DOUBLE_EQ(p.force_limit(), 0.8 * N);
  EXPECT_NEAR(p.moment_limit(), lambda * a * 0.8 * N, 1e-12 * p.moment_limit());
}

TEST(SoftFingerLaw, HemispherePatchIgnoresTheLength) {
  const SoftFingerLaw law(hemisphere(), PitchSource::integration);
  const double N = 5.0;
  const PatchLimits p = law.patch(N, 123.0);
  const double e_star = 1.0e6 / (1.0 - 0.25);
  const double a = std::cbrt(3.0 * N * 0.01 / (4.0 * e_star));
  EXPECT_NEAR(p.half_width, a, 1e-15);
  EXPECT_EQ(p.beta, 1.0);
  // k = 2: the disc's closed form 3 pi / 16.
  EXPECT_NEAR(p.pitch, 3.0 * std::numbers::pi / 16.0, 1e-9);
  EXPECT_NEAR(p.moment_limit(), p.pitch * a * 0.8 * N, 1e-15);
}

// The solver's source (the table) and the predictions' (integration) are two ways to the same
// lambda: they must agree to the table's accuracy (1e-6) across the range and beyond it.
TEST(SoftFingerLaw, TableAndIntegrationAgree) {
  const FingertipDescription f;
  const SoftFingerLaw table(f, PitchSource::table), integration(f, PitchSource::integration);
  for (const double beta : {1e-4, 2e-3, 0.07, 1.0, 3.3, 7.2, 40.0, 900.0, 3000.0}) {
    const double expected = integration.pitch(beta);
    EXPECT_NEAR(table.pitch(beta), expected, 1e-6 * expected) << "beta " << beta;
  }
  // Beyond the integrated range: the long-patch asymptote of slope 1/2, for both.
  EXPECT_NEAR(integration.pitch(3000.0) - integration.pitch(2000.0), 500.0, 1e-9);
  EXPECT_EQ(integration.pitch(1e-5), integration.pitch(1e-3));
}

// The logarithmic form the solver uses must be the same law as patch(), and its exponent the
// derivative d ln(lambda a) / d ln N (checked by a central difference of patch()).
TEST(SoftFingerLaw, LogarithmicFormIsTheSameLaw) {
  for (const FingertipDescription& f : {FingertipDescription{}, hemisphere()}) {
    for (const PitchSource source : {PitchSource::table, PitchSource::integration}) {
      const SoftFingerLaw law(f, source);
      for (const double N : {0.05, 1.0, 4.0, 20.0, 300.0}) {
        const double l = 0.01;
        const PatchLimits p = law.patch(N, l);
        double exponent = 0.0;
        const double log_pitch_a = law.log_pitch_times_half_width(std::log(N), std::log(l), &exponent);
        EXPECT_NEAR(std::exp(log_pitch_a), p.pitch * p.half_width, 1e-12 * p.pitch * p.half_width);
        const double h = 1e-4;
        const auto moment_arm = [&](double n) {
          const PatchLimits q = law.patch(n, l);
          return std::log(q.pitch * q.half_width);
        };
        const double derivative = (moment_arm(N * std::exp(h)) - moment_arm(N * std::exp(-h))) / (2.0 * h);
        EXPECT_NEAR(exponent, derivative, 1e-6) << to_string(f.shape) << " N " << N;
      }
    }
  }
}

TEST(SoftFingerLaw, NoNormalForceHoldsNothing) {
  const SoftFingerLaw law(FingertipDescription{});
  const PatchLimits p = law.patch(0.0, 0.01);
  EXPECT_EQ(p.half_width, 0.0);
  EXPECT_EQ(p.beta, 0.0);
  EXPECT_EQ(p.force_limit(), 0.0);
  EXPECT_EQ(p.moment_limit(), 0.0);
  EXPECT_EQ(p.surface.level(0.0, 0.0), 0.0);
  EXPECT_EQ(p.surface.level(1e-9, 0.0), std::numeric_limits<double>::infinity());
}

TEST(EllipticLimitSurface, LevelAndMomentAreEquation19) {
  const EllipticLimitSurface s{2.0, 0.03};
  EXPECT_NEAR(s.level(1.2, 0.012), std::hypot(0.6, 0.4), 1e-15);
  for (const double f : {0.0, 0.5, 1.0, 1.9}) EXPECT_NEAR(s.level(f, s.moment_at(f)), 1.0, 1e-14) << f;
  EXPECT_EQ(s.moment_at(2.0), 0.0);
  EXPECT_EQ(s.moment_at(-2.5), 0.0);
  EXPECT_NEAR(s.moment_at(-1.0), s.moment_at(1.0), 1e-16);
}

void expect_refused(const auto& call, const std::string& named) {
  try {
    call();
    FAIL() << "accepted a bad " << named;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
  }
}

// One rule for a fingertip wherever it comes from: k below 0.1 is refused, and the message names
// the fingertip as well as the field.
TEST(SoftFingerLaw, RefusesBadInputNamingIt) {
  FingertipDescription f;
  f.name = "thumb";
  f.k = 0.05;
  expect_refused([&] { SoftFingerLaw law(f); }, "fingertip thumb.k");
  f.shape = FingertipShape::hemisphere;
  expect_refused([&] { SoftFingerLaw law(f); }, "fingertip thumb.k");
  const SoftFingerLaw law{FingertipDescription{}};
  expect_refused([&] { law.patch(-1.0, 0.01); }, "normal_force");
  expect_refused([&] { law.patch(std::numeric_limits<double>::quiet_NaN(), 0.01); }, "normal_force");
  expect_refused([&] { law.patch(1.0, -0.01); }, "half_length");
}

}  // namespace
}  // namespace softfinger::models
