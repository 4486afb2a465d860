#include "softfinger/plugin/grasp_block.hpp"

#include <cmath>

#include "pivoted_ldlt.hpp"

namespace softfinger::plugin {

// H_s^+ from H_s's rank-revealing factor (pivoted_ldlt.hpp): P H_s P^T = B D B^T, with B the
// first r columns of L (full column rank) and D their pivots, once the pivots below 1e-6 of the
// first are dropped. Then H_s^+ = P^T X D^-1 X^T P with X = B (B^T B)^-1, the pseudo-inverse of a
// full-rank factorisation. It costs a few hundred multiplications for two patches, a tenth of an
// eigendecomposition, and gives the same matrix wherever the dropped pivots are the ones an
// eigenvalue cut-off would drop: the grasp's internal twist is null to rounding (1e-12 of the
// largest eigenvalue in grasp_block_test.cpp), the softest real mode is far above the cut-off.
namespace {

template <int kN>
void share_evenly(const GraspBlock::Matrix& H, const GraspBlock::Vector& scale, GraspBlock::Matrix& sharing) {
  constexpr int kMaxRows = GraspBlock::kMaxRows;
  const int n = kN > 0 ? kN : int(H.rows());
  double s[kMaxRows];
  for (int i = 0; i < n; ++i) s[i] = std::sqrt(scale(i));
  // H_s's lower triangle, then its factor in place (the sizes are small: plain loops, no
  // run-time-sized products).
  double a[kMaxRows][kMaxRows];  // a[j][i]: column j
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) a[j][i] = s[i] * 0.5 * (H(i, j) + H(j, i)) * s[j];
  int permutation[kMaxRows];
  double pivot_inverse[kMaxRows];
  const int r = detail::pivoted_ldlt(
      n, [&a](int i, int j) -> double& { return a[j][i]; }, permutation, pivot_inverse, 1e-6);
  // B, dense (n x r): L's first r columns with their unit diagonal.
  double b[kMaxRows][kMaxRows];  // b[k][j]
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < r; ++j) b[k][j] = k == j ? 1.0 : (k > j ? a[j][k] : 0.0);
  // Cholesky factor C of the Gram matrix B^T B (r x r, positive definite: B has full column rank).
  double c[kMaxRows][kMaxRows];  // c[i][j], j <= i
  for (int i = 0; i < r; ++i)
    for (int j = 0; j <= i; ++j) {
      double sum = 0.0;
      for (int k = i; k < n; ++k) sum += b[k][i] * b[k][j];  // B's column i is zero above row i
      for (int k = 0; k < j; ++k) sum -= c[i][k] * c[j][k];
      c[i][j] = i == j ? std::sqrt(sum) : sum / c[j][j];
    }
  // X = B (B^T B)^-1, row by row: X_k^T solves C C^T x = B_k^T (B's row k), then each row scaled
  // by D^-1/2 so that X D^-1 X^T is a plain Gram product.
  double root_pivot_inverse[kMaxRows];
  for (int i = 0; i < r; ++i) root_pivot_inverse[i] = std::sqrt(pivot_inverse[i]);
  double x[kMaxRows][kMaxRows];  // x[k][j]
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < r; ++i) {
      double sum = b[k][i];
      for (int j = 0; j < i; ++j) sum -= c[i][j] * x[k][j];
      x[k][i] = sum / c[i][i];
    }
    for (int i = r - 1; i >= 0; --i) {
      double sum = x[k][i];
      for (int j = i + 1; j < r; ++j) sum -= c[j][i] * x[k][j];
      x[k][i] = sum / c[i][i];
    }
    for (int i = 0; i < r; ++i) x[k][i] *= root_pivot_inverse[i];
  }
  // S P^T X D^-1 X^T P S, symmetric: the upper triangle, mirrored.
  sharing.resize(n, n);
  for (int q = 0; q < n; ++q)
    for (int p = 0; p <= q; ++p) {
      double sum = 0.0;
      for (int j = 0; j < r; ++j) sum += x[p][j] * x[q][j];
      const int row = permutation[p], column = permutation[q];
      const double value = s[row] * sum * s[column];
      sharing(row, column) = value;
      sharing(column, row) = value;
    }
}

}  // namespace

void GraspBlock::prepare(const Matrix& H, const Vector& scale) {
  rows = int(H.rows());
  effective_mass = H;
  // Two patches, the common grasp, with the size known at compile time (the loops unrolled).
  if (rows == 6)
    share_evenly<6>(H, scale, sharing);
  else
    share_evenly<0>(H, scale, sharing);
}

GraspBlock::Vector GraspBlock::stick(const Vector& impulse, const Vector& twist) const {
  // The sizes are known only at run time (3 per patch), where Eigen's general matrix-vector
  // kernels cost more than these small products: two patches, the common grasp, take Eigen's
  // fixed-size 6x6 products, others plain loops.
  if (rows == 6) {
    using Matrix6 = Eigen::Matrix<double, 6, 6>;
    using Vector6 = Eigen::Matrix<double, 6, 1>;
    const Eigen::Map<const Matrix6> H(effective_mass.data()), sharing6(sharing.data());
    const Vector6 target = H * Eigen::Map<const Vector6>(impulse.data()) - Eigen::Map<const Vector6>(twist.data());
    return Vector(sharing6 * target);
  }
  const int n = rows;
  double target[kMaxRows];
  for (int i = 0; i < n; ++i) target[i] = -twist(i);
  for (int j = 0; j < n; ++j) {
    const double p_j = impulse(j);
    for (int i = 0; i < n; ++i) target[i] += effective_mass(i, j) * p_j;
  }
  Vector out = Vector::Zero(n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out(i) += sharing(i, j) * target[j];
  return out;
}

}  // namespace softfinger::plugin
