#pragma once
// The patches that hold one object, solved together while they all stick.
//
// Why. Two fingertips that hold an object, each fixed through its finger to the same palm,
// close a loop: the rigid-body model decides the total load the patches carry, but not how they
// share it. Their spin rows measure the same object spin (their normals are opposite), so equal
// and opposite patch moments change no velocity at all: an internal twist that Gauss-Seidel
// leaves wherever the previous steps put it. Solved one patch after the other, the first patch
// takes every change of load and the internal twist grows, so one patch reaches its limit long
// before the grasp as a whole, and the object slips early.
//
// What. With P the stacked patch impulses (p_1, ..., p_k), w their twists and H their joint
// effective mass (the patches' K blocks, their coupling through the object, and the Schur
// complement of the fingertips' support chain), the stick solution is any P' with
// H (P' - P) = -w. Of those we take the one that loads the patches evenly:
//
//     P' = argmin sum_i (p_i,1^2 + p_i,2^2) / F_i + p_i,z^2 / M_i   subject to  H P' = H P - w,
//
// which with S = diag(sqrt F_i, sqrt F_i, sqrt M_i) and H_s = S H S is
//
//     P' = S H_s^+ S (H P - w)          (H_s^+: pseudo-inverse, from a pivoted L D L^T of H_s
//                                         whose pivots below 1e-6 of the first are taken as
//                                         zero: the directions the grasp leaves free)
//
// For identical fingertips this is the symmetric share; in general it keeps the patches at equal
// fractions of their limits in the loop's free direction. The caller applies P' only if every
// patch's p_i' lies inside its limit ellipsoid; otherwise a patch slides and the patches are
// solved one by one, each with its limit (patch_block.hpp).
#include <Eigen/Core>

namespace softfinger::plugin {

inline constexpr int kMaxGraspPatches = 4;

struct GraspBlock {
  static constexpr int kMaxRows = 3 * kMaxGraspPatches;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;

  int rows = 0;           // 3 per patch
  Matrix effective_mass;  // H
  Matrix sharing;         // S H_s^+ S

  // H symmetric positive semi-definite; scale: (F_i, F_i, M_i) per patch, all > 0.
  void prepare(const Matrix& H, const Vector& scale);
  // P' for the stacked impulses and twists (see above).
  Vector stick(const Vector& impulse, const Vector& twist) const;
};

}  // namespace softfinger::plugin
