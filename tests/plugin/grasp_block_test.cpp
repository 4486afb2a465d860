// GraspBlock: the stick solution of the patches on one object, with the load shared evenly in the
// directions the rigid grasp leaves free. The scene: a box held at x = -d and x = +d by two
// fingertips that cannot move (their joints hold them to the palm), patch normals from the object
// into each fingertip (-x and +x), so the two spin rows measure the same object spin with
// opposite signs and H (6x6) has a one-dimensional null space: the internal twist.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "softfinger/plugin/ellipsoid_projection.hpp"
#include "softfinger/plugin/grasp_block.hpp"
#include "softfinger/plugin/patch_block.hpp"

namespace softfinger::plugin {
namespace {

constexpr double kHalfWidth = 0.02;  // m, object centre to each patch

struct TwoPatchGrasp {
  PatchFrame frames[2];
  BodyAtPatch object[2];  // the object seen from each patch (arm to that patch)
  GraspBlock::Matrix H;

  TwoPatchGrasp() {
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? -1.0 : 1.0;
      PatchFrame& f = frames[i];
      f.centre = Eigen::Vector3d(side * kHalfWidth, 0, 0);
      f.normal = Eigen::Vector3d(side, 0, 0);
      f.tangent1 = Eigen::Vector3d(0, 0, 1);
      f.tangent2 = f.normal.cross(f.tangent1);
      object[i].inverse_mass = Eigen::Vector3d::Constant(1.0 / 0.1);  // 100 g
      object[i].inverse_inertia = Eigen::Vector3d(1.0 / 4e-5, 1.0 / 6e-5, 1.0 / 5e-5).asDiagonal();
      object[i].arm = f.centre;  // centre of mass at the origin
    }
    H = GraspBlock::Matrix::Zero(6, 6);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        H.block<3, 3>(3 * i, 3 * j) =
            patch_coupling_mass(frames[i], object[i].arm, frames[j], object[j].arm, object[i]);
  }
};

GraspBlock::Vector scale(double F1, double M1, double F2, double M2) {
  GraspBlock::Vector s(6);
  s << F1, F1, M1, F2, F2, M2;
  return s;
}

TEST(GraspBlock, TheGraspLeavesTheInternalTwistFree) {
  const TwoPatchGrasp g;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Eigen::MatrixXd(g.H));
  EXPECT_LT(std::abs(eigen.eigenvalues()(0)), 1e-12 * eigen.eigenvalues()(5));
  // Every other direction is stiff enough to be solved (the block's cut-off is 1e-6 of the
  // largest eigenvalue; here the softest real mode is 2.7e-4 of it).
  EXPECT_GT(eigen.eigenvalues()(1), 1e-5 * eigen.eigenvalues()(5));
  // The free direction: equal moments about each patch's own normal (opposite in the world).
  const Eigen::VectorXd v = eigen.eigenvectors().col(0);
  EXPECT_NEAR(std::abs(v(2)), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(v(2), v(5), 1e-9);
}

TEST(GraspBlock, StopsTheTwistWithTheLoadSharedAtEqualUtilisation) {
  const TwoPatchGrasp g;
  // The second patch has twice the first one's limits: the even share gives it twice the load.
  const double F1 = 2e-3, M1 = 1e-5, F2 = 4e-3, M2 = 2e-5;
  GraspBlock block;
  block.prepare(g.H, scale(F1, M1, F2, M2));
  // The object spins about +x (first patch's -normal) at 0.3 rad/s and falls at 0.01 m/s.
  GraspBlock::Vector twist(6);
  for (int i = 0; i < 2; ++i) {
    const PatchFrame& f = g.frames[i];
    const Eigen::Vector3d v(0, 0, -0.01), w(0.3, 0, 0);
    const Eigen::Vector3d at_patch = v + w.cross(f.centre);
    twist.segment<3>(3 * i) << at_patch.dot(f.tangent1), at_patch.dot(f.tangent2), w.dot(f.normal);
  }
  const GraspBlock::Vector start = GraspBlock::Vector::Zero(6);
  const GraspBlock::Vector p = block.stick(start, twist);
  // Every patch's twist is stopped...
  EXPECT_LT((g.H * (p - start) + twist).norm(), 1e-9 * twist.norm());
  // ...and the free direction (the moments) is split in proportion to the limits: the same
  // world direction, so opposite signs about the patches' own normals.
  EXPECT_NEAR(-p(5) / M2, p(2) / M1, 1e-9 * std::abs(p(2) / M1));
  EXPECT_GT(std::abs(p(2)), 0.0);
}

TEST(GraspBlock, RemovesAnInternalTwistLeftByEarlierSteps) {
  const TwoPatchGrasp g;
  GraspBlock block;
  block.prepare(g.H, scale(2e-3, 1e-5, 2e-3, 1e-5));
  // Equal moments about the patches' own normals: they cancel on the object, so nothing moves,
  // yet each patch is at 80 % of its moment limit.
  GraspBlock::Vector internal = GraspBlock::Vector::Zero(6);
  internal(2) = internal(5) = 0.8e-5;
  EXPECT_LT((g.H * internal).norm(), 1e-12 * internal.norm() * g.H.norm());
  const GraspBlock::Vector p = block.stick(internal, GraspBlock::Vector::Zero(6));
  EXPECT_LT(p.norm(), 1e-9 * internal.norm());
}

TEST(GraspBlock, AnInvertibleBlockGivesTheExactStickImpulse) {
  // Without the loop (fingertips free to turn) H is invertible and the share is not a choice.
  const TwoPatchGrasp g;
  GraspBlock::Matrix H = g.H;
  H(2, 2) += 1.0 / 4e-7;  // the fingertips' spin inertia 4e-7 kg m^2
  H(5, 5) += 1.0 / 4e-7;
  GraspBlock block;
  block.prepare(H, scale(2e-3, 1e-5, 2e-3, 1e-5));
  GraspBlock::Vector twist(6);
  twist << 0.01, -0.02, 0.3, 0.005, 0.01, -0.1;
  const GraspBlock::Vector p = block.stick(GraspBlock::Vector::Zero(6), twist);
  EXPECT_LT((p + H.inverse() * twist).norm(), 1e-9 * p.norm());
}

}  // namespace
}  // namespace softfinger::plugin
