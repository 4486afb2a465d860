#include "softfinger/plugin/support_chain.hpp"

#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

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
  if (b.m_originalBody == nullptr) {  // the fixed body: no velocity, no response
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

namespace {

// sum over the sides of two rows that act on the same body of J_i . M^-1 J_j^T.
double row_coupling(const RowSide (&i)[2], const RowSide (&j)[2]) {
  double sum = 0.0;
  for (const RowSide& si : i)
    for (const RowSide& sj : j)
      if (si.body == sj.body && si.body >= 0) sum += si.jacobian.dot(sj.response);
  return sum;
}

}  // namespace

double row_pair_coupling(const btSolverConstraint& i, const btSolverConstraint& j,
                         const btAlignedObjectArray<btSolverBody>& bodies) {
  const RowSide si[2] = {row_side(i, bodies, true), row_side(i, bodies, false)};
  const RowSide sj[2] = {row_side(j, bodies, true), row_side(j, bodies, false)};
  return row_coupling(si, sj);
}

SupportChain::Vector SupportChain::coupling_to(const btSolverConstraint& row,
                                               const btAlignedObjectArray<btSolverBody>& bodies) const {
  const RowSide s[2] = {row_side(row, bodies, true), row_side(row, bodies, false)};
  Vector c(count);
  for (int j = 0; j < count; ++j) c(j) = row_coupling(sides[j], s);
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

  for (int i = 0; i < count; ++i) {
    sides[i][0] = row_side(joint_rows[rows[i]], bodies, true);
    sides[i][1] = row_side(joint_rows[rows[i]], bodies, false);
  }
  // A = J_c M^-1 J_c^T + diag(c): rows couple through the bodies they share. Bullet's fixed
  // point of a row, rhs = lambda cfm + (J dv) jacDiagABInv, is J dv + (cfm / jacDiagABInv)
  // lambda = rhs / jacDiagABInv: the CFM term c.
  Matrix A = Matrix::Zero(count, count);
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < count; ++j) A(i, j) = row_coupling(sides[i], sides[j]);
    const btSolverConstraint& row = joint_rows[rows[i]];
    A(i, i) += double(row.m_cfm) / double(row.m_jacDiagABInv);
  }
  A = 0.5 * (A + A.transpose());
  // A^-1 from A = P^T L D L^T P, with the pivots of redundant rows (a coupling that repeats a
  // lock; D_i below 1e-10 of the largest) taken as zero: the least-squares impulses, which change
  // nothing that can move. A regularisation of A instead would leave the fingertips a compliance
  // of its size, and with it a stiffness of the grasp's internal twist (grasp_block.hpp).
  const Eigen::LDLT<Matrix> factor(A);
  double largest = 0.0;
  for (int i = 0; i < count; ++i) largest = std::max(largest, std::abs(factor.vectorD()(i)));
  Vector d_inverse(count);
  for (int i = 0; i < count; ++i) {
    const double pivot = factor.vectorD()(i);
    d_inverse(i) = pivot > 1e-10 * largest ? 1.0 / pivot : 0.0;
  }
  Matrix x = factor.transpositionsP() * Matrix::Identity(count, count);
  factor.matrixL().solveInPlace(x);
  x = d_inverse.asDiagonal() * x;
  factor.matrixU().solveInPlace(x);
  inverse = factor.transpositionsP().transpose() * x;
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
  response = coupling * c.inverse;
  return response * coupling.transpose();
}

SupportChain::Vector SupportChain::residual(const btAlignedObjectArray<btSolverConstraint>& joint_rows,
                                            const btAlignedObjectArray<btSolverBody>& bodies) const {
  Vector r(count);
  for (int i = 0; i < count; ++i) r(i) = row_velocity_error(joint_rows[rows[i]], bodies);
  return r;
}

void SupportChain::carry(btAlignedObjectArray<btSolverConstraint>& joint_rows,
                         btAlignedObjectArray<btSolverBody>& bodies, const Vector& load) const {
  if (count == 0) return;
  Vector change(count);
  change.noalias() = -(inverse * load);
  for (int i = 0; i < count; ++i) apply_row_impulse(joint_rows[rows[i]], bodies, btScalar(change(i)));
}

}  // namespace softfinger::plugin
