// Hertz contact from both surfaces' curvatures (docs/model.md section 8), each case checked
// against a result computed another way: the closed-form disc and line contacts of section 3,
// Timoshenko and Goodier's printed table of the ellipse coefficients, the surface displacement
// of the Hertz pressure integrated numerically from the Boussinesq kernel, and (loosely) the
// Hamrock-Brewe fits.
#include "softfinger/models/hertz_contact.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "models/reference_quadrature.hpp"
#include "softfinger/models/contact_size.hpp"

namespace softfinger::models {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

// The project's default silicone fingertip (docs/model.md section 3): R = 10 mm, E = 1 MPa,
// nu = 0.5 (E* = 4/3 MPa against a rigid object), hemicylinder length 20 mm.
constexpr double kRadius = 0.010, kLength = 0.020;
const double kEStar = 1.0e6 / 0.75;

HertzGeometry hemisphere_on(PrincipalRadii object, double alpha = 0.0) {
  return {sphere_surface(kRadius), kStraight, object, alpha};
}

HertzGeometry hemicylinder_on(PrincipalRadii object, double alpha) {
  return {cylinder_surface(kRadius), kLength, object, alpha};
}

// --- Independent references --------------------------------------------------------------------

// The combined surface displacement u(x0, y0) of two half-spaces under the Hertz pressure
// p0 sqrt(1 - (x/a)^2 - (y/b)^2), from the Boussinesq kernel u = (1 / (pi E*)) int p / rho dA
// (Johnson, Contact Mechanics, section 3.2), integrated numerically in polar coordinates about
// the field point (x0, y0) inside the ellipse: rho drops out of rho drho / rho. The angle by the
// trapezoid rule (periodic and smooth: exponential convergence), each ray by adaptive Simpson
// after t = t_max (1 - w^2), which takes the square root off the ellipse's edge.
double boussinesq_displacement(double a, double b, double p0, double e_star, double x0, double y0) {
  const int rays = 256;
  const double q0 = 1.0 - x0 * x0 / (a * a) - y0 * y0 / (b * b);
  double sum = 0.0;
  for (int i = 0; i < rays; ++i) {
    const double theta = 2.0 * kPi * i / rays;
    const double c = std::cos(theta), s = std::sin(theta);
    // 1 - ((x0 + t c)/a)^2 - ((y0 + t s)/b)^2 = q0 - 2 h t - q2 t^2 = q2 (t_max - t)(t - t_min)
    const double q2 = c * c / (a * a) + s * s / (b * b);
    const double h = x0 * c / (a * a) + y0 * s / (b * b);
    const double root = std::sqrt(h * h + q0 * q2);
    const double t_max = (root - h) / q2, t_min = (-h - root) / q2;
    const auto along_ray = [&](double w) {
      const double t = t_max * (1.0 - w * w);
      return 2.0 * t_max * w * w * std::sqrt(q2 * t_max * (t - t_min));
    };
    sum += test::adaptive_simpson(along_ray, 0.0, 1.0, 1e-14 * t_max);
  }
  return p0 / (kPi * e_star) * sum * 2.0 * kPi / rays;
}

// The total load of the pressure p0 sqrt(1 - (x/a)^2 - (y/b)^2), integrated numerically in
// Cartesian coordinates (x = a sin(u), y = b_x sin(v) removes both edge square roots).
double integrated_load(double a, double b, double p0) {
  const auto strip = [&](double u) {
    const double x = a * std::sin(u);
    const double half_height = b * std::sqrt(std::max(0.0, 1.0 - x * x / (a * a)));
    const auto column = [&](double v) {
      const double y = half_height * std::sin(v);
      const double rest = 1.0 - x * x / (a * a) - y * y / (b * b);
      return p0 * std::sqrt(std::max(0.0, rest)) * half_height * std::cos(v);
    };
    return test::adaptive_simpson(column, -0.5 * kPi, 0.5 * kPi, 1e-12 * p0 * b) * a * std::cos(u);
  };
  return test::adaptive_simpson(strip, -0.5 * kPi, 0.5 * kPi, 1e-11 * p0 * a * b);
}

// Euler's theorem: the normal curvature of a surface in a direction at phi from its reference
// direction. The gap between the surfaces along phi is half the sum of the two.
double normal_curvature(const PrincipalRadii& r, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  return c * c / r.along + s * s / r.across;
}

double gap_coefficient(const HertzGeometry& g, double phi) {
  return 0.5 *
         (normal_curvature(g.fingertip, phi) + normal_curvature(g.object, phi - g.crossing_angle));
}

std::string message_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

// --- Discs -------------------------------------------------------------------------------------

TEST(HertzContact, HemisphereOnAFlatFaceIsSection3sDisc) {
  const ContactSizeLaw flat_law = ContactSizeLaw::hertz_hemisphere(kRadius, 1.0e6, 0.5);
  for (double force : {0.5, 1.0, 5.0, 20.0}) {
    const HertzContact c = hertz_contact(hemisphere_on(flat_face()), kEStar, force);
    EXPECT_EQ(c.shape, HertzShape::disc);
    // a^3 = 3 N R / (4 E*); measured 2e-16 relative.
    EXPECT_NEAR(c.semi_major, std::cbrt(3.0 * force * kRadius / (4.0 * kEStar)),
                1e-14 * c.semi_major);
    EXPECT_NEAR(c.semi_major, flat_law.half_width(force), 1e-14 * c.semi_major);
    EXPECT_EQ(c.semi_minor, c.semi_major);
    EXPECT_NEAR(c.peak_pressure, 3.0 * force / (2.0 * kPi * c.semi_major * c.semi_major),
                1e-14 * c.peak_pressure);
  }
}

TEST(HertzContact, SphereOnSphereUsesTheEffectiveRadius) {
  for (double object_radius : {0.005, 0.020, 0.100}) {
    const double effective = kRadius * object_radius / (kRadius + object_radius);
    const HertzContact c = hertz_contact(hemisphere_on(sphere_surface(object_radius)), kEStar, 5.0);
    EXPECT_EQ(c.shape, HertzShape::disc);
    EXPECT_NEAR(c.semi_major, std::cbrt(3.0 * 5.0 * effective / (4.0 * kEStar)),
                1e-14 * c.semi_major);
  }
}

// A hemisphere of R 10 mm on a sphere: 2.657 mm against 3.041 mm from the fingertip alone. Both
// reproduce at N = 5 N on a sphere of 20 mm radius (R_eff = 6.67 mm): 2.6566 and 3.0411 mm.
TEST(HertzContact, ReproducesTheHemisphereOnASphereExample) {
  FingertipDescription tip;
  tip.shape = FingertipShape::hemisphere;
  const HertzContact on_sphere = curved_contact(tip, {sphere_surface(0.020)}, 5.0);
  const HertzContact on_flat = curved_contact(tip, {flat_face()}, 5.0);
  EXPECT_EQ(on_sphere.shape, HertzShape::disc);
  EXPECT_NEAR(on_sphere.semi_major, 2.657e-3, 0.5e-6);  // quoted to 1 um; measured 0.35 um off
  EXPECT_NEAR(on_flat.semi_major, 3.041e-3, 0.5e-6);    // measured 0.10 um off
  EXPECT_NEAR(on_sphere.semi_major / on_flat.semi_major, std::cbrt(2.0 / 3.0), 1e-14);
}

// --- Relative curvatures -----------------------------------------------------------------------

// docs/model.md section 8's closed forms of A + B and |B - A|, and Euler's theorem for the
// direction: the gap along the major axis is A (its minimum), across it B.
TEST(HertzContact, RelativeCurvaturesMatchTheClosedFormsAndEulersTheorem) {
  const PrincipalRadii objects[] = {sphere_surface(0.02), cylinder_surface(0.02),
                                    cylinder_surface(0.005), cone_surface(0.015, 0.3)};
  for (const PrincipalRadii& fingertip : {sphere_surface(kRadius), cylinder_surface(kRadius)}) {
    for (const PrincipalRadii& object : objects) {
      for (double alpha_degrees : {0.0, 10.0, 30.0, 60.0, 90.0, 135.0}) {
        const HertzGeometry g{fingertip, kLength, object, alpha_degrees * kDegree};
        const RelativeCurvatures rc = relative_curvatures(g);
        const double d1 = 1.0 / fingertip.along - 1.0 / fingertip.across;
        const double d2 = 1.0 / object.along - 1.0 / object.across;
        const double sum = 0.5 * (1.0 / fingertip.along + 1.0 / fingertip.across +
                                  1.0 / object.along + 1.0 / object.across);
        const double difference =
            0.5 * std::sqrt(d1 * d1 + d2 * d2 + 2.0 * d1 * d2 * std::cos(2.0 * g.crossing_angle));
        EXPECT_NEAR(rc.A + rc.B, sum, 1e-12 * sum);
        EXPECT_NEAR(rc.B - rc.A, difference, 1e-12 * sum);
        if (difference < 1e-9 * sum) continue;  // a disc: no major axis
        EXPECT_NEAR(gap_coefficient(g, rc.major_axis_angle), rc.A, 1e-12 * sum);
        EXPECT_NEAR(gap_coefficient(g, rc.major_axis_angle + 0.5 * kPi), rc.B, 1e-12 * sum);
        EXPECT_GE(rc.major_axis_angle, 0.0);
        EXPECT_LT(rc.major_axis_angle, kPi);
      }
    }
  }
}

TEST(HertzContact, HemisphereOnACylinderIsLongAlongTheCylindersAxis) {
  const HertzContact c =
      hertz_contact(hemisphere_on(cylinder_surface(0.02), 30.0 * kDegree), kEStar, 5.0);
  EXPECT_EQ(c.shape, HertzShape::ellipse);
  EXPECT_NEAR(c.major_axis_angle, 30.0 * kDegree, 1e-12);
  EXPECT_NEAR(c.curvatures.A, 0.5 / kRadius, 1e-9);
  EXPECT_NEAR(c.curvatures.B, 0.5 / kRadius + 0.5 / 0.02, 1e-9);
}

// --- The ellipse -------------------------------------------------------------------------------

// Timoshenko and Goodier, Theory of Elasticity (2nd ed., 1951), section 140: a = m q, b = n q,
// q = (3 N / (4 E* (A + B)))^(1/3), tabulated against cos(theta) = (B - A) / (B + A) to four
// figures. Built as two cylinders crossed at 90 deg with B/A = (1 + cos) / (1 - cos).
TEST(HertzContact, MatchesTimoshenkoAndGoodiersTable) {
  struct Row {
    double theta_degrees, m, n;
  };
  for (const Row& row : {Row{30, 2.731, 0.493}, Row{45, 1.926, 0.604}, Row{60, 1.486, 0.717},
                         Row{80, 1.128, 0.893}, Row{90, 1.0, 1.0}}) {
    const double cos_theta = std::cos(row.theta_degrees * kDegree);
    const double ratio = (1.0 + cos_theta) / (1.0 - cos_theta);
    const HertzGeometry g{cylinder_surface(kRadius), 1.0, cylinder_surface(kRadius * ratio),
                          0.5 * kPi};
    const HertzContact c = hertz_contact(g, kEStar, 5.0);
    const double q = std::cbrt(3.0 * 5.0 / (4.0 * kEStar * (c.curvatures.A + c.curvatures.B)));
    // Half a unit of the fourth figure is 5e-4; measured at most 4.6e-4 (m at 45 deg).
    EXPECT_NEAR(c.semi_major / q, row.m, 6e-4) << row.theta_degrees;
    EXPECT_NEAR(c.semi_minor / q, row.n, 6e-4) << row.theta_degrees;
  }
}

// The solution satisfies Hertz's equations: the pressure integrates to N, and the displacement it
// causes, integrated numerically from the Boussinesq kernel, closes the gap A x^2 + B y^2 inside
// the contact (in the ellipse's principal frame, x along the major axis).
TEST(HertzContact, EllipseSatisfiesTheHertzDisplacementCondition) {
  const HertzGeometry cases[] = {hemisphere_on(cylinder_surface(0.02), 0.0),
                                 hemicylinder_on(cylinder_surface(0.02), 0.5 * kPi),
                                 hemicylinder_on(cylinder_surface(0.02), 60.0 * kDegree),
                                 hemicylinder_on(cylinder_surface(0.02), 30.0 * kDegree),
                                 hemicylinder_on(sphere_surface(0.05), 0.3)};
  for (const HertzGeometry& g : cases) {
    const HertzContact c = hertz_contact(g, kEStar, 5.0);
    ASSERT_EQ(c.shape, HertzShape::ellipse);
    const double a = c.semi_major, b = c.semi_minor, p0 = c.peak_pressure;
    EXPECT_NEAR(integrated_load(a, b, p0), 5.0, 1e-12);  // measured 9e-16 N
    const double centre = boussinesq_displacement(a, b, p0, kEStar, 0.0, 0.0);
    // gap closed at interior points: u(0) - u(x, y) = A x^2 + B y^2; scale A a^2 (= B b^2-ish).
    const double scale = c.curvatures.A * a * a;
    for (auto [fx, fy] : {std::pair{0.5, 0.0}, {0.0, 0.5}, {0.3, 0.4}, {-0.7, 0.2}, {0.1, -0.9}}) {
      const double x = fx * a, y = fy * b;
      const double drop = centre - boussinesq_displacement(a, b, p0, kEStar, x, y);
      // measured at most 4e-15 of the scale (the quadrature's 1e-14)
      EXPECT_NEAR(drop, c.curvatures.A * x * x + c.curvatures.B * y * y, 1e-12 * scale)
          << "a = " << a << ", b = " << b << " at (" << fx << ", " << fy << ")";
    }
  }
}

// The docs' worked example and the quoted semi-axes: the default hemicylinder (R 10 mm, E 1 MPa,
// nu 0.5) crossing a rigid cylinder of 20 mm radius at 90 deg has B/A = 2 and b/a = 0.6306; at
// N = 5 N its semi-axes are 4.2704 x 2.6929 mm, the quoted 4.27 x 2.69 mm.
TEST(HertzContact, ReproducesTheCrossedCylinderExample) {
  const HertzContact c =
      curved_contact(FingertipDescription{}, {cylinder_surface(0.020), 0.5 * kPi}, 5.0);
  EXPECT_EQ(c.shape, HertzShape::ellipse);
  EXPECT_NEAR(c.curvatures.B / c.curvatures.A, 2.0, 1e-12);
  EXPECT_NEAR(c.semi_minor / c.semi_major, 0.63, 0.005);
  EXPECT_NEAR(c.semi_major, 4.27e-3, 5e-6);     // quoted to 10 um; measured 0.4 um off
  EXPECT_NEAR(c.semi_minor, 2.69e-3, 5e-6);     // measured 2.9 um off
  EXPECT_NEAR(c.major_axis_angle, 0.0, 1e-12);  // along the fingertip's axis (the flatter way)
}

// Hamrock and Brewe's fits (a/b = 1.0339 (B/A)^0.636, E = 1.0003 + 0.5968 A/B) are only a few
// per cent accurate: a loose check that the elliptic-integral solution is in the right place.
TEST(HertzContact, AgreesLooselyWithHamrockBrewe) {
  for (double alpha_degrees : {30.0, 60.0, 90.0}) {
    const HertzContact c = hertz_contact(
        hemicylinder_on(cylinder_surface(0.02), alpha_degrees * kDegree), kEStar, 5.0);
    const double A = c.curvatures.A, B = c.curvatures.B;
    const double k = 1.0339 * std::pow(B / A, 0.636);
    const double e = 1.0003 + 0.5968 * A / B;
    const double r = 1.0 / (2.0 * (A + B));  // 1 / R = 1/Rx + 1/Ry
    const double e_prime = 2.0 * kEStar;
    const double a = std::cbrt(6.0 * k * k * e * 5.0 * r / (kPi * e_prime));
    const double b = std::cbrt(6.0 * e * 5.0 * r / (kPi * k * e_prime));
    EXPECT_NEAR(c.semi_major / a, 1.0, 0.03) << alpha_degrees;  // measured within 0.9 %
    EXPECT_NEAR(c.semi_minor / b, 1.0, 0.03) << alpha_degrees;
  }
}

// The transcendental equation solved to rounding: its residual evaluated with the standard
// library's K and E (a different algorithm from the library's AGM; it takes e, whose rounding
// next to 1 spoils k' = b/a, so up to B/A = 1e4), then with the asymptotic forms K = L + (k^2/4)
// (L - 1), E = 1 + (k^2/2)(L - 1/2), L = ln(4/k), exact to rounding for k = b/a < 1e-3; next to
// the disc, the first-order expansion B/A = 1 + 3 e^2 / 4.
TEST(HertzContact, AxisRatioSolvesTheEllipticIntegralEquation) {
  for (double ratio : {1.01, 1.5, 2.0, 10.0, 1e2, 1e4}) {
    const double k = hertz_axis_ratio(ratio);
    const double e = std::sqrt((1.0 - k) * (1.0 + k));
    const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e);
    // measured at most 1.5e-12 relative (at 1e4, where std's K loses k')
    EXPECT_NEAR((E / (k * k) - K) / (K - E), ratio, 1e-11 * ratio) << ratio;
  }
  for (double ratio : {1e7, 1e9, 1e12}) {
    const double k = hertz_axis_ratio(ratio);
    ASSERT_LT(k, 1e-3);
    const double L = std::log(4.0 / k);
    const double K = L + 0.25 * k * k * (L - 1.0), E = 1.0 + 0.5 * k * k * (L - 0.5);
    EXPECT_NEAR((E / (k * k) - K) / (K - E), ratio, 5e-14 * ratio) << ratio;  // measured 4e-15
  }
  for (double excess : {1e-6, 1e-9}) {
    const double k = hertz_axis_ratio(1.0 + excess);
    // measured 1.2e-6 at 1e-6 (the next order, ~ e^2) and 8e-8 at 1e-9 (b/a's rounding)
    EXPECT_NEAR((1.0 - k) * (1.0 + k) / (4.0 * excess / 3.0), 1.0, 1e-5) << excess;
  }
  // Closer still, b/a itself is the measure (converged to 1e-15).
  EXPECT_NEAR(hertz_axis_ratio(1.0 + 1e-12), std::sqrt(1.0 - 4e-12 / 3.0),
              4e-15);  // measured 3e-16
  EXPECT_EQ(hertz_axis_ratio(1.0), 1.0);
  EXPECT_EQ(hertz_axis_ratio(kStraight), 0.0);
  // Monotone: a more elongated gap, a more elongated contact.
  double previous = 1.0;
  for (double ratio = 1.001; ratio < 1e6; ratio *= 1.7) {
    const double k = hertz_axis_ratio(ratio);
    EXPECT_LT(k, previous) << ratio;
    previous = k;
  }
}

// --- Line contacts -----------------------------------------------------------------------------

TEST(HertzContact, HemicylinderOnAFlatFaceIsSection3sLineContact) {
  const ContactSizeLaw law = ContactSizeLaw::hertz_hemicylinder(kRadius, 1.0e6, 0.5, kLength);
  for (double alpha : {0.0, 0.7}) {  // a flat face has no direction
    const HertzContact c = hertz_contact(hemicylinder_on(flat_face(), alpha), kEStar, 5.0);
    EXPECT_EQ(c.shape, HertzShape::line);
    EXPECT_NEAR(c.semi_minor, law.half_width(5.0), 1e-14 * c.semi_minor);
    EXPECT_EQ(c.semi_major, 0.5 * kLength);
    EXPECT_NEAR(c.major_axis_angle, 0.0, 1e-15);
    EXPECT_NEAR(c.peak_pressure, 2.0 * 5.0 / (kPi * c.semi_minor * kLength),
                1e-14 * c.peak_pressure);
  }
}

TEST(HertzContact, HemicylinderAlongACylinderUsesTheEffectiveRadius) {
  for (double object_radius : {0.005, 0.020, 0.100}) {
    const double effective = kRadius * object_radius / (kRadius + object_radius);
    const HertzContact c =
        hertz_contact(hemicylinder_on(cylinder_surface(object_radius), 0.0), kEStar, 5.0);
    EXPECT_EQ(c.shape, HertzShape::line);
    EXPECT_NEAR(c.semi_minor, std::sqrt(4.0 * 5.0 * effective / (kPi * kLength * kEStar)),
                1e-14 * c.semi_minor);
  }
}

// Near parallel the Hertz ellipse grows past the fingertip's ends: the contact is then the line
// contact along the fingertip over its whole length. At the switch (28.3 deg at 5 N) the
// ellipse's b is 19 % wider than the line's half-width: the pressure changes form there
// (ellipsoidal to uniform along the length), and a real contact, cut by the ends, lies between.
TEST(HertzContact, SmallCrossingAnglesBecomeTheLineContact) {
  double previous_extent = 0.0;
  bool saw_line = false, saw_ellipse = false;
  for (double alpha_degrees = 90.0; alpha_degrees >= 0.0; alpha_degrees -= 0.5) {
    const HertzGeometry g = hemicylinder_on(cylinder_surface(0.02), alpha_degrees * kDegree);
    const HertzContact c = hertz_contact(g, kEStar, 5.0);
    if (c.shape == HertzShape::ellipse) {
      ASSERT_FALSE(saw_line) << "an ellipse below a line contact at " << alpha_degrees;
      const double extent = std::hypot(c.semi_major * std::cos(c.major_axis_angle),
                                       c.semi_minor * std::sin(c.major_axis_angle));
      EXPECT_LE(extent, 0.5 * kLength);
      EXPECT_GE(extent, previous_extent);  // lengthens as the cylinders turn parallel
      previous_extent = extent;
      saw_ellipse = true;
    } else {
      ASSERT_EQ(c.shape, HertzShape::line) << alpha_degrees;
      EXPECT_EQ(c.semi_major, 0.5 * kLength);
      EXPECT_EQ(c.major_axis_angle, 0.0);  // along the fingertip
      const double parallel =
          std::sqrt(4.0 * 5.0 * (kRadius * 0.02 / (kRadius + 0.02)) / (kPi * kLength * kEStar));
      EXPECT_GE(c.semi_minor, parallel * (1.0 - 1e-12));          // B only grows with alpha
      EXPECT_LE(c.semi_minor, parallel * 1.05) << alpha_degrees;  // measured up to 1.039
      saw_line = true;
    }
  }
  EXPECT_TRUE(saw_line);
  EXPECT_TRUE(saw_ellipse);
}

// --- Fits and materials ------------------------------------------------------------------------

// A fit measured on a flat face: on a flat face it is the fit itself; on a curved object Hertz's
// ratio a_curved / a_flat at the same N scales it (docs/model.md section 8).
TEST(HertzContact, HemisphereFitScalesByHertzsRatio) {
  FingertipDescription tip;
  tip.shape = FingertipShape::hemisphere;
  tip.contact_size = ContactSizeSpec::fit(3.49e-3, 0.2569);
  FingertipDescription hertz_tip = tip;
  hertz_tip.contact_size = ContactSizeSpec::hertz(1.0e6, 0.5);
  for (double force : {0.5, 5.0, 20.0}) {
    const double fit = 3.49e-3 * std::pow(force, 0.2569);
    EXPECT_NEAR(curved_contact(tip, {flat_face()}, force).semi_major, fit, 1e-14 * fit);
    const HertzContact on_sphere = curved_contact(tip, {sphere_surface(0.02)}, force);
    EXPECT_NEAR(on_sphere.semi_major, fit * std::cbrt(2.0 / 3.0), 1e-14 * fit);
    // The ellipse: Hertz's shape, Hertz's ratio to the flat face's disc.
    const HertzContact fitted = curved_contact(tip, {cylinder_surface(0.02), 0.4}, force);
    const HertzContact hertz = curved_contact(hertz_tip, {cylinder_surface(0.02), 0.4}, force);
    const double hertz_flat = curved_contact(hertz_tip, {flat_face()}, force).semi_major;
    EXPECT_EQ(fitted.shape, HertzShape::ellipse);
    EXPECT_NEAR(fitted.semi_minor / fitted.semi_major, hertz.semi_minor / hertz.semi_major, 1e-14);
    EXPECT_NEAR(fitted.semi_major / fit, hertz.semi_major / hertz_flat, 1e-13);
    EXPECT_NEAR(fitted.major_axis_angle, hertz.major_axis_angle, 1e-15);
  }
}

TEST(HertzContact, HemicylinderFitMatchesHertzWhenItIsHertz) {
  FingertipDescription hertz_tip;  // the default hemicylinder
  FingertipDescription fit_tip = hertz_tip;
  fit_tip.contact_size =
      ContactSizeSpec::fit(std::sqrt(4.0 * kRadius / (kPi * kLength * kEStar)), 0.5);
  for (const ObjectSurface& object :
       {ObjectSurface{flat_face()}, ObjectSurface{cylinder_surface(0.02), 0.0},
        ObjectSurface{cylinder_surface(0.02), 0.5 * kPi}, ObjectSurface{sphere_surface(0.03)}}) {
    const HertzContact h = curved_contact(hertz_tip, object, 5.0);
    const HertzContact f = curved_contact(fit_tip, object, 5.0);
    EXPECT_EQ(h.shape, f.shape);
    EXPECT_NEAR(f.semi_major, h.semi_major, 1e-13 * h.semi_major);
    EXPECT_NEAR(f.semi_minor, h.semi_minor, 1e-13 * h.semi_minor);
  }
  // A non-Hertzian exponent along a cylinder: the fit times (R_eff / R)^(1/2).
  fit_tip.contact_size = ContactSizeSpec::fit(1.2e-3, 0.4);
  const HertzContact along = curved_contact(fit_tip, {cylinder_surface(0.02), 0.0}, 5.0);
  const double fit = 1.2e-3 * std::pow(5.0, 0.4);
  EXPECT_EQ(along.shape, HertzShape::line);
  EXPECT_NEAR(along.semi_minor, fit * std::sqrt(2.0 / 3.0), 1e-14 * fit);
}

TEST(HertzContact, SoftObjectsAddTheirCompliance) {
  EXPECT_NEAR(effective_modulus(1.0e6, 0.5, kStraight, 0.3), kEStar, 1e-9);
  EXPECT_NEAR(effective_modulus(1.0e6, 0.5, 1.0e6, 0.5), 0.5 * kEStar, 1e-9);
  FingertipDescription tip;
  tip.shape = FingertipShape::hemisphere;
  ObjectSurface soft{sphere_surface(0.02)};
  soft.modulus = 1.0e6;
  soft.poisson = 0.5;
  // Half the modulus: a^3 doubles.
  EXPECT_NEAR(curved_contact(tip, soft, 5.0).semi_major,
              std::cbrt(2.0) * curved_contact(tip, {sphere_surface(0.02)}, 5.0).semi_major, 1e-15);
}

TEST(HertzContact, NoLoadNoContact) {
  const HertzContact c = curved_contact(FingertipDescription{}, {cylinder_surface(0.02), 1.0}, 0.0);
  EXPECT_EQ(c.shape, HertzShape::ellipse);
  EXPECT_EQ(c.semi_major, 0.0);
  EXPECT_EQ(c.semi_minor, 0.0);
  EXPECT_EQ(c.peak_pressure, 0.0);
}

// --- Bad input ---------------------------------------------------------------------------------

TEST(HertzContact, RefusesBadInputNamingTheValue) {
  const HertzGeometry good = hemisphere_on(cylinder_surface(0.02));
  HertzGeometry negative = good;
  negative.object.across = -0.02;
  EXPECT_THAT(message_of([&] { hertz_contact(negative, kEStar, 1.0); }),
              HasSubstr("object.across"));
  HertzGeometry not_a_number = good;
  not_a_number.fingertip.along = std::nan("");
  EXPECT_THAT(message_of([&] { hertz_contact(not_a_number, kEStar, 1.0); }),
              HasSubstr("fingertip.along"));
  HertzGeometry zero = good;
  zero.object.along = 0.0;
  EXPECT_THAT(message_of([&] { hertz_contact(zero, kEStar, 1.0); }), HasSubstr("object.along"));
  HertzGeometry bad_angle = good;
  bad_angle.crossing_angle = std::nan("");
  EXPECT_THAT(message_of([&] { hertz_contact(bad_angle, kEStar, 1.0); }),
              HasSubstr("crossing_angle"));
  EXPECT_THAT(message_of([&] { hertz_contact(good, kEStar, -1.0); }), HasSubstr("force"));
  EXPECT_THAT(message_of([&] { hertz_contact(good, kEStar, std::nan("")); }), HasSubstr("force"));
  EXPECT_THAT(message_of([&] { hertz_contact(good, 0.0, 1.0); }), HasSubstr("effective_modulus"));
  EXPECT_THAT(message_of([&] { hertz_contact(good, -5.0, 1.0); }), HasSubstr("effective_modulus"));
  EXPECT_THAT(message_of([&] {
                hertz_contact({flat_face(), kStraight, flat_face(), 0.0}, kEStar, 1.0);
              }),
              HasSubstr("flat"));
  EXPECT_THAT(
      message_of([&] {
        hertz_contact({cylinder_surface(kRadius), kStraight, flat_face(), 0.0}, kEStar, 1.0);
      }),
      HasSubstr("fingertip_length"));
  EXPECT_THAT(message_of([] { sphere_surface(-1.0); }), HasSubstr("radius"));
  EXPECT_THAT(message_of([] { cone_surface(0.01, 0.5 * kPi); }), HasSubstr("half_angle"));
  EXPECT_THAT(message_of([] { hertz_axis_ratio(0.5); }), HasSubstr("curvature_ratio"));
  EXPECT_THAT(message_of([] { effective_modulus(1e6, 0.5, 0.0, 0.3); }), HasSubstr("modulus"));
  ObjectSurface soft{sphere_surface(0.02)};
  soft.poisson = 0.7;
  EXPECT_THAT(message_of([&] { curved_contact(FingertipDescription{}, soft, 1.0); }),
              HasSubstr("object.poisson"));
  FingertipDescription bad_tip;
  bad_tip.radius = -0.01;
  EXPECT_THAT(message_of([&] { curved_contact(bad_tip, {flat_face()}, 1.0); }),
              HasSubstr("fingertip.radius"));
}

TEST(HertzContact, ConeSideIsTheNormalSectionRadius) {
  const PrincipalRadii cone = cone_surface(0.015, 30.0 * kDegree);
  EXPECT_EQ(cone.along, kStraight);
  EXPECT_NEAR(cone.across, 0.015 / std::cos(30.0 * kDegree), 1e-16);
  EXPECT_EQ(cone_surface(0.015, 0.0).across, cylinder_surface(0.015).across);
  EXPECT_EQ(to_string(HertzShape::ellipse), "ellipse");
}

}  // namespace
}  // namespace softfinger::models
