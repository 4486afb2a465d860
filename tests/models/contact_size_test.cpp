// Contact size a = c N^gamma (docs/model.md section 3, paper Eq. 2).
#include "softfinger/models/contact_size.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace softfinger::models {
namespace {

using ::testing::HasSubstr;

// The project's default silicone fingertip: R = 10 mm, E = 1 MPa, nu = 0.5, L_f = 20 mm.
constexpr double kRadius = 0.010, kModulus = 1.0e6, kPoisson = 0.5, kLength = 0.020;

TEST(ContactSize, HertzHemisphereMatchesTheClosedForm) {
  const ContactSizeLaw law = ContactSizeLaw::hertz_hemisphere(kRadius, kModulus, kPoisson);
  const double e_star = kModulus / (1.0 - kPoisson * kPoisson);
  for (double force : {0.5, 1.0, 5.0, 20.0}) {
    // a = (3 N R / (4 E*))^(1/3); 1e-14 relative: pow against cbrt rounding.
    EXPECT_NEAR(law.half_width(force), std::cbrt(3.0 * force * kRadius / (4.0 * e_star)),
                1e-14 * law.half_width(force));
  }
  EXPECT_DOUBLE_EQ(law.gamma, 1.0 / 3.0);
  // 1 N on the default tip gives a contact radius of about 1.8 mm: a sanity check of units.
  EXPECT_NEAR(law.half_width(1.0), 1.775e-3, 1e-5);
}

TEST(ContactSize, HertzHemicylinderMatchesTheClosedForm) {
  const ContactSizeLaw law =
      ContactSizeLaw::hertz_hemicylinder(kRadius, kModulus, kPoisson, kLength);
  const double e_star = kModulus / (1.0 - kPoisson * kPoisson);
  for (double force : {0.5, 1.0, 5.0, 20.0}) {
    const double expected = std::sqrt(4.0 * force * kRadius / (std::numbers::pi * kLength * e_star));
    EXPECT_NEAR(law.half_width(force), expected, 1e-14 * expected);
  }
  EXPECT_DOUBLE_EQ(law.gamma, 0.5);
}

TEST(ContactSize, InverseRecoversTheForce) {
  const ContactSizeLaw law = ContactSizeLaw::from_fit(FingertipShape::hemisphere, 3.49e-3, 0.2569);
  for (double force : {0.01, 0.5, 1.0, 20.0, 1000.0})
    EXPECT_NEAR(law.normal_force(law.half_width(force)), force, 1e-12 * force);
  EXPECT_DOUBLE_EQ(law.half_width(0.0), 0.0);
  EXPECT_DOUBLE_EQ(law.half_width(1.0), 3.49e-3);  // c is a at 1 N by definition
}

TEST(ContactSize, RefusesExponentsOutsideTheShapesRange) {
  EXPECT_NO_THROW(ContactSizeLaw::from_fit(FingertipShape::hemicylinder, 1e-3, 0.5));
  EXPECT_NO_THROW(ContactSizeLaw::from_fit(FingertipShape::hemisphere, 1e-3, 1.0 / 3.0));
  try {
    ContactSizeLaw::from_fit(FingertipShape::hemisphere, 1e-3, 0.4);
    FAIL() << "gamma = 0.4 accepted for a hemisphere";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gamma"));
    EXPECT_THAT(e.what(), HasSubstr("1/3"));
  }
  EXPECT_THROW(ContactSizeLaw::from_fit(FingertipShape::hemicylinder, 1e-3, 0.51),
               std::invalid_argument);
  EXPECT_THROW(ContactSizeLaw::from_fit(FingertipShape::hemicylinder, 1e-3, 0.0),
               std::invalid_argument);
  EXPECT_THROW(ContactSizeLaw::from_fit(FingertipShape::hemicylinder, -1e-3, 0.5),
               std::invalid_argument);
}

TEST(ContactSize, RefusesBadMaterialsAndForcesWithTheirNames) {
  auto message_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(message_of([] { ContactSizeLaw::hertz_hemisphere(-0.01, 1e6, 0.5); }),
              HasSubstr("radius"));
  EXPECT_THAT(message_of([] { ContactSizeLaw::hertz_hemisphere(0.01, 0.0, 0.5); }),
              HasSubstr("modulus"));
  EXPECT_THAT(message_of([] { ContactSizeLaw::hertz_hemisphere(0.01, 1e6, 0.7); }),
              HasSubstr("poisson"));
  EXPECT_THAT(message_of([] { ContactSizeLaw::hertz_hemicylinder(0.01, 1e6, 0.5, 0.0); }),
              HasSubstr("length"));
  const ContactSizeLaw law = ContactSizeLaw::hertz_hemisphere(kRadius, kModulus, kPoisson);
  EXPECT_THAT(message_of([&] { law.half_width(-1.0); }), HasSubstr("force"));
  EXPECT_THAT(message_of([&] { law.half_width(std::nan("")); }), HasSubstr("force"));
}

TEST(FingertipShape, ParsesNamesAndRefusesOthers) {
  EXPECT_EQ(parse_fingertip_shape("hemicylinder"), FingertipShape::hemicylinder);
  EXPECT_EQ(parse_fingertip_shape("hemisphere"), FingertipShape::hemisphere);
  EXPECT_EQ(to_string(FingertipShape::hemisphere), "hemisphere");
  try {
    parse_fingertip_shape("cube");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("shape"));
    EXPECT_THAT(e.what(), HasSubstr("cube"));
  }
}

}  // namespace
}  // namespace softfinger::models
