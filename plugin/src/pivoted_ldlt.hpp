#pragma once
// P A P^T = L D L^T of a symmetric positive semi-definite matrix, with diagonal pivoting: at each
// step the largest diagonal entry of what is left (the Schur complement) is eliminated next. The
// pivots then only fall, so once one is at most `cutoff` times the first, so is everything left
// (|A_ij| <= sqrt(A_ii A_jj) in a semi-definite matrix): those rows are dependent on the ones
// before, to that precision, and their pivots are taken as zero. This makes the factor
// rank-revealing, which the joint blocks rely on: redundant joint rows, and the internal twist of
// a grasp, are exactly such directions.
#include <utility>

namespace softfinger::plugin::detail {

inline constexpr int kMaxPivotedLdltSize = 64;

// a(i, j), i >= j, is a reference to the matrix's lower triangle; it is overwritten with L's
// strict lower triangle (unit diagonal, zero in the columns at and past the rank) and D on the
// diagonal. permutation[k] is the original row at position k; pivot_inverse[k] is 1 / D_k, or 0
// past the rank. Returns the rank. n <= kMaxPivotedLdltSize.
template <class Lower>
int pivoted_ldlt(int n, Lower&& a, int* permutation, double* pivot_inverse, double cutoff) {
  for (int i = 0; i < n; ++i) permutation[i] = i;
  double first = 0.0;
  int rank = n;
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (a(i, i) > a(p, p)) p = i;
    if (p != k) {  // swap rows and columns k and p of the symmetric matrix held in its lower part
      std::swap(permutation[k], permutation[p]);
      std::swap(a(k, k), a(p, p));
      for (int j = 0; j < k; ++j) std::swap(a(k, j), a(p, j));
      for (int i = k + 1; i < p; ++i) std::swap(a(i, k), a(p, i));
      for (int i = p + 1; i < n; ++i) std::swap(a(i, k), a(i, p));
    }
    const double pivot = a(k, k);
    if (k == 0) first = pivot;
    if (!(pivot > cutoff * first)) {
      rank = k;
      break;
    }
    const double inverse = 1.0 / pivot;
    pivot_inverse[k] = inverse;
    // Trailing update A_ij -= A_ik A_jk / pivot, then column k becomes L's. Only the nonzero
    // A_ik take part: a joint block couples only the rows that share a body, and a zero A_ik
    // changes nothing, so this is the dense update to the bit at the cost of the sparse one.
    int nonzero[kMaxPivotedLdltSize];
    int count = 0;
    for (int i = k + 1; i < n; ++i)
      if (a(i, k) != 0.0) nonzero[count++] = i;
    for (int e = 0; e < count; ++e) {
      const int j = nonzero[e];
      const double scale = a(j, k) * inverse;
      for (int f = e; f < count; ++f) a(nonzero[f], j) -= a(nonzero[f], k) * scale;
    }
    for (int e = 0; e < count; ++e) a(nonzero[e], k) *= inverse;
  }
  for (int j = rank; j < n; ++j) {
    pivot_inverse[j] = 0.0;
    for (int i = j + 1; i < n; ++i) a(i, j) = 0.0;
  }
  return rank;
}

}  // namespace softfinger::plugin::detail
