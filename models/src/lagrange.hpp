#pragma once
// 4-point Lagrange interpolation on evenly spaced nodes (cubic), private to models/: the
// interpolation of the pitch tables (pitch_table.hpp, ellipse_pitch_table.hpp).
#include <algorithm>

namespace softfinger::models::detail {

// The value at x (in node units: node i at x = i) from values[0 .. count - 1], count >= 4, x in
// [0, count - 1]; with slope, also d/dx there. The four nodes around x, shifted inwards at the
// ends of the table.
inline double cubic_lagrange(const double* values, int count, double x, double* slope = nullptr) {
  const int first = std::clamp(static_cast<int>(x) - 1, 0, count - 4);
  const double t = x - first;  // in [0, 3]
  const double* v = values + first;
  // Lagrange basis on nodes 0, 1, 2, 3.
  const double l0 = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0;
  const double l1 = t * (t - 2.0) * (t - 3.0) / 2.0;
  const double l2 = -t * (t - 1.0) * (t - 3.0) / 2.0;
  const double l3 = t * (t - 1.0) * (t - 2.0) / 6.0;
  if (slope) {
    const double d0 = -((t - 2.0) * (t - 3.0) + (t - 1.0) * (t - 3.0) + (t - 1.0) * (t - 2.0)) / 6.0;
    const double d1 = ((t - 2.0) * (t - 3.0) + t * (t - 3.0) + t * (t - 2.0)) / 2.0;
    const double d2 = -((t - 1.0) * (t - 3.0) + t * (t - 3.0) + t * (t - 1.0)) / 2.0;
    const double d3 = ((t - 1.0) * (t - 2.0) + t * (t - 2.0) + t * (t - 1.0)) / 6.0;
    *slope = d0 * v[0] + d1 * v[1] + d2 * v[2] + d3 * v[3];
  }
  return l0 * v[0] + l1 * v[1] + l2 * v[2] + l3 * v[3];
}

}  // namespace softfinger::models::detail
