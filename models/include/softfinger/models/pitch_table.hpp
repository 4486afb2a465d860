#pragma once
// The characteristic pitch lambda(k, beta) = m_z,max / (a mu N) of a rectangular patch
// (hemicylinder, docs/model.md section 5, paper Eq. 18), tabulated once so that the solver's use
// of the soft-finger law (soft_finger_law.hpp) never integrates inside an iteration.
//
// Table. Nodes u_i = ln(beta_i) evenly spaced over [ln beta_min, ln beta_max] with
// kNodesPerDecade per decade; values v_i = ln(lambda(k, beta_i)) from
// rectangle_pitch (converged quadrature, 1e-10). Between nodes: 4-point Lagrange
// interpolation of v in u (cubic; error ~ h^4 v''''/24 with h = ln(10)/kNodesPerDecade). ln/ln
// is used because lambda ~ beta/2 for long patches, which is linear in log-log and so
// interpolated almost exactly.
//
// Accuracy: relative error below 1e-6 over [beta_min, beta_max] (measured 3e-7 for k = 1, 2, 4,
// inf), checked against the integration at off-node points by tests/models/pitch_table_test.cpp
// (1e-4 is required). Outside the range (where models/ does not integrate): beta < beta_min
// returns lambda(beta_min), the strip limit (error below 1e-5, bounded in the test);
// beta > beta_max continues with the long-patch asymptote lambda(beta_max) + (beta - beta_max)/2
// (m_z -> mu N l / 2; the slope at beta_max is 1/2 to 1e-4). The pinch scene's beta runs from
// 0.5 (1000 N) to 150 (0.01 N).
#include <array>

namespace softfinger::models {

class PitchTable {
 public:
  static constexpr double kBetaMin = 1e-3;
  static constexpr double kBetaMax = 1e3;
  static constexpr int kNodesPerDecade = 32;
  static constexpr int kNodes = 6 * kNodesPerDecade + 1;  // 6 decades

  // Builds the table for shape factor k (0 < k <= inf) with about kNodes integrations.
  // Throws std::invalid_argument naming k otherwise.
  explicit PitchTable(double k);

  // The table of k, built on first use and kept for the life of the program (thread-safe).
  static const PitchTable& shared(double k);

  double k() const { return k_; }
  // lambda(k, beta) for beta >= 0 (dimensionless). No allocation, no integration.
  double operator()(double beta) const;
  // ln(lambda) for ln(beta) (any finite value): the solver's form, one interpolation and no
  // transcendental call (the solver already works with logarithms of N and a).
  // With slope: also d ln(lambda) / d ln(beta) there.
  double log_pitch(double log_beta, double* slope = nullptr) const;

 private:
  double k_;
  double u0_;  // ln(kBetaMin)
  double h_;   // node spacing in ln(beta)
  std::array<double, kNodes> log_pitch_;
};

}  // namespace softfinger::models
