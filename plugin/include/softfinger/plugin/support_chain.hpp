#pragma once
// The joint rows that hold a fingertip: solved together with its patch.
//
// Why. A fingertip is usually a light link on a finger on a palm. The moment and the tangential
// force a patch takes from the object have to reach the palm through the fingertip's and the
// finger's joint rows. Solved one row after another (Gauss-Seidel), each iteration passes on
// only part of it: for an object of inertia I_o on a link of inertia I_l fixed to the palm, the
// error left after one sweep is I_o / (I_o + I_l) of the error before it (0.87 for the prepared
// grippers' box on its finger, 0.997 on the fingertip link alone), so at Bullet's default 10
// iterations the grasp creeps and rocks, and a warm start that the patch takes over from the
// previous step is not carried by the joints, which have none (Bullet never warm-starts joint
// rows).
//
// What. The support chain of a patch is the set of bilateral joint rows (bounds +-infinity: the
// locked directions of joints; not motors or limits) reachable from the fingertip through
// movable bodies, stopping at static or kinematic bodies and never entering the object. With
// those rows c and the patch rows p as one block, and the joint rows solved exactly (A dl_c =
// -r_c - G^T dp), the patch sees the effective mass and twist
//
//     K' = K - G A^-1 G^T,   w' = w - G A^-1 r_c,
//
// (the Schur complement of A, the rows' Delassus matrix plus their CFM), and each patch change dp
// comes with the joint impulses dl_c = -A^-1 (r_c + G^T dp) that keep the chain's rows satisfied.
// G = J_p M^-1 J_c^T couples the patch's rows with the chain's through the bodies they share.
#include <BulletDynamics/ConstraintSolver/btSolverBody.h>
#include <BulletDynamics/ConstraintSolver/btSolverConstraint.h>

#include <Eigen/Core>

#include <cstddef>

namespace softfinger::plugin {

// Largest number of joint rows in one chain; beyond it the nearest rows (breadth first from the
// fingertip) are kept, which still is a valid block of the Gauss-Seidel sweep.
inline constexpr int kMaxSupportRows = 40;

// One side of a solver row (a joint's, a contact's or a patch's): its Jacobian J_b on one body
// and the velocity change per unit impulse M_b^-1 J_b^T exactly as Bullet applies it. body is
// the solver body's index; a side on Bullet's fixed body has zero Jacobian and response.
struct RowSide {
  int body = -1;
  Eigen::Matrix<double, 6, 1> jacobian;  // set by the row's gather (zero on the fixed body)
  Eigen::Matrix<double, 6, 1> response;
};

// Adds impulse to a Bullet row's accumulated impulse and applies it to its bodies as Bullet does.
void apply_row_impulse(btSolverConstraint& row, btAlignedObjectArray<btSolverBody>& bodies, btScalar impulse);

// A Bullet row's velocity error along its Jacobian at the bodies' current velocities, with its
// bias and CFM: zero where Bullet's own solve of the row would change nothing; the row's own
// update would be -error * m_jacDiagABInv.
double row_velocity_error(const btSolverConstraint& row, const btAlignedObjectArray<btSolverBody>& bodies);
// The two sides (A, B) of one of Bullet's rows.
void row_sides(const btSolverConstraint& row, const btAlignedObjectArray<btSolverBody>& bodies, RowSide (&sides)[2]);
// J_i M^-1 J_j^T of two of Bullet's rows, from their sides (through the bodies they share).
double row_pair_coupling(const RowSide (&i)[2], const RowSide (&j)[2]);

// Products of a few rows M (r x n, Eigen column-major, stored packed: r values a column) with the
// chain's vectors, as plain loops over the columns: the sizes are known only at run time, and
// Eigen's general kernels for that case cost more than these small products themselves.
// out[0..r) -= M v.
template <class Rows, class Chain>
void subtract_product(const Rows& m, const Chain& v, double* out) {
  const int r = int(m.rows()), n = int(m.cols());
  for (int j = 0; j < n; ++j) {
    const double v_j = v(j);
    const double* column = m.data() + std::ptrdiff_t(j) * r;
    for (int i = 0; i < r; ++i) out[i] -= column[i] * v_j;
  }
}
// v += M^T d, d of r values.
template <class Rows, class Chain>
void add_transpose_product(const Rows& m, const double* d, Chain& v) {
  const int r = int(m.rows()), n = int(m.cols());
  for (int j = 0; j < n; ++j) {
    const double* column = m.data() + std::ptrdiff_t(j) * r;
    double sum = 0.0;
    for (int i = 0; i < r; ++i) sum += column[i] * d[i];
    v(j) += sum;
  }
}
// out (r x r, column-major with leading dimension ld) -= A B^T for two r x n row blocks.
template <class Rows>
void subtract_outer_product(const Rows& a, const Rows& b, double* out, int ld) {
  const int r = int(a.rows()), n = int(a.cols());
  for (int j = 0; j < n; ++j) {
    const double* a_j = a.data() + std::ptrdiff_t(j) * r;
    const double* b_j = b.data() + std::ptrdiff_t(j) * r;
    for (int q = 0; q < r; ++q)
      for (int p = 0; p < r; ++p) out[p + q * ld] -= a_j[p] * b_j[q];
  }
}

struct SupportChain {
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSupportRows, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSupportRows, kMaxSupportRows>;
  using Coupling = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxSupportRows>;

  int count = 0;
  int rows[kMaxSupportRows];  // indices into Bullet's non-contact row pool
  RowSide sides[kMaxSupportRows][2];

  // Finds the chain of the fingertips' solver bodies (never crossing the object's) among
  // Bullet's joint rows of this solve, breadth first from the fingertips, and factorises A.
  void gather(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
              const btAlignedObjectArray<btSolverBody>& bodies, const int* fingertip_bodies,
              int fingertip_count, int object_body);

  // A^+ b: A^-1 b, with the redundant rows' pivots taken as zero (see gather).
  Vector solve(const Vector& b) const;
  // The same on count values at b, into x (b and x may be the same).
  void solve_into(const double* b, double* x) const;
  // (A^+ M^T)^T = M A^+ for a patch's three rows M (A is symmetric).
  Coupling solve_rows(const Coupling& m) const;

  // G for the patch rows of one fingertip, from the patch's Jacobian on the fingertip J_f
  // (patch_jacobian, patch_block.hpp), entered with the sign it has in the patch twist: minus.
  Coupling coupling(int fingertip_body, const Eigen::Matrix<double, 3, 6>& fingertip_jacobian) const;

  // J_c M^-1 J_r^T: how an impulse on another row r changes the chain rows' velocity errors.
  Vector coupling_to(const RowSide (&row)[2]) const;

  // r_c: each row's velocity error (m/s or rad/s along its Jacobian) at the bodies' current
  // velocities, including its bias and CFM (zero when Bullet's own row solve would change
  // nothing).
  Vector residual(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                  const btAlignedObjectArray<btSolverBody>& bodies) const;

  // Applies dl_c = -A^-1 load to the rows (their accumulated impulses) and bodies; load is
  // r_c + G^T dp for a patch change dp.
  void carry(btAlignedObjectArray<btSolverConstraint>& joint_rows, btAlignedObjectArray<btSolverBody>& bodies,
             const Vector& load) const;

 private:
  void build_delassus(const btAlignedObjectArray<btSolverConstraint>& joint_rows);
  void factorise();

  // A's lower triangle (column j from its diagonal down: lower_[j][i] = A_ij, i >= j), then its
  // factor P A P^T = L D L^T in place: L's strict lower triangle (unit diagonal) in the permuted
  // order; D^+ in pivot_inverse_, P as the row each position took.
  double& lower(int i, int j) { return lower_[j][i]; }  // i >= j
  double lower_[kMaxSupportRows][kMaxSupportRows];
  double pivot_inverse_[kMaxSupportRows];
  int permutation_[kMaxSupportRows];
  // L's nonzero entries, column by column (rows ascending): A couples only the rows that share a
  // body, and the pivots go from the light links inwards, so most of L is zero. The solves run
  // over these entries only, in the order the dense loops would take them (the skipped terms are
  // exact zeros: the same result to the bit).
  static constexpr int kMaxFactorEntries = kMaxSupportRows * (kMaxSupportRows - 1) / 2;
  int column_start_[kMaxSupportRows + 1];
  int entry_row_[kMaxFactorEntries];
  double entry_value_[kMaxFactorEntries];
};

// One patch with its chain: G, G A^-1 and the Schur term G A^-1 G^T. The chain is its own, or
// that of the grasp the patch belongs to (the rows behind all of the grasp's fingertips: a
// larger block, as exact, and factorised once for all its patches).
struct PatchSupport {
  SupportChain own;
  const SupportChain* shared = nullptr;
  SupportChain::Coupling coupling;  // G
  SupportChain::Coupling response;  // G A^-1

  const SupportChain& chain() const { return shared != nullptr ? *shared : own; }

  // With shared == nullptr gathers the patch's own chain. Returns G A^-1 G^T (zero without one).
  Eigen::Matrix3d prepare(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                          const btAlignedObjectArray<btSolverBody>& bodies, const SupportChain* shared_chain,
                          int fingertip_body, int object_body,
                          const Eigen::Matrix<double, 3, 6>& fingertip_jacobian);
};

}  // namespace softfinger::plugin
