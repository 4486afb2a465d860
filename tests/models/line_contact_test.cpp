// A tilted hemicylinder's line contact (docs/model.md section 6, "Tilted hemicylinders") against
// the geometric oracle of tests/oracle/tilted_line_oracle.hpp (the rigid cylinder posed in 3-D,
// the load integrated numerically, the height found by bisection; the size law's formulas
// written out there, not the line law's K).
#include "softfinger/models/line_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "oracle/tilted_line_oracle.hpp"
#include "softfinger/models/contact_size.hpp"

namespace softfinger::models {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

FingertipDescription hertz_tip() { return {}; }  // R 10 mm, L 20 mm, E 1 MPa, nu 0.5
FingertipDescription fit_tip() {
  FingertipDescription f;
  f.contact_size = ContactSizeSpec::fit(0.0009, 0.4);  // m = 1.25: not the linear case
  return f;
}

// The oracle's description of the fingertip's line law, from its description's own numbers.
oracle::LineLawOracle oracle_law(const FingertipDescription& tip) {
  oracle::LineLawOracle law{tip.radius, tip.length, tip.contact_size.kind == ContactSizeSpec::Kind::hertz};
  law.e_star = tip.contact_size.modulus / (1.0 - tip.contact_size.poisson * tip.contact_size.poisson);
  law.c = tip.contact_size.c;
  law.gamma = tip.contact_size.gamma;
  return law;
}

void expect_matches_oracle(const FingertipDescription& tip, double N, double tilt_deg, double from, double to) {
  const SoftFingerLaw law(tip, PitchSource::integration);
  const double tilt = tilt_deg * kDegree;
  const LineIndentation got = tilted_line_contact(flat_line_law(law), N, std::sin(tilt), from, to);
  const oracle::TiltedLineOracle expected = oracle::tilted_line_oracle(oracle_law(tip), N, tilt, from, to);
  const auto where = [&] { return testing::Message() << "N " << N << ", tilt " << tilt_deg << " deg"; };
  // Measured: 8e-12 m on from; the depth 9e-16 relative for Hertz's line, 4.6e-10 for the fit
  // (the oracle's Simpson on q ~ delta^1.25, whose derivative is not smooth where it starts).
  EXPECT_NEAR(got.from, expected.from, 3e-11) << where();
  EXPECT_EQ(got.to, to) << where();
  EXPECT_NEAR(got.deepest, expected.deepest, 2e-9 * expected.deepest) << where();
  EXPECT_EQ(got.lifted, expected.from > from + 1e-9) << where();
  // Measured: up to 1.5e-9 m, for the fit just before lift-off (its 8-point Gauss-Legendre on
  // q ~ delta^1.25 with delta near 0 at the shallow end); 1e-15 m for Hertz's.
  EXPECT_NEAR(got.pressure_centre, expected.pressure_centre, 5e-9) << where();
}

TEST(TiltedLineContact, HertzLineAgainstTheGeometryAtTiltsToThirtyDegrees) {
  const FingertipDescription tip = hertz_tip();
  for (const double N : {1.0, 5.0, 20.0})
    for (const double tilt : {0.0, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0})
      expect_matches_oracle(tip, N, tilt, -0.01, 0.01);
}

TEST(TiltedLineContact, FitLineAgainstTheGeometry) {
  const FingertipDescription tip = fit_tip();
  for (const double N : {1.0, 5.0})
    for (const double tilt : {0.0, 0.2, 1.0, 3.0, 15.0, 30.0}) expect_matches_oracle(tip, N, tilt, -0.01, 0.01);
}

TEST(TiltedLineContact, SpanClippedByAnEdge) {
  // The fingertip's first 6 mm overhang the face: the span is [-4 mm, 10 mm].
  for (const double tilt : {0.0, 0.5, 2.0, 10.0}) expect_matches_oracle(hertz_tip(), 5.0, tilt, -0.004, 0.01);
}

// Untilted, the line is the fingertip's law: its indentation is the chord's, a^2 / (2 R).
TEST(TiltedLineContact, LevelLineIsTheFlatFaceLaw) {
  const SoftFingerLaw law(hertz_tip(), PitchSource::integration);
  const double N = 5.0;
  const LineIndentation level = tilted_line_contact(flat_line_law(law), N, 0.0, -0.01, 0.01);
  const double a = law.patch(N, 0.01).half_width;
  EXPECT_EQ(level.from, -0.01);
  EXPECT_EQ(level.to, 0.01);
  EXPECT_FALSE(level.lifted);
  EXPECT_NEAR(level.deepest, a * a / (2.0 * 0.01), 1e-15);
}

// Deeper towards -s is the mirror image.
TEST(TiltedLineContact, NegativeSlopeIsTheMirrorImage) {
  const SoftFingerLaw law(fit_tip(), PitchSource::integration);
  const LineContactLaw line = flat_line_law(law);
  for (const double slope : {1e-4, 0.03, 0.4}) {
    const LineIndentation plus = tilted_line_contact(line, 3.0, slope, -0.01, 0.006);
    const LineIndentation minus = tilted_line_contact(line, 3.0, -slope, -0.006, 0.01);
    EXPECT_DOUBLE_EQ(minus.from, -plus.to);
    EXPECT_DOUBLE_EQ(minus.to, -plus.from);
    EXPECT_DOUBLE_EQ(minus.deepest, plus.deepest);
  }
}

// No threshold: the length in contact is continuous in the tilt, through the tilt at which the
// far end lifts off, and it falls monotonically; steps of 1e-4 degree change it by no more than
// the derivative's bound allows (|dl/dtilt| <= l / tilt there).
TEST(TiltedLineContact, LengthIsContinuousThroughLiftOff) {
  const SoftFingerLaw law(hertz_tip(), PitchSource::integration);
  const LineContactLaw line = flat_line_law(law);
  double previous = 0.02;
  bool lifted = false;
  for (double tilt = 0.5; tilt <= 0.9; tilt += 1e-4) {
    const LineIndentation c = tilted_line_contact(line, 5.0, std::sin(tilt * kDegree), -0.01, 0.01);
    EXPECT_LE(c.length(), previous + 1e-15) << tilt;
    EXPECT_LE(previous - c.length(), 1e-4 / tilt * previous * 1.01) << tilt;
    previous = c.length();
    lifted = lifted || c.lifted;
  }
  EXPECT_TRUE(lifted);  // the range crossed lift-off (0.68 degrees at 5 N)
}

// The load over the contact's shorter length: a = c (N L / L_c)^gamma.
TEST(TiltedLineContact, SizeLawOverThePartInContact) {
  const SoftFingerLaw law(hertz_tip(), PitchSource::integration);
  const LineContactLaw line = flat_line_law(law);
  const double N = 5.0, e_star = 1.0e6 / 0.75;
  const double expected = std::sqrt(4.0 * N * 0.01 / (std::numbers::pi * 0.007 * e_star));
  EXPECT_NEAR(std::exp(log_c_over(line, 0.007) + 0.5 * std::log(N)), expected, 1e-15);
  EXPECT_EQ(log_c_over(line, 0.02), line.log_c);
  EXPECT_EQ(log_c_over(line, 0.05), line.log_c);
}

TEST(TiltedLineContact, BadInputIsRefusedByName) {
  const SoftFingerLaw law(hertz_tip());
  const LineContactLaw line = flat_line_law(law);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message = [&](double N, double slope, double from, double to) {
    try {
      tilted_line_contact(line, N, slope, from, to);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(0.0, 0.1, -0.01, 0.01).find("normal_force"), std::string::npos);
  EXPECT_NE(message(nan, 0.1, -0.01, 0.01).find("normal_force"), std::string::npos);
  EXPECT_NE(message(1.0, 1.0, -0.01, 0.01).find("slope"), std::string::npos);
  EXPECT_NE(message(1.0, nan, -0.01, 0.01).find("slope"), std::string::npos);
  EXPECT_NE(message(1.0, 0.1, 0.01, 0.01).find("span_to"), std::string::npos);
  EXPECT_NE(message(1.0, 0.1, nan, 0.01).find("span"), std::string::npos);
  LineContactLaw bad = line;
  bad.radius = -1.0;
  EXPECT_THROW({ tilted_line_contact(bad, 1.0, 0.1, -0.01, 0.01); }, std::invalid_argument);
  EXPECT_THROW({ log_c_over(line, 0.0); }, std::invalid_argument);
  FingertipDescription sphere;
  sphere.shape = FingertipShape::hemisphere;
  const SoftFingerLaw sphere_law(sphere);
  EXPECT_THROW({ flat_line_law(sphere_law); }, std::invalid_argument);
}

}  // namespace
}  // namespace softfinger::models
