#pragma once
// The characteristic pitch lambda(k, b/a) = m_z,max / (a mu N) of an elliptical patch
// (elliptical_patch.hpp, docs/model.md section 5, "Elliptical patches"), tabulated once per k
// as PitchTable is for the rectangle, so that a solver never integrates inside an iteration.
//
// Table. Nodes u_i = ln(b/a)_i evenly spaced over [ln kAspectMin, 0] with kNodesPerDecade per
// decade; values v_i = ln(lambda(k, (b/a)_i)) from ellipse_pitch (converged quadrature, 1e-10).
// Between nodes: 4-point Lagrange interpolation of v in u (cubic). ln(b/a) rather than b/a
// because lambda(b/a) = lambda_disc (2/pi) E(1 - (b/a)^2) carries a (b/a)^2 ln(b/a) term at thin
// ellipses, whose second derivative in b/a is unbounded; in ln(b/a) it is smooth and tends to a
// constant. The ratio lambda(k, b/a) / lambda(k, 1) does not depend on k (the radial and angular
// integrals separate), so neither does the table's relative error.
//
// Accuracy: relative error below 5e-8 over [kAspectMin, 1] (measured 1.5e-8 for k = 2 and
// 1.3e-8 for k = 1, 4, inf; 4.3e-7 with half the nodes), checked against the integration at
// off-node points by tests/models/ellipse_pitch_table_test.cpp. Below kAspectMin the table
// returns lambda(kAspectMin), above the thin-ellipse limit lambda_disc 2/pi by the relative
// (b/a)^2 (ln(16 (a/b)^2) - 1) / 4 = 5.05e-8 (E(m) next to m = 1), and so within that of
// every thinner ellipse.
#include <array>

namespace softfinger::models {

class EllipsePitchTable {
 public:
  static constexpr double kAspectMin = 1e-4;
  static constexpr int kNodesPerDecade = 64;
  static constexpr int kNodes = 4 * kNodesPerDecade + 1;  // 4 decades

  // Builds the table for shape factor k (0.1 <= k <= inf) with kNodes integrations.
  // Throws std::invalid_argument naming k otherwise.
  explicit EllipsePitchTable(double k);

  // The table of k, built on first use and kept for the life of the program (thread-safe).
  static const EllipsePitchTable& shared(double k);

  double k() const { return k_; }
  // lambda(k, b/a) for 0 < b/a <= 1 (dimensionless). No allocation, no integration. Throws
  // std::invalid_argument naming the aspect outside (0, 1] or NaN.
  double operator()(double aspect) const;
  // ln(lambda) for ln(b/a) <= 0: the solver's form, one interpolation and no transcendental
  // call. With slope: also d ln(lambda) / d ln(b/a) there (0 below the range).
  double log_pitch(double log_aspect, double* slope = nullptr) const;

 private:
  double k_;
  double u0_;  // ln(kAspectMin)
  double h_;   // node spacing in ln(b/a)
  std::array<double, kNodes> log_pitch_;
};

}  // namespace softfinger::models
