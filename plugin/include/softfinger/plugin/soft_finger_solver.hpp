#pragma once
// Bullet's sequential-impulse solver with soft-finger friction on fingertip contacts
// (docs/model.md section 6; docs/bullet.md "The design").
//
// Use (an existing btDiscreteDynamicsWorld `world`, a fingertip body `tip` in it):
//
//   softfinger::plugin::SoftFingerSolver solver;            // outlives the world's use of it
//   solver.attach(world);                                   // world.setConstraintSolver(&solver)
//   solver.register_fingertip(tip, softfinger::plugin::FingertipDescription{});  // defaults
//   world.stepSimulation(dt, 0, dt);
//   for (const auto& patch : solver.patch_reports()) { ... }  // one per fingertip contact
//
// State. Everything lives in the solver: no global callback, no process-wide registry. A body
// registered with a solver is a fingertip only in the world that solver is attached to; another
// world, or this world after another solver was set, sees an ordinary body. A registration lasts
// while its body is in the world: at each step the solver drops the fingertips that are no
// longer in the world's object array (removed, or removed and deleted: the pointer is searched
// for in the array, never read), so a body later built at the same address is not mistaken for
// the fingertip. A body removed and added again must be registered again.
//
// What happens per step.
//   convertContacts    Bullet converts every manifold as usual, with lateral, rolling and
//                      spinning friction set to 0 on fingertip points for the conversion only
//                      (they carry only their normal rows; the manifold keeps its values). The
//                      points between one fingertip and one other body are gathered into one
//                      patch per separate region (compound children whose footprints do not
//                      touch, a concave mesh's parts under the line: docs/model.md section 8,
//                      "Several regions"): mean normal, tangent
//                      t1 along the cylinder axis, centre in the middle of the extent of the
//                      points in contact (within 1 % of R of the deepest), half length l (from
//                      the cylinder's tilt, the load and the object's edges: docs/model.md
//                      sections 6 and 8), effective mass; warm start from the same region's
//                      impulse of the previous step.
//   solveSingleIteration  after Bullet's rows, each patch solves its 3x3 block (patch_block.hpp):
//                      N from the patch's normal impulses of this iteration, a = c N^gamma,
//                      beta = l / a, lambda(k, beta) and m_z,max = lambda a mu N from the
//                      fingertip's models::SoftFingerLaw (its pitch table),
//                      projection onto the ellipsoid in the effective-mass metric. The twist it
//                      stops includes the step's external force and torque. lambda a is kept
//                      with its local exponent in N and re-evaluated when N moves by > 1e-3
//                      (relative error < 2e-7; see torsion_per_impulse in the source).
//   solveGroupCacheFriendlyFinish  stores a PatchReport per patch, then Bullet's finish.
// Per iteration there is no allocation, no virtual call and no lookup: patches are flat structs
// prepared once per step.
//
// Conventions of a PatchReport: the "object" is the other body; the normal points from the
// object into the fingertip; friction is the wrench the fingertip applies to the object at the
// patch centre; the slip twist is the object's motion relative to the fingertip there. A contact
// between two registered fingertips belongs to the one registered first.
#include <btBulletDynamicsCommon.h>

// Float and double Bullet must not be mixed (docs/bullet.md "Pitfalls"): the plugin's build defines
// SOFTFINGER_DOUBLE for its users exactly when it was built against bullet-float64.
#if defined(SOFTFINGER_DOUBLE) != defined(BT_USE_DOUBLE_PRECISION)
#error "softfinger::plugin and this translation unit disagree on BT_USE_DOUBLE_PRECISION"
#endif

#include <vector>

#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/fingertip_patch.hpp"
#include "softfinger/plugin/grasp_block.hpp"
#include "softfinger/plugin/patch_block.hpp"
#include "softfinger/plugin/support_chain.hpp"

namespace softfinger::plugin {

namespace detail {
struct ObjectSurfaceAt;
}

// PatchReport, PatchRegime, ObjectSurfaceReading, PatchGeometry and ContactFriction are in
// fingertip_patch.hpp, shared with the multibody solver.


class SoftFingerSolver : public btSequentialImpulseConstraintSolver {
 public:
  SoftFingerSolver();
  ~SoftFingerSolver() override;
  SoftFingerSolver(const SoftFingerSolver&) = delete;
  SoftFingerSolver& operator=(const SoftFingerSolver&) = delete;

  // Makes this the world's constraint solver (world.setConstraintSolver(this)) and the world
  // whose bodies can be registered. Throws std::logic_error if already attached to another
  // world. A solver that is stepped by a world other than its own throws std::logic_error from
  // that step (prepareSolve or solveGroup) rather than solving it silently.
  void attach(btDiscreteDynamicsWorld& world);
  btDiscreteDynamicsWorld* world() const { return world_; }

  // Makes body a fingertip (validates the description; throws std::invalid_argument naming the
  // field, or if the body is not in the attached world; std::logic_error if the solver is not
  // attached). Registering the same body again replaces its description. Returns its index.
  int register_fingertip(btRigidBody& body, const FingertipDescription& fingertip);
  // Returns false if the body was not registered. The body is not read (it may be deleted).
  bool unregister_fingertip(const btCollisionObject& body);
  // nullptr if the body is not a registered fingertip.
  const FingertipDescription* fingertip_description(const btCollisionObject& body) const;
  int fingertip_count() const { return fingertips_.size(); }

  // Joint coupling (on by default): each patch is solved together with the joint rows that hold
  // its fingertip (support_chain.hpp), and the patches on one object together while they all
  // stick (grasp_block.hpp); in such a grasp a flat cylinder's normal rows act at its patch
  // centre. It makes a gripper's grasp converge at Bullet's default 10 iterations, where one row
  // after another leaves the grasp creeping and the patches' shares of the load undetermined.
  // Off, the patches are solved as independent blocks and Bullet's points are left as they are.
  void set_joint_coupling(bool on) { joint_coupling_ = on; }
  bool joint_coupling() const { return joint_coupling_; }

  // soft by default. native makes this Bullet's own solver for every contact, with the same
  // patch reports: friction_force and friction_moment are what Bullet's friction, rolling and
  // spinning rows applied at the patch, utilisation measures them against the soft-finger
  // limits (Bullet's limits are per point and per direction, so it can exceed 1), and a patch is
  // reported as slipping when it moves or one of Bullet's friction rows ended on its bound. For
  // comparing the engine's friction with the soft finger on the same scene.
  void set_contact_friction(ContactFriction friction) { friction_ = friction; }
  ContactFriction contact_friction() const { return friction_; }

  // from_contact by default (PatchGeometry above).
  void set_patch_geometry(PatchGeometry geometry) { geometry_ = geometry; }
  PatchGeometry patch_geometry() const { return geometry_; }

  // One report per fingertip patch solved in the last step (see the conventions above).
  const std::vector<PatchReport>& patch_reports() const { return reports_; }

  // btConstraintSolver: called once per step by btDiscreteDynamicsWorld before the islands.
  void prepareSolve(int numBodies, int numManifolds) override;
  // Checks that the island comes from the attached world (its dispatcher), then Bullet's.
  btScalar solveGroup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                      int numManifolds, btTypedConstraint** constraints, int numConstraints,
                      const btContactSolverInfo& info, btIDebugDraw* debugDrawer,
                      btDispatcher* dispatcher) override;

 protected:
  void convertContacts(btPersistentManifold** manifolds, int numManifolds,
                       const btContactSolverInfo& info) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                btPersistentManifold** manifolds, int numManifolds,
                                btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                         const btContactSolverInfo& info) override;

 private:
  // Everything a patch needs inside the iterations, copied at prepare time: the state both
  // solvers keep (fingertip_patch.hpp) and this solver's rows and bodies.
  struct Patch : detail::PatchState {
    // User-provided, so that emplace_back does not value-initialise (zero) the whole struct: with
    // its support chain's fixed-capacity storage that is 20 kB per patch and step.
    Patch() {}
    int solver_body_fingertip = -1, solver_body_object = -1;
    int rows[kMaxPatchPoints];  // the points' normal rows in m_tmpSolverContactConstraintPool
    BodyAtPatch object_mass, fingertip_mass;
    // The same in Bullet's types for the per-iteration twist and impulse application (no
    // conversions in the hot loop): frame, arms, inverse masses and inverse inertias.
    struct Fast {
      btVector3 t1, t2, n, arm_object, arm_fingertip, inv_mass_object, inv_mass_fingertip;
      btMatrix3x3 inv_inertia_object, inv_inertia_fingertip;
    } fast;
    PatchSupport support;  // the fingertip's joint rows, solved with the block
    // The patch's normal rows as one row with the joint rows behind the fingertip (see
    // solve_chained_normal): c = mean over the rows of J_c M^-1 J_i^T, w = A^-1 c, and
    // 1 / (K - c^T w) with K the mean of J_i M^-1 J_k^T over the rows' pairs.
    bool normal_chained = false;
    SupportChain::Vector normal_coupling, normal_response;
    double normal_inverse_mass = 0.0;
    bool held = false;     // solved with its grasp in this iteration
    int grasp = -1;        // index into grasps_ if its object is held by several patches
  };

  // The patches on one object and the joint rows behind their fingertips (grasp_block.hpp).
  struct Grasp {
    Grasp() {}  // as Patch(): no zeroing of the fixed-capacity storage
    int solver_body_object = -1;
    int patch_count = 0;
    int patches[kMaxGraspPatches];  // indices into patches_
    SupportChain chain;  // each patch's G and G A^-1 with it are in its PatchSupport
    GraspBlock block;
    // Two of its patches are regions of one fingertip on the object (docs/model.md section 8,
    // "Several regions"): where the even share fails, the share of the regions' common slip is
    // tried (solve_grasp), in `reshared`.
    bool regions = false;
    GraspBlock reshared;
  };

  // A fingertip contact row before the pair's points are split into regions (split_regions).
  struct StagedRow {
    int fingertip;  // index into fingertips_
    const btCollisionObject* tip;
    const btCollisionObject* object;
    int solver_body_tip, solver_body_object;
    int row;    // in Bullet's contact pool
    int child;  // the object's compound child (-1: the object is not a compound)
    bool tip_is_body0;  // the fingertip is its manifold's body 0
    int unit;    // its unit in units_
    int region;  // its region: the first unit of those merged with its own (split_regions)
  };
  // The points of one pair on one compound child (or on the whole object), and the region they join.
  struct RegionUnit {
    int first_row;  // index into staged_ of its first row
    int child;
    int region;        // the unit it was merged into (union-find parent)
    bool touching;     // some point within 1 % of R of the pair's deepest
    double from, to;   // its footprint along the fingertip's axis (m; hemicylinder) from the fingertip's origin
    btVector3 normal;  // unit, object -> fingertip
    bool bounded;      // from, to are a concave shape's part, read from its triangles (split_at_gaps)
    btVector3 face_normal;  // a bounded part's face normal: the triangle covering most of it (outward)
  };
  void split_at_gaps(int unit);
  void split_regions(double time_step);
  bool footprints_touch(const RegionUnit& a, const RegionUnit& b, const StagedRow& pair, double reach) const;

  int fingertip_index(const btCollisionObject* body) const { return fingertips_.index(body); }
  // The patch of a staged row's region, with room for the row.
  Patch& patch_for(const StagedRow& row, int region);
  void prepare_patch(Patch& patch, const btContactSolverInfo& info);
  template <class Change>
  void reset_contact_row(btSolverConstraint& row, Change change);
  void move_contact_row(btSolverConstraint& row, const btVector3& shift);
  void turn_contact_row(btSolverConstraint& row, const btVector3& normal);
  double previous_normal_force(const Patch& patch, double dt) const;
  static Eigen::Matrix<double, 3, 6> fingertip_jacobian(const Patch& patch);
  double normal_impulse(const Patch& patch) const;
  int region_count(const Patch& patch) const;
  Eigen::Vector3d twist(const Patch& patch) const;
  void apply(const Patch& patch, const Eigen::Vector3d& delta);
  // Bullet's friction, rolling and spinning impulses on the patch's points as (t1, t2, moment
  // about n at the centre), acting on the object; at_bound: one of those rows ended on its bound.
  Eigen::Vector3d native_friction_impulse(const Patch& patch, const btContactSolverInfo& info,
                                          bool& at_bound) const;
  void prepare_chained_normal(Patch& patch);
  void solve_chained_normal(Patch& patch);
  void gather_grasps();
  void prepare_grasps(const btContactSolverInfo& info);
  bool solve_grasp(Grasp& grasp, double time_step);

  // Within one iteration the patch rows, the grasps and the friction blocks that share a chain
  // take its residual r_c from here and add their loads to it instead of each carrying its own:
  // a block solved exactly with the chain sees its Schur complement of the chain at any r_c, so
  // one carry at the end, -A^-1 (r_c + sum of the loads), leaves every row and body where the
  // carries one after another would (support_chain.hpp), at a third of the passes over the rows.
  struct PendingCarry {
    const SupportChain* chain = nullptr;
    SupportChain::Vector error;  // r_c with the loads of this iteration so far
  };
  SupportChain::Vector& chain_error(const SupportChain& chain);
  void carry_pending();
  // The warm starts' joint impulses: the patches of one chain add their loads G^T p here, and
  // one carry -A^-1 (sum of the loads) applies them (the joints take a warm start over at once).
  SupportChain::Vector& warm_start_load(const SupportChain& chain);
  void carry_warm_starts();
  void take_over_chains();
  void drop_patch_friction_rows(const btContactSolverInfo& info);
  struct TakenChain {
    const SupportChain* chain;
    int carried_in;  // the last iteration whose carry included it
  };

  btDiscreteDynamicsWorld* world_ = nullptr;
  bool joint_coupling_ = true;
  ContactFriction friction_ = ContactFriction::soft;
  PatchGeometry geometry_ = PatchGeometry::from_contact;
  detail::WarmStarts warm_starts_;
  detail::FingertipRegistry fingertips_{warm_starts_};
  std::vector<Patch> patches_;             // this solveGroup call; capacity kept across steps
  std::vector<Grasp> grasps_;              // this solveGroup call
  std::vector<PatchReport> reports_;       // this step
  PendingCarry pending_;
  PendingCarry warm_pending_;  // loads only, no residual: see warm_start_load
  std::vector<TakenChain> taken_chains_;  // the chains of this solveGroup call, whose rows Bullet skips
  int iteration_ = -1;                     // the iteration being solved
  std::vector<int> friction_row_index_;    // drop_patch_friction_rows' scratch, capacity kept
  std::vector<StagedRow> staged_;          // convertContacts' scratch, capacity kept
  std::vector<RegionUnit> units_;          // split_regions' scratch, capacity kept
};

}  // namespace softfinger::plugin
