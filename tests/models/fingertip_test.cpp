// Fingertip descriptions: defaults, contact-size law, and refusal of invalid input.
#include "softfinger/models/fingertip.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace softfinger::models {
namespace {


// The message must name the field so that a URDF or CLI user knows what to fix.
void expect_refused(const FingertipDescription& f, const std::string& field) {
  try {
    validate(f);
    FAIL() << "accepted an invalid " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Fingertip, DefaultsAreTheProjectFingertip) {
  const FingertipDescription f;
  EXPECT_NO_THROW(validate(f));
  const ContactSizeLaw law = contact_size_law(f);
  // docs/model.md section 3: hemicylinder line contact c = sqrt(4 R / (pi L E*)), gamma = 1/2.
  const double e_star = 1.0e6 / (1.0 - 0.25);
  EXPECT_NEAR(law.c, std::sqrt(4.0 * 0.01 / (std::numbers::pi * 0.02 * e_star)), 1e-15);
  EXPECT_EQ(law.gamma, 0.5);
}

TEST(Fingertip, HertzHemisphere) {
  FingertipDescription f;
  f.shape = FingertipShape::hemisphere;
  const ContactSizeLaw law = contact_size_law(f);
  const double e_star = 1.0e6 / (1.0 - 0.25);
  EXPECT_NEAR(law.c, std::cbrt(3.0 * 0.01 / (4.0 * e_star)), 1e-15);
  EXPECT_NEAR(law.gamma, 1.0 / 3.0, 1e-15);
}

TEST(Fingertip, MeasuredFit) {
  FingertipDescription f;
  f.shape = FingertipShape::hemisphere;
  f.contact_size = ContactSizeSpec::fit(3.49e-3, 0.2569);  // docs/model.md section 3, silicone tip
  const ContactSizeLaw law = contact_size_law(f);
  EXPECT_EQ(law.c, 3.49e-3);
  EXPECT_EQ(law.gamma, 0.2569);
}

TEST(Fingertip, AxisIsNormalised) {
  FingertipDescription f;
  f.axis = {0.0, 3.0, 4.0};
  const auto a = unit_axis(f);
  EXPECT_NEAR(a[1], 0.6, 1e-15);
  EXPECT_NEAR(a[2], 0.8, 1e-15);
}

TEST(Fingertip, RefusesInvalidDescriptions) {
  FingertipDescription f;
  f.name = "thumb";
  auto bad = f;
  bad.radius = -0.01;
  expect_refused(bad, "thumb.radius");
  bad = f;
  bad.k = 0.0;
  expect_refused(bad, "thumb.k");
  bad.k = -2.0;
  expect_refused(bad, "thumb.k");
  bad.k = 0.05;  // the integration's limit (fingertip_shape.hpp): one rule in every layer
  expect_refused(bad, "thumb.k");
  bad = f;
  bad.mu = -0.1;
  expect_refused(bad, "thumb.mu");
  bad = f;
  bad.mu = std::numeric_limits<double>::quiet_NaN();
  expect_refused(bad, "thumb.mu");
  bad = f;
  bad.mu = 1e9;  // beyond any material (0 <= mu <= 10)
  expect_refused(bad, "thumb.mu");
  bad = f;
  bad.mu = 10.0;  // the largest accepted
  EXPECT_NO_THROW(models::validate(bad));
  bad = f;
  bad.length = 0.0;
  expect_refused(bad, "thumb.length");
  bad = f;
  bad.axis = {0.0, 0.0, 0.0};
  expect_refused(bad, "thumb.axis");
  bad = f;
  bad.contact_size = ContactSizeSpec::hertz(-1.0, 0.5);
  expect_refused(bad, "thumb.E");
  bad = f;
  bad.contact_size = ContactSizeSpec::hertz(1e6, 0.6);
  expect_refused(bad, "thumb.nu");
  bad = f;
  bad.contact_size = ContactSizeSpec::fit(0.0, 0.5);
  expect_refused(bad, "thumb.c");
}

TEST(Fingertip, GammaRangeDependsOnShape) {
  FingertipDescription cylinder;
  cylinder.contact_size = ContactSizeSpec::fit(1e-3, 0.5);
  EXPECT_NO_THROW(validate(cylinder));  // 1/2 is the line-contact limit (docs/model.md section 3)
  cylinder.contact_size.gamma = 0.5001;
  expect_refused(cylinder, "fingertip.gamma");
  cylinder.contact_size.gamma = 0.0;
  expect_refused(cylinder, "fingertip.gamma");

  FingertipDescription sphere;
  sphere.shape = FingertipShape::hemisphere;
  sphere.contact_size = ContactSizeSpec::fit(1e-3, 1.0 / 3.0);
  EXPECT_NO_THROW(validate(sphere));
  sphere.contact_size.gamma = 0.4;  // fine for a hemicylinder, not for a hemisphere
  expect_refused(sphere, "fingertip.gamma");
}

}  // namespace
}  // namespace softfinger::models
