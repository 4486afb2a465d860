#include "softfinger/plugin/grasp_block.hpp"

#include <Eigen/Eigenvalues>

namespace softfinger::plugin {

void GraspBlock::prepare(const Matrix& H, const Vector& scale) {
  rows = int(H.rows());
  effective_mass = H;
  const Vector s = scale.cwiseSqrt();
  const Matrix scaled = s.asDiagonal() * H * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(0.5 * (scaled + scaled.transpose()));
  const Vector& values = eigen.eigenvalues();
  const double largest = values.cwiseAbs().maxCoeff();
  Vector inverse_values(rows);
  for (int i = 0; i < rows; ++i) inverse_values(i) = values(i) > 1e-6 * largest ? 1.0 / values(i) : 0.0;
  const Matrix& V = eigen.eigenvectors();
  sharing = s.asDiagonal() * (V * inverse_values.asDiagonal() * V.transpose()) * s.asDiagonal();
}

GraspBlock::Vector GraspBlock::stick(const Vector& impulse, const Vector& twist) const {
  Vector target(rows);
  target.noalias() = effective_mass * impulse - twist;
  Vector out(rows);
  out.noalias() = sharing * target;
  return out;
}

}  // namespace softfinger::plugin
