#include "softfinger/plugin/support_chain.hpp"

#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <algorithm>
#include <cmath>

#include "pivoted_ldlt.hpp"

namespace softfinger::plugin {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 stack(const btVector3& linear, const btVector3& angular) {
  Vector6 v;
  v << linear.x(), linear.y(), linear.z(), angular.x(), angular.y(), angular.z();
  return v;
}

// A body the joints can move: not Bullet's shared fixed body, not static or kinematic.
bool movable(const btSolverBody& body) {
  if (body.m_originalBody == nullptr) return false;
  const btMatrix3x3& inertia = body.m_originalBody->getInvInertiaTensorWorld();
  return body.m_invMass.length2() > 0 || inertia[0].length2() + inertia[1].length2() + inertia[2].length2() > 0;
}

// Locked directions of joints only: a motor or a limit has finite or one-sided bounds, and
// solving it as an equality would let it pull where it may only push.
bool bilateral(const btSolverConstraint& row) {
  return row.m_lowerLimit <= -BT_LARGE_FLOAT && row.m_upperLimit >= BT_LARGE_FLOAT && row.m_jacDiagABInv != 0;
}

// Side A (a = true) or B of one of Bullet's rows.
RowSide row_side(const btSolverConstraint& row, const btAlignedObjectArray<btSolverBody>& bodies, bool a) {
  RowSide s;
  s.body = a ? row.m_solverBodyIdA : row.m_solverBodyIdB;
  const btSolverBody& b = bodies[s.body];
  if (!movable(b)) {  // the fixed body, a static or kinematic one: no velocity change, no response
    s.body = -1;
    s.jacobian.setZero();
    s.response.setZero();
    return s;
  }
  const btVector3& normal = a ? row.m_contactNormal1 : row.m_contactNormal2;
  const btVector3& arm_cross_normal = a ? row.m_relpos1CrossNormal : row.m_relpos2CrossNormal;
  const btVector3& angular = a ? row.m_angularComponentA : row.m_angularComponentB;
  // btSolverBody::internalApplyImpulse: inverse mass and linear factor on the linear part, the
  // row's angular component times the angular factor.
  s.jacobian = stack(normal, arm_cross_normal);
  s.response = stack(normal * b.m_invMass * b.m_linearFactor, angular * b.m_angularFactor);
  return s;
}

}  // namespace

namespace {

// The row's velocity error as row_velocity_error gives it, reading only the sides that can move
// (side.body >= 0): a static or kinematic body's velocity change stays zero, so the terms left
// out are exact zeros and the sum is the same to the bit.
double chain_row_error(const btSolverConstraint& row, const RowSide (&sides)[2],
                       const btAlignedObjectArray<btSolverBody>& bodies) {
  btScalar velocity = 0;
  if (sides[0].body >= 0) {
    const btSolverBody& a = bodies[row.m_solverBodyIdA];
    velocity += row.m_contactNormal1.dot(a.m_deltaLinearVelocity);
    velocity += row.m_relpos1CrossNormal.dot(a.m_deltaAngularVelocity);
  }
  if (sides[1].body >= 0) {
    const btSolverBody& b = bodies[row.m_solverBodyIdB];
    velocity += row.m_contactNormal2.dot(b.m_deltaLinearVelocity);
    velocity += row.m_relpos2CrossNormal.dot(b.m_deltaAngularVelocity);
  }
  return double(velocity) +
         (double(row.m_cfm) * double(row.m_appliedImpulse) - double(row.m_rhs)) / double(row.m_jacDiagABInv);
}

// Adds impulse to a chain row as apply_row_impulse does, to the sides that can move only (the
// others' response is zero: they would add exact zeros).
void apply_chain_row_impulse(btSolverConstraint& row, const RowSide (&sides)[2],
                             btAlignedObjectArray<btSolverBody>& bodies, btScalar impulse) {
  row.m_appliedImpulse += impulse;
  if (sides[0].body >= 0) {
    btSolverBody& a = bodies[row.m_solverBodyIdA];
    a.internalApplyImpulse(row.m_contactNormal1 * a.internalGetInvMass(), row.m_angularComponentA, impulse);
  }
  if (sides[1].body >= 0) {
    btSolverBody& b = bodies[row.m_solverBodyIdB];
    b.internalApplyImpulse(row.m_contactNormal2 * b.internalGetInvMass(), row.m_angularComponentB, impulse);
  }
}

}  // namespace

// Bullet's fixed point of a row, rhs = lambda cfm + (J dv) jacDiagABInv, written as
// J dv + (cfm lambda - rhs) / jacDiagABInv (zero when Bullet's own row solve changes nothing).
double row_velocity_error(const btSolverConstraint& row, const btAlignedObjectArray<btSolverBody>& bodies) {
  const btSolverBody& a = bodies[row.m_solverBodyIdA];
  const btSolverBody& b = bodies[row.m_solverBodyIdB];
  // Bullet's rows see only the velocity change of this solve (the rest is in m_rhs).
  const btScalar velocity = row.m_contactNormal1.dot(a.m_deltaLinearVelocity) +
                            row.m_relpos1CrossNormal.dot(a.m_deltaAngularVelocity) +
                            row.m_contactNormal2.dot(b.m_deltaLinearVelocity) +
                            row.m_relpos2CrossNormal.dot(b.m_deltaAngularVelocity);
  return double(velocity) +
         (double(row.m_cfm) * double(row.m_appliedImpulse) - double(row.m_rhs)) / double(row.m_jacDiagABInv);
}

void row_sides(const btSolverConstraint& row, const btAlignedObjectArray<btSolverBody>& bodies, RowSide (&sides)[2]) {
  sides[0] = row_side(row, bodies, true);
  sides[1] = row_side(row, bodies, false);
}

// sum over the sides of two rows that act on the same body of J_i . M^-1 J_j^T.
double row_pair_coupling(const RowSide (&i)[2], const RowSide (&j)[2]) {
  double sum = 0.0;
  for (const RowSide& si : i)
    for (const RowSide& sj : j)
      if (si.body == sj.body && si.body >= 0) sum += si.jacobian.dot(sj.response);
  return sum;
}

SupportChain::Vector SupportChain::coupling_to(const RowSide (&row)[2]) const {
  Vector c(count);
  for (int j = 0; j < count; ++j) c(j) = row_pair_coupling(sides[j], row);
  return c;
}

void apply_row_impulse(btSolverConstraint& row, btAlignedObjectArray<btSolverBody>& bodies, btScalar impulse) {
  row.m_appliedImpulse += impulse;
  btSolverBody& a = bodies[row.m_solverBodyIdA];
  btSolverBody& b = bodies[row.m_solverBodyIdB];
  a.internalApplyImpulse(row.m_contactNormal1 * a.internalGetInvMass(), row.m_angularComponentA, impulse);
  b.internalApplyImpulse(row.m_contactNormal2 * b.internalGetInvMass(), row.m_angularComponentB, impulse);
}

void SupportChain::gather(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                          const btAlignedObjectArray<btSolverBody>& bodies, const int* fingertip_bodies,
                          int fingertip_count, int object_body) {
  count = 0;
  int queue[kMaxSupportRows + 8];
  int head = 0, tail = 0;
  const auto queued = [&](int body) {
    for (int i = 0; i < tail; ++i)
      if (queue[i] == body) return true;
    return false;
  };
  for (int i = 0; i < fingertip_count && tail < 8; ++i)
    if (movable(bodies[fingertip_bodies[i]]) && !queued(fingertip_bodies[i])) queue[tail++] = fingertip_bodies[i];
  const auto taken = [&](int row) {
    for (int i = 0; i < count; ++i)
      if (rows[i] == row) return true;
    return false;
  };
  while (head < tail && count < kMaxSupportRows) {
    const int body = queue[head++];
    for (int r = 0; r < joint_rows.size() && count < kMaxSupportRows; ++r) {
      const btSolverConstraint& row = joint_rows[r];
      if (row.m_solverBodyIdA != body && row.m_solverBodyIdB != body) continue;
      if (row.m_solverBodyIdA == object_body || row.m_solverBodyIdB == object_body) continue;
      if (!bilateral(row) || taken(r)) continue;
      rows[count++] = r;
      const int other = row.m_solverBodyIdA == body ? row.m_solverBodyIdB : row.m_solverBodyIdA;
      if (movable(bodies[other]) && !queued(other) && tail < kMaxSupportRows + 8) queue[tail++] = other;
    }
  }
  if (count == 0) return;

  for (int i = 0; i < count; ++i) row_sides(joint_rows[rows[i]], bodies, sides[i]);
  build_delassus(joint_rows);
  factorise();
}

// A = J_c M^-1 J_c^T + diag(c), in lower_. Rows couple only through the bodies
// they share, so the sides are bucketed by body and only the pairs within a bucket are formed (a
// body's own rows: at most a few joints' worth). Bullet's fixed point of a row, rhs = lambda cfm
// + (J dv) jacDiagABInv, is J dv + (cfm / jacDiagABInv) lambda = rhs / jacDiagABInv: the CFM
// term c. Each pair's coupling is the mean of J_i M^-1 J_j^T and J_j M^-1 J_i^T (the two differ
// by rounding only), so A is symmetric as stored.
void SupportChain::build_delassus(const btAlignedObjectArray<btSolverConstraint>& joint_rows) {
  constexpr int kMaxSides = 2 * kMaxSupportRows;
  int bucket_body[kMaxSides], head[kMaxSides], next[kMaxSides];
  int buckets = 0;
  for (int e = 2 * count - 1; e >= 0; --e) {
    const RowSide& side = sides[e / 2][e % 2];
    next[e] = -1;
    if (side.body < 0 || side.response.isZero(0.0)) continue;  // fixed or static: no coupling
    int b = 0;
    while (b < buckets && bucket_body[b] != side.body) ++b;
    if (b == buckets) {
      bucket_body[buckets] = side.body;
      head[buckets++] = -1;
    }
    next[e] = head[b];
    head[b] = e;
  }
  for (int j = 0; j < count; ++j)
    for (int i = j; i < count; ++i) lower_[j][i] = 0.0;
  for (int b = 0; b < buckets; ++b) {
    for (int e = head[b]; e >= 0; e = next[e]) {
      const RowSide& se = sides[e / 2][e % 2];
      lower(e / 2, e / 2) += se.jacobian.dot(se.response);
      for (int f = next[e]; f >= 0; f = next[f]) {
        const RowSide& sf = sides[f / 2][f % 2];
        const double c = 0.5 * (se.jacobian.dot(sf.response) + sf.jacobian.dot(se.response));
        const int i = e / 2, j = f / 2;
        if (i == j)
          lower(i, i) += 2.0 * c;  // a row with both sides on one body
        else
          lower(std::max(i, j), std::min(i, j)) += c;
      }
    }
  }
  for (int i = 0; i < count; ++i) {
    const btSolverConstraint& row = joint_rows[rows[i]];
    lower(i, i) += double(row.m_cfm) / double(row.m_jacDiagABInv);
  }
}

// P A P^T = L D L^T (pivoted_ldlt.hpp), with pivots below 1e-10 of the first taken as zero:
// redundant rows (a coupling that repeats a lock). A^+ b then gives the least-squares impulses,
// which change nothing that can move. A regularisation of A instead would leave the fingertips a
// compliance of its size, and with it a stiffness of the grasp's internal twist (grasp_block.hpp).
void SupportChain::factorise() {
  const int n = count;
  detail::pivoted_ldlt(
      n, [this](int i, int j) -> double& { return lower_[j][i]; }, permutation_, pivot_inverse_, 1e-10);
  // L's entries by column in elimination order, each named by its row of A (the permutation
  // applied once here rather than to every vector solved).
  int entries = 0;
  for (int k = 0; k < n; ++k) {
    column_start_[k] = entries;
    const double* column = lower_[k];
    for (int i = k + 1; i < n; ++i)
      if (column[i] != 0.0) {
        entry_row_[entries] = permutation_[i];
        entry_value_[entries++] = column[i];
      }
  }
  column_start_[n] = entries;
}

// x = P^T L^-T D^+ L^-1 P b over L's nonzero entries (factorise), in A's own row order: position k
// of the factor is row permutation_[k]. The operations are those of the dense triangular solves
// in the same order, less the ones with a zero entry.
void SupportChain::solve_into(const double* b, double* x) const {
  const int n = count;
  if (x != b)
    for (int i = 0; i < n; ++i) x[i] = b[i];
  for (int k = 0; k < n; ++k) {  // L z = P b, column by column; z_k is final at its column: D^+ z
    const int row = permutation_[k];
    const double z_k = x[row];
    x[row] = z_k * pivot_inverse_[k];
    if (z_k == 0.0) continue;  // adds nothing
    for (int e = column_start_[k]; e < column_start_[k + 1]; ++e) x[entry_row_[e]] -= entry_value_[e] * z_k;
  }
  for (int k = n - 2; k >= 0; --k) {  // L^T x' = D^+ z: row k of L^T is column k of L, from its far end
    const int first = column_start_[k], last = column_start_[k + 1];
    if (first == last) continue;
    double x_k = x[permutation_[k]];
    for (int e = last - 1; e >= first; --e) x_k -= entry_value_[e] * x[entry_row_[e]];
    x[permutation_[k]] = x_k;
  }
}

SupportChain::Vector SupportChain::solve(const Vector& b) const {
  Vector x(count);
  solve_into(b.data(), x.data());
  return x;
}

// The three solves of solve_into at once, column by column of the Coupling (a column holds
// the three right-hand sides' values for one row of A): each entry of L is loaded once for all
// three, and each right-hand side sees the operations of its own solve.
SupportChain::Coupling SupportChain::solve_rows(const Coupling& m) const {
  const int n = count;
  Coupling x = m;
  for (int k = 0; k < n; ++k) {
    const int row = permutation_[k];
    const Eigen::Vector3d z_k = x.col(row);
    x.col(row) = z_k * pivot_inverse_[k];
    if (z_k.isZero(0.0)) continue;  // adds nothing
    for (int e = column_start_[k]; e < column_start_[k + 1]; ++e) x.col(entry_row_[e]) -= entry_value_[e] * z_k;
  }
  for (int k = n - 2; k >= 0; --k) {
    const int first = column_start_[k], last = column_start_[k + 1];
    if (first == last) continue;
    Eigen::Vector3d x_k = x.col(permutation_[k]);
    for (int e = last - 1; e >= first; --e) x_k -= entry_value_[e] * x.col(entry_row_[e]);
    x.col(permutation_[k]) = x_k;
  }
  return x;
}

SupportChain::Coupling SupportChain::coupling(int fingertip_body,
                                              const Eigen::Matrix<double, 3, 6>& fingertip_jacobian) const {
  Coupling G = Coupling::Zero(3, count);
  for (int j = 0; j < count; ++j)
    for (const RowSide& sj : sides[j])
      if (sj.body == fingertip_body) G.col(j) -= fingertip_jacobian * sj.response;
  return G;
}

Eigen::Matrix3d PatchSupport::prepare(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                                      const btAlignedObjectArray<btSolverBody>& bodies,
                                      const SupportChain* shared_chain, int fingertip_body, int object_body,
                                      const Eigen::Matrix<double, 3, 6>& fingertip_jacobian) {
  shared = shared_chain;
  own.count = 0;
  if (shared == nullptr) own.gather(joint_rows, bodies, &fingertip_body, 1, object_body);
  const SupportChain& c = chain();
  if (c.count == 0) return Eigen::Matrix3d::Zero();
  coupling = c.coupling(fingertip_body, fingertip_jacobian);
  response = c.solve_rows(coupling);
  Eigen::Matrix3d schur = Eigen::Matrix3d::Zero();
  subtract_outer_product(response, coupling, schur.data(), 3);
  return -schur;
}

SupportChain::Vector SupportChain::residual(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                                            const btAlignedObjectArray<btSolverBody>& bodies) const {
  Vector r(count);
  for (int i = 0; i < count; ++i) r(i) = chain_row_error(joint_rows[rows[i]], sides[i], bodies);
  return r;
}

void SupportChain::carry(btAlignedObjectArray<btSolverConstraint>& joint_rows,
                         btAlignedObjectArray<btSolverBody>& bodies, const Vector& load) const {
  if (count == 0) return;
  double change[kMaxSupportRows];
  solve_into(load.data(), change);
  for (int i = 0; i < count; ++i) apply_chain_row_impulse(joint_rows[rows[i]], sides[i], bodies, btScalar(-change[i]));
}

}  // namespace softfinger::plugin
