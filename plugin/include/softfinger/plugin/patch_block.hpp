#pragma once
// The soft-finger friction of one patch as one 3-by-3 block of the sequential-impulse solver
// (docs/model.md section 6; docs/bullet.md "The design"; shaped like a Jolt
// constraint part: prepare, warm start, solve one iteration).
//
// Glossary.
//   patch frame  centre c (m, world), unit normal n from the object into the fingertip, tangents
//                t1, t2 with t1 x t2 = n (t1 along the cylinder axis for a hemicylinder).
//   twist w      velocity of the object relative to the fingertip at c: (w1, w2) = (v.t1, v.t2)
//                in m/s and wz = omega.n in rad/s (omega: relative angular velocity).
//   impulse p    friction impulse on the object (the fingertip receives -p): (p1, p2) along
//                t1, t2 in N s and pz about n in N m s.
//   Jacobian     w = J_o V_o - J_f V_f with, for a body whose centre of mass is at c - r,
//                J = [t1^T (r x t1)^T; t2^T (r x t2)^T; 0 n^T]  (3 x 6; V = (v, omega)).
//   K            effective mass J_o W_o J_o^T + J_f W_f J_f^T (s/kg-like units, 3x3 SPD), W the
//                6x6 inverse mass of a body: its inverse mass times its linear factor, its world
//                inverse inertia times its angular factor (Bullet's conventions).
//
// One iteration (the standard sequential-impulse step for a block, Box2D/Jolt "solve"):
//   trial  t = p - K^-1 w        (the impulse that would stop the twist)
//   p_new  = projection of t onto the limit set in the K metric: the ellipsoid
//            (ellipsoid_projection.hpp) or the integrated surface (surface_projection.hpp)
//   apply  p_new - p to both bodies.
// Limits F = mu N dt and M = lambda a mu N dt come from the patch's normal impulse N dt of the
// same iteration (docs/model.md section 6).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "softfinger/models/integrated_limit_surface.hpp"

namespace softfinger::plugin {

// What the block needs to know about one body at the patch.
struct BodyAtPatch {
  Eigen::Vector3d inverse_mass = Eigen::Vector3d::Zero();          // 1/kg, per axis (linear factor)
  Eigen::Matrix3d inverse_inertia = Eigen::Matrix3d::Zero();       // 1/(kg m^2), world
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();                   // m, centre of mass -> patch centre
};

struct PatchFrame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d tangent1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d tangent2 = Eigen::Vector3d::UnitY();
};

// The 3x6 Jacobian of one body for the patch frame (see the glossary).
Eigen::Matrix<double, 3, 6> patch_jacobian(const PatchFrame& frame, const Eigen::Vector3d& arm);

// K = J_o W_o J_o^T + J_f W_f J_f^T, symmetrised.
Eigen::Matrix3d patch_effective_mass(const PatchFrame& frame, const BodyAtPatch& object,
                                     const BodyAtPatch& fingertip);

// J_i W J_j^T for two patches on the same body: how patch j's impulse changes patch i's twist
// through that body.
Eigen::Matrix3d patch_coupling_mass(const PatchFrame& frame_i, const Eigen::Vector3d& arm_i,
                                    const PatchFrame& frame_j, const Eigen::Vector3d& arm_j,
                                    const BodyAtPatch& body);

struct PatchBlock {
  Eigen::Matrix3d effective_mass = Eigen::Matrix3d::Zero();          // K
  Eigen::Matrix3d inverse_effective_mass = Eigen::Matrix3d::Zero();  // K^-1 (regularised)
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();                 // accumulated p
  bool active = false;   // false if neither body can move in the patch's directions
  bool clamped = false;  // the last solve ended on the ellipsoid (sliding)
  // On the integrated surface: the last sliding twist of the projection (its dual coordinates),
  // the start of the next one; zero until the patch first slides.
  Eigen::Vector3d sliding_twist = Eigen::Vector3d::Zero();

  // Stage 1 (once per step): store K and its inverse. A K with no stiffness at all (both bodies
  // static or locked in these directions) leaves the block inactive: it then applies nothing.
  // Rank-deficient K (one direction locked) is regularised by 1e-9 of its largest diagonal term,
  // which changes the stick solution by that relative amount only in directions that cannot move.
  void prepare(const Eigen::Matrix3d& K);

  // The limit set: the ellipsoid of F and M, or with surface the integrated limit surface scaled
  // by F and M at ln(beta) (surface_projection.hpp).
  struct Limit {
    double force = 0.0;   // F, N s
    double moment = 0.0;  // M, N m s
    const models::IntegratedLimitSurface* surface = nullptr;
    double log_beta = 0.0;
    // 1 on the boundary, below 1 inside (for the ellipsoid, its level's square root). F, M > 0.
    double level(const Eigen::Vector3d& impulse) const;
    bool inside(const Eigen::Vector3d& impulse) const;  // level <= 1, without the ellipsoid's sqrt
  };

  // Stage 2: start from a previous impulse clamped into the current limit set; returns the
  // impulse to apply to the bodies (the new accumulated impulse).
  Eigen::Vector3d warm_start(const Eigen::Vector3d& previous, const Limit& limit);
  Eigen::Vector3d warm_start(const Eigen::Vector3d& previous, double force_limit, double moment_limit) {
    return warm_start(previous, Limit{force_limit, moment_limit});
  }

  // Stage 3 (every iteration): twist w as defined above, limits F (N s) and M (N m s). Returns
  // the change of impulse to apply.
  Eigen::Vector3d solve(const Eigen::Vector3d& twist, const Limit& limit);
  Eigen::Vector3d solve(const Eigen::Vector3d& twist, double force_limit, double moment_limit) {
    return solve(twist, Limit{force_limit, moment_limit});
  }
};

}  // namespace softfinger::plugin
