#pragma once
// Bullet's sequential-impulse solver with soft-finger friction on fingertip contacts
// (MODEL.md section 6; BULLET.md "A design that works with the solver").
//
// Use (an existing btDiscreteDynamicsWorld `world`, a fingertip body `tip`):
//
//   softfinger::plugin::SoftFingerSolver solver;            // outlives the world's use of it
//   world.setConstraintSolver(&solver);
//   solver.register_fingertip(tip, softfinger::plugin::FingertipDescription{});  // defaults
//   world.stepSimulation(dt, 0, dt);
//   for (const auto& patch : solver.patch_reports()) { ... }  // one per fingertip contact
//
// What happens per step.
//   contact callback   gContactAddedCallback (chained to any callback installed before the
//                      first SoftFingerSolver) sets lateral, rolling and spinning friction to 0 on
//                      every point that touches a registered fingertip; registered bodies get
//                      CF_CUSTOM_MATERIAL_CALLBACK so that Bullet calls it.
//   convertContacts    Bullet converts every manifold as usual (fingertip points then carry only
//                      their normal rows); the points between one fingertip and one other body
//                      are gathered into one patch: mean normal, tangent t1 along the cylinder
//                      axis, centre in the middle of the extent of the points in contact (within
//                      1 % of R of the deepest), half length l (L/2 for a cylinder lying flat
//                      within 1 degree, else half the points' extent), effective mass; warm start
//                      from the same pair's impulse of the previous step.
//   solveSingleIteration  after Bullet's rows, each patch solves its 3x3 block (patch_block.hpp):
//                      N from the patch's normal impulses of this iteration, a = c N^gamma,
//                      beta = l / a, lambda(k, beta) from PitchTable, m_z,max = lambda a mu N,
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

// Float and double Bullet must not be mixed (BULLET.md): the plugin's build defines
// SOFTFINGER_DOUBLE for its users exactly when it was built against bullet-float64.
#if defined(SOFTFINGER_DOUBLE) != defined(BT_USE_DOUBLE_PRECISION)
#error "softfinger::plugin and this translation unit disagree on BT_USE_DOUBLE_PRECISION"
#endif

#include <unordered_map>
#include <vector>

#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/patch_block.hpp"

namespace softfinger::plugin {

class PitchTable;

enum class PatchRegime { stick, slip };

struct PatchReport {
  const btCollisionObject* fingertip = nullptr;
  const btCollisionObject* object = nullptr;
  int fingertip_index = -1;  // registration order in the solver
  int point_count = 0;       // manifold points in the patch
  btVector3 centre{0, 0, 0};    // m, world
  btVector3 normal{0, 0, 1};    // unit, object -> fingertip
  btVector3 tangent1{1, 0, 0};  // unit, along the cylinder axis for a hemicylinder
  double normal_force = 0.0;    // N (N)
  double half_width = 0.0;      // a (m)
  double half_length = 0.0;     // l (m), hemicylinder; 0 for a hemisphere
  double beta = 1.0;            // l / a (hemicylinder); 1 for a hemisphere (disc)
  double pitch = 0.0;           // lambda (dimensionless)
  double force_limit = 0.0;     // mu N (N)
  double moment_limit = 0.0;    // m_z,max = lambda a mu N (N m)
  btVector3 friction_force{0, 0, 0};  // N, world, tangential
  double friction_moment = 0.0;       // N m about the normal
  double utilisation = 0.0;  // sqrt((|f_t|/(mu N))^2 + (m_z/m_z,max)^2), 0 without normal force
  PatchRegime regime = PatchRegime::stick;
  btVector3 slip_velocity{0, 0, 0};  // m/s, world, tangential
  double slip_spin = 0.0;            // rad/s about the normal
};

// Number of manifold points one patch holds (four manifolds of Bullet's four points). More
// points between the same two bodies start a second patch.
inline constexpr int kMaxPatchPoints = 16;

class SoftFingerSolver : public btSequentialImpulseConstraintSolver {
 public:
  SoftFingerSolver();
  ~SoftFingerSolver() override;
  SoftFingerSolver(const SoftFingerSolver&) = delete;
  SoftFingerSolver& operator=(const SoftFingerSolver&) = delete;

  // Makes body a fingertip (validates the description; throws std::invalid_argument naming the
  // field). Registering the same body again replaces its description. Returns its index.
  int register_fingertip(btRigidBody& body, const FingertipDescription& fingertip);
  // Returns false if the body was not registered. Clears the body's
  // CF_CUSTOM_MATERIAL_CALLBACK flag unless it had it before registration. The destructor
  // forgets all fingertips without touching them (bodies may be destroyed first).
  bool unregister_fingertip(btRigidBody& body);
  // nullptr if the body is not a registered fingertip.
  const FingertipDescription* fingertip_description(const btCollisionObject& body) const;
  int fingertip_count() const { return static_cast<int>(fingertips_.size()); }

  // One report per fingertip patch solved in the last step (see the conventions above).
  const std::vector<PatchReport>& patch_reports() const { return reports_; }

  // btConstraintSolver: called once per step by btDiscreteDynamicsWorld before the islands.
  void prepareSolve(int numBodies, int numManifolds) override;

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
  struct Fingertip {
    btRigidBody* body = nullptr;
    FingertipDescription description;
    bool had_custom_callback_flag = false;
    double c = 0.0, gamma = 0.0;   // a = c N^gamma
    bool cylinder = true;
    btVector3 axis_local{0, 0, 1};  // unit, body frame
    const PitchTable* pitch_table = nullptr;  // hemicylinder
    double disc_pitch = 0.0;                  // hemisphere
  };

  // Everything a patch needs inside the iterations, copied at prepare time.
  struct Patch {
    int fingertip = -1;
    const btCollisionObject* fingertip_object = nullptr;
    const btCollisionObject* object = nullptr;
    int solver_body_fingertip = -1, solver_body_object = -1;
    int rows[kMaxPatchPoints];
    btVector3 points[kMaxPatchPoints];
    double distances[kMaxPatchPoints];  // m, Bullet's signed distance (< 0: penetration)
    int row_count = 0;
    btVector3 normal_sum{0, 0, 0};
    PatchFrame frame;
    BodyAtPatch object_mass, fingertip_mass;
    // The same in Bullet's types for the per-iteration twist and impulse application (no
    // conversions in the hot loop): frame, arms, inverse masses and inverse inertias.
    struct Fast {
      btVector3 t1, t2, n, arm_object, arm_fingertip, inv_mass_object, inv_mass_fingertip;
      btMatrix3x3 inv_inertia_object, inv_inertia_fingertip;
    } fast;
    double half_length = 0.0;
    double mu = 0.0, c = 0.0, gamma = 0.0, disc_pitch = 0.0;
    double log_c = 0.0, log_half_length = 0.0, log_disc_pitch = 0.0;  // logarithms of the above
    const PitchTable* pitch_table = nullptr;
    PatchBlock block;
    // lambda a mu at normal impulse cached_impulse and its exponent e = d ln(lambda a)/d ln N,
    // for the iterations (see torsion_per_impulse).
    double cached_impulse = -1.0, cached_torsion = 0.0, cached_exponent = 0.0;
  };

  struct Limits {
    double normal_impulse, half_width, beta, pitch, force_limit, moment_limit;
  };
  struct WarmStart {
    const btCollisionObject* fingertip;
    const btCollisionObject* object;
    btVector3 linear;  // N s, world
    btVector3 angular; // N m s, world (spin about the old normal)
    double cached_impulse, cached_torsion, cached_exponent;  // Patch's, carried over
    double log_half_length;                                   // the l they were computed for
  };

  int fingertip_index(const btCollisionObject* body) const;
  Patch& patch_for(int fingertip, const btCollisionObject* tip, const btCollisionObject* object,
                   int solver_body_tip, int solver_body_object);
  void prepare_patch(Patch& patch, const btContactSolverInfo& info);
  Limits limits(const Patch& patch, double time_step) const;
  double normal_impulse(const Patch& patch) const;
  static double torsion_per_impulse(Patch& patch, double normal_impulse, double time_step);
  Eigen::Vector3d twist(const Patch& patch) const;
  void apply(const Patch& patch, const Eigen::Vector3d& delta);

  std::vector<Fingertip> fingertips_;
  std::unordered_map<const btCollisionObject*, int> index_of_;
  std::vector<Patch> patches_;             // this solveGroup call; capacity kept across steps
  std::vector<PatchReport> reports_;       // this step
  std::vector<WarmStart> warm_previous_, warm_next_;
};

// True if some SoftFingerSolver has registered this body (what the contact callback checks).
bool is_registered_fingertip(const btCollisionObject* body);

}  // namespace softfinger::plugin
