#pragma once
// The shape of a Hertz ellipse against its curvature ratio (docs/model.md section 8), tabulated
// once, so that a solver sizing a patch on a moving curved contact every step does not solve the
// elliptic-integral equation each time (hertz_contact.hpp, HertzSolution::table).
//
// Both things Hertz needs of the ratio B/A depend on it alone: b/a = k, the root of
//   B/A = ((a/b)^2 E(e) - K(e)) / (K(e) - E(e)),   e^2 = 1 - k^2,
// and the size factor q = (K - E)/e^2 in a^3 = 3 N q / (2 pi E* A).
//
// Table. Nodes u_i = ln(B/A)_i evenly spaced over [0, kMaxLogRatio], kNodesPerUnit per unit of
// ln(B/A); values ln k and ln q at each from the exact solution (hertz_axis_ratio and
// hertz_size_factor). Between nodes: 4-point Lagrange interpolation in u (cubic, lagrange.hpp).
// In u both are smooth over the whole range and vary slowly: k ~ 1 - (2/3) u and q ~ (pi/4)
// (1 + u/2) at the disc, ln k ~ -u/2 - ln(ln(4/k) - 1)/2 and q ~ ln(4/k) - 1 at thin ellipses;
// |d ln k/du| <= 2/3 and |d ln q/du| <= 1/2 everywhere (measured, the disc's values).
//
// Accuracy: relative error below 5e-10 in k and 2e-9 in q over the range (measured 1.0e-10 and
// 4.6e-10, both at u < 2, where the functions curve most, below 8e-11 beyond; 1.6e-9 and 7.6e-9
// with half the nodes), and so at most 7e-10 in a (q^(1/3)) and 1.2e-9 in b (k a); through
// hertz_contact over the solver's contacts measured 1e-10. Checked against the exact solution at
// off-node points by tests/models/hertz_shape_table_test.cpp. Above kMaxLogRatio (b/a below
// 2e-6) hertz_contact solves instead.
#include <array>

namespace softfinger::models {

class HertzShapeTable {
 public:
  static constexpr int kNodesPerUnit = 40;
  static constexpr double kMaxLogRatio = 24.0;  // B/A up to 2.6e10
  static constexpr int kNodes = 24 * kNodesPerUnit + 1;

  // The table, built on first use (about a millisecond) and kept for the life of the program
  // (thread-safe).
  static const HertzShapeTable& shared();

  struct Shape {
    double axis_ratio;   // b/a = k, in (0, 1]
    double size_factor;  // q = (K - E)/e^2, pi/4 at the disc
  };
  // The shape at ln(B/A) in [0, kMaxLogRatio]; u = 0 gives the disc (1, and pi/4 to rounding). No
  // allocation, no elliptic integral: one interpolation of each and two exp. Throws
  // std::invalid_argument naming log_curvature_ratio outside the range or NaN.
  Shape operator()(double log_curvature_ratio) const;

 private:
  HertzShapeTable();
  std::array<double, kNodes> log_axis_ratio_;
  std::array<double, kNodes> log_size_factor_;
};

}  // namespace softfinger::models
