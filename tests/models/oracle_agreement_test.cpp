// The simulation tests' oracle (tests/oracle/soft_finger_oracle.hpp) against closed forms and
// against the library: it computes the model with code of its own, so agreement to 1e-7 is
// evidence that both are right, and these checks keep the oracle honest.
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <numbers>

#include "oracle/soft_finger_oracle.hpp"
#include "softfinger/models/contact_size.hpp"
#include "softfinger/models/fingertip.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::test {
namespace {

oracle::Fingertip default_fingertip(oracle::Shape shape) {
  oracle::Fingertip f;  // docs/model.md section 3's project fingertip
  f.shape = shape;
  f.radius = 0.01;
  f.length = 0.02;
  f.mu = 0.8;
  f.k = 2.0;
  f.modulus = 1.0e6;
  f.poisson = 0.5;
  return f;
}

TEST(Oracle, ReadsTheProjectsUrdfs) {
  const oracle::Fingertip cyl =
      oracle::fingertip_from_urdf(std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemicylinder.urdf");
  EXPECT_EQ(cyl.shape, oracle::Shape::hemicylinder);
  EXPECT_EQ(cyl.length, 0.02);
  EXPECT_EQ(cyl.mu, 0.8);
  EXPECT_TRUE(cyl.hertz);
  EXPECT_EQ(oracle::mass_from_urdf(std::string(SOFTFINGER_URDF_DIR) + "/bar.urdf"), 0.2);
  EXPECT_EQ(oracle::mass_from_urdf(std::string(SOFTFINGER_URDF_DIR) + "/box.urdf"), 0.15);
}

TEST(Oracle, ContactSizeIsHertzAsTheLibraryHasIt) {
  for (const oracle::Shape shape : {oracle::Shape::hemicylinder, oracle::Shape::hemisphere}) {
    models::FingertipDescription d;
    d.shape = shape == oracle::Shape::hemisphere ? models::FingertipShape::hemisphere
                                                  : models::FingertipShape::hemicylinder;
    const models::ContactSizeLaw law = models::contact_size_law(d);
    for (double N : {0.5, 5.0, 20.0})
      EXPECT_NEAR(oracle::patch_at(default_fingertip(shape), N).half_width / law.half_width(N), 1.0,
                  1e-12);
  }
}

TEST(Oracle, LimitsOfTheDiscAgainstClosedForms) {
  oracle::Fingertip f = default_fingertip(oracle::Shape::hemisphere);
  const oracle::Patch hertz = oracle::patch_at(f, 5.0);
  const double muNa = hertz.mu * hertz.normal_force * hertz.half_width;
  EXPECT_NEAR(oracle::force_limit(hertz) / (hertz.mu * hertz.normal_force), 1.0, 1e-9);
  EXPECT_NEAR(oracle::moment_limit(hertz) / muNa, 3.0 * std::numbers::pi / 16.0, 1e-9);
  f.k = INFINITY;  // uniform pressure: the mean distance from the centre, 2 a / 3
  EXPECT_NEAR(oracle::moment_limit(oracle::patch_at(f, 5.0)) / muNa, 2.0 / 3.0, 1e-9);
}

TEST(Oracle, PitchAgreesWithTheLibrarysIntegration) {
  for (double k : {1.0, 2.0, 4.0}) {
    oracle::Fingertip f = default_fingertip(oracle::Shape::hemicylinder);
    f.k = k;
    for (double N : {1.0, 5.0, 20.0}) {
      const oracle::Patch p = oracle::patch_at(f, N);
      const double lambda = oracle::moment_limit(p) / (p.mu * N * p.half_width);
      EXPECT_NEAR(lambda / models::rectangle_pitch(k, p.half_length / p.half_width), 1.0, 1e-8)
          << "k " << k << " N " << N;
    }
    f.shape = oracle::Shape::hemisphere;
    const oracle::Patch disc = oracle::patch_at(f, 5.0);
    EXPECT_NEAR(oracle::moment_limit(disc) / (disc.mu * 5.0 * disc.half_width) / models::disc_pitch(k),
                1.0, 1e-8)
        << "k " << k;
  }
}

// On the axes the integrated surface is the ellipse (both end at mu N and m_z,max); in between it
// is the library's integrated surface, found here by a different route (twists, not centres of
// rotation).
TEST(Oracle, IntegratedLevelAgreesWithTheLibrarysSurface) {
  for (const oracle::Shape shape : {oracle::Shape::hemicylinder, oracle::Shape::hemisphere}) {
    const oracle::Patch p = oracle::patch_at(default_fingertip(shape), 5.0);
    const double F = oracle::force_limit(p), M = oracle::moment_limit(p);
    EXPECT_NEAR(oracle::integrated_level(p, 0.5 * F, 0.0, 0.0), 0.5, 1e-8);
    EXPECT_NEAR(oracle::integrated_level(p, 0.0, 0.0, 0.5 * M), 0.5, 1e-8);
    const models::LimitSurface surface = models::LimitSurface::for_shape(
        shape == oracle::Shape::hemisphere ? models::FingertipShape::hemisphere
                                           : models::FingertipShape::hemicylinder,
        p.k, shape == oracle::Shape::hemisphere ? 1.0 : p.half_length / p.half_width);
    const double scale = p.mu * p.normal_force;
    for (const auto& [fx, fy, m] : {std::array{0.5, 0.0, 0.5}, std::array{0.0, 0.5, 0.5},
                                    std::array{0.3, 0.4, 0.2}, std::array{0.6, 0.2, 0.7}}) {
      const double moment = m * M;  // the surface's coordinates: moment over a mu N
      const models::Wrench q{fx, fy, moment / (p.half_width * scale)};
      const models::Wrench w = surface.boundary_along(q);
      const double library = std::sqrt((q.fx * q.fx + q.fy * q.fy + q.mz * q.mz) /
                                       (w.fx * w.fx + w.fy * w.fy + w.mz * w.mz));
      EXPECT_NEAR(oracle::integrated_level(p, fx * scale, fy * scale, moment) / library, 1.0, 1e-6)
          << "load (" << fx << ", " << fy << ", " << m << ")";
    }
  }
}

}  // namespace
}  // namespace softfinger::test
