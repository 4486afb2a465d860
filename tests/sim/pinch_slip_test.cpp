// Slip onset, force dependence and sliding direction in the pinch scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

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

// |s_slip - 1| <= 0.01 for every load direction, shape and grip force (the tolerance).
// The measurement's own lag (sim/pinch_scene.hpp) is under 0.2 % in these scenes, so a solver
// error of 1 % would show.
void check_onsets(FingertipShape shape, Params params) {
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
      EXPECT_NEAR(*r.slip_load_fraction, 1.0, 0.01) << "N " << N << " theta " << theta;
      worst = std::max(worst, std::abs(*r.slip_load_fraction - 1.0));
    }
  }
  std::printf("worst |s - 1| = %.5f\n", worst);
}

TEST(PinchSlip, HemicylinderDefaults) { check_onsets(FingertipShape::hemicylinder, {0.8, 2.0}); }
TEST(PinchSlip, HemisphereDefaults) { check_onsets(FingertipShape::hemisphere, {0.8, 2.0}); }
TEST(PinchSlip, HemicylinderOtherMuAndK) { check_onsets(FingertipShape::hemicylinder, {0.5, 4.0}); }
TEST(PinchSlip, HemisphereOtherMuAndK) { check_onsets(FingertipShape::hemisphere, {0.5, 4.0}); }

// Slope of log(torque held at onset) against log(N), least squares over 1..20 N.
struct TorqueFit {
  double measured;  // from the measured onsets
  double model;     // from the model's capacity alone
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
    ym.push_back(std::log(r.capacity.torque));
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
  EXPECT_NEAR(fit.measured / expected, 1.0, 0.01);  // the 1 %
}

// For the hemicylinder beta = l / a falls as N grows and lambda(beta) with it, so the model
// itself predicts an exponent below 1 + gamma = 1.5 (a long patch: m_z,max -> mu N l / 2, linear
// in N). The simulation must reproduce the model's exponent; that it differs from 1 + gamma is
// the model, and is checked too so that the difference stays documented.
TEST(PinchForceDependence, HemicylinderFollowsTheModelsExponent) {
  const TorqueFit fit = torque_exponent(FingertipShape::hemicylinder);
  std::printf("hemicylinder: fitted exponent %.5f, model %.5f, 1 + gamma = 1.5\n", fit.measured, fit.model);
  EXPECT_NEAR(fit.measured / fit.model, 1.0, 0.01);
  EXPECT_LT(fit.model, 1.5 * 0.95);  // lambda(beta) makes it clearly smaller than 1 + gamma
}

// When a combined load slides the box, the slip twist (v, rho omega) is normal to the ellipse:
// parallel to (f_t / (mu N), m_z / m_z,max). 5 degrees is the bound.
TEST(PinchSliding, SlipTwistIsNormalToTheEllipse) {
  for (FingertipShape shape : {FingertipShape::hemicylinder, FingertipShape::hemisphere}) {
    for (double theta : {15.0, 45.0, 75.0}) {
      PinchSceneOptions o;
      o.fingertip.shape = shape;
      o.load_angle_deg = theta;
      const PinchResult r = run_pinch(o, onset_only());
      ASSERT_TRUE(r.normality_angle_deg.has_value());
      EXPECT_LE(*r.normality_angle_deg, 5.0) << "theta " << theta;
      std::printf("%s theta %g: normality %.4f deg\n", shape == FingertipShape::hemisphere ? "sphere" : "cylinder",
                  theta, *r.normality_angle_deg);
    }
  }
}

}  // namespace
}  // namespace softfinger::sim
