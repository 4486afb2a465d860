// Slip onset, force dependence and sliding direction in the pinch scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pinch_test_support.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

using models::FingertipShape;

PinchProtocol onset_only() {
  PinchProtocol p;
  p.measure_creep = false;  // creep has its own test
  return p;
}

struct Params {
  double mu, k;
};

// The load at slip on the oracle's ellipse: level 1 where the model says the patch slips, for
// every load direction, shape and grip force. The worst |level - 1| is printed; its bound is set
// per test from what it measures.
void check_onsets(FingertipShape shape, Params params, double bound) {
  double worst = 0.0;
  for (double N : {1.0, 5.0, 20.0}) {
    for (double theta : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0}) {
      PinchSceneOptions o;
      o.fingertip.shape = shape;
      o.fingertip.mu = params.mu;
      o.fingertip.k = params.k;
      o.grip_force = N;
      o.load_angle_deg = theta;
      const PinchResult r = run_pinch(o, onset_only());
      ASSERT_TRUE(r.slip_load_fraction.has_value()) << "no slip up to 1.5, N " << N << " theta " << theta;
      const double level = test::ellipse_level_at_slip(r);
      EXPECT_NEAR(level, 1.0, bound) << "N " << N << " theta " << theta;
      worst = std::max(worst, std::abs(level - 1.0));
    }
  }
  std::printf("worst |level - 1| = %.5f\n", worst);
}

// Measured worst |level - 1| over the 21 cases: see each test. The error is the detection lag and
// the solver's convergence; it is not noise (repeated runs are identical), and it varies over the
// cases by less than its own size, so each bound is three times the worst case.
// Measured worst: 0.080 %, 0.125 %, 0.100 %, 0.155 % (in the order below).
TEST(PinchSlip, HemicylinderDefaults) { check_onsets(FingertipShape::hemicylinder, {0.8, 2.0}, 0.0024); }
TEST(PinchSlip, HemisphereDefaults) { check_onsets(FingertipShape::hemisphere, {0.8, 2.0}, 0.0038); }
TEST(PinchSlip, HemicylinderOtherMuAndK) { check_onsets(FingertipShape::hemicylinder, {0.5, 4.0}, 0.003); }
TEST(PinchSlip, HemisphereOtherMuAndK) { check_onsets(FingertipShape::hemisphere, {0.5, 4.0}, 0.0047); }

// Slope of log(torque held at onset) against log(N), least squares over 1..20 N.
struct TorqueFit {
  double measured;  // from the measured onsets
  double model;     // from the oracle's capacity alone
};
TorqueFit torque_exponent(FingertipShape shape) {
  std::vector<double> x, y, ym;
  for (double N : {1.0, 2.0, 5.0, 10.0, 20.0}) {
    PinchSceneOptions o;
    o.fingertip.shape = shape;
    o.grip_force = N;
    o.load_angle_deg = 90.0;  // pure torsion
    const PinchResult r = run_pinch(o, onset_only());
    x.push_back(std::log(N));
    y.push_back(std::log(r.slip_load_fraction.value_or(NAN) * r.capacity.torque));
    ym.push_back(std::log(2.0 * oracle::moment_limit(test::oracle_patch(o))));
  }
  const auto slope = [&](const std::vector<double>& v) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += v[i];
    mx /= double(x.size());
    my /= double(x.size());
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (v[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    return sxy / sxx;
  };
  return {slope(y), slope(ym)};
}

// The torque held grows as N^(1 + gamma) (docs/model.md section 6): exactly so for the hemisphere,
// whose lambda is a constant.
TEST(PinchForceDependence, HemisphereTorqueGrowsAsNToTheOnePlusGamma) {
  const TorqueFit fit = torque_exponent(FingertipShape::hemisphere);
  const double expected = 1.0 + 1.0 / 3.0;  // Hertz disc, gamma = 1/3
  std::printf("hemisphere: fitted exponent %.5f, 1 + gamma = %.5f\n", fit.measured, expected);
  EXPECT_NEAR(fit.measured / expected, 1.0, 1e-3);  // measured -0.027 %
}

// For the hemicylinder beta = l / a falls as N grows and lambda(beta) with it, so the model
// itself predicts an exponent below 1 + gamma = 1.5 (a long patch: m_z,max -> mu N l / 2, linear
// in N). The simulation must reproduce the model's exponent; that it differs from 1 + gamma is
// the model, and is checked too so that the difference stays documented.
TEST(PinchForceDependence, HemicylinderFollowsTheModelsExponent) {
  const TorqueFit fit = torque_exponent(FingertipShape::hemicylinder);
  std::printf("hemicylinder: fitted exponent %.5f, model %.5f, 1 + gamma = 1.5\n", fit.measured, fit.model);
  EXPECT_NEAR(fit.measured / fit.model, 1.0, 5e-4);  // measured -0.015 %
  EXPECT_LT(fit.model, 1.5 * 0.95);  // lambda(beta) makes it clearly smaller than 1 + gamma
}

// When a combined load slides the box, the slip twist (v, rho omega) is normal to the ellipse:
// parallel to (f_t / (mu N), m_z / m_z,max). Measured: at most 0.012 degrees; bounded at 0.04.
TEST(PinchSliding, SlipTwistIsNormalToTheEllipse) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (double theta : {15.0, 45.0, 75.0}) {
      PinchSceneOptions o;
      o.fingertip.shape = shape;
      o.load_angle_deg = theta;
      const PinchResult r = run_pinch(o, onset_only());
      ASSERT_TRUE(r.normality_angle_deg.has_value());
      EXPECT_LE(*r.normality_angle_deg, 0.04) << "theta " << theta;
      std::printf("%s theta %g: normality %.4f deg\n", shape == FingertipShape::hemisphere ? "sphere" : "cylinder",
                  theta, *r.normality_angle_deg);
    }
  }
}

}  // namespace
}  // namespace softfinger::sim
