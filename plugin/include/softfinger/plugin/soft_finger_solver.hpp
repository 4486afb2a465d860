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

#include <unordered_map>
#include <vector>

#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/grasp_block.hpp"
#include "softfinger/plugin/patch_block.hpp"
#include "softfinger/plugin/support_chain.hpp"

namespace softfinger::plugin {

namespace detail {
struct ObjectSurfaceAt;
struct LineSpan;
}

enum class PatchRegime { stick, slip };

// What the solver read of the object's surface at a patch (docs/model.md section 8): flat (a box
// face, a polyhedron's face, a cylinder's cap), curved (a sphere, a capsule, a cylinder's or a
// cone's side: the patch's size from both curvatures), an edge (a cylinder's or a cone's rim, a
// cone's apex: read as flat, outside the model) or not read (a shape whose curvature the solver
// does not know: read as flat, outside the model).
enum class ObjectSurfaceReading { flat, curved, edge, unread };

// Where a patch's shape and size come from (docs/model.md section 8, "In the solver"):
// from_contact (the default) reads the object's surface under the patch from its collision shape
// and takes the Hertz contact of both curvatures on a curved one; flat_face gives every patch the
// fingertip's own flat-face size (section 3), as if every object were a box face.
enum class PatchGeometry { from_contact, flat_face };

// The friction of fingertip contacts.
enum class ContactFriction {
  soft,    // the soft-finger law (the default)
  native,  // Bullet's own rows, as the bodies' friction, rolling and spinning friction make
           // them; the solver only gathers and reports the patches, reading their friction
           // from Bullet's rows, with the soft-finger limits for reference
};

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
  double half_length = 0.0;     // l (m) of a rectangle (hemicylinder); 0 for a disc or an ellipse
  double beta = 1.0;            // l / a (hemicylinder); 1 for a hemisphere (disc)
  double pitch = 0.0;           // lambda (dimensionless)
  // The patch's shape: the fingertip's own on a flat face (rectangle: hemicylinder, disc:
  // hemisphere), or on a curved object the Hertz contact's (a disc, an ellipse, or a line
  // contact's rectangle). For an ellipse half_width is its major semi-axis a (along
  // major_axis, world), semi_minor its minor one b; half_length is a.
  models::PatchShape shape = models::PatchShape::disc;
  double semi_minor = 0.0;            // b (m): the ellipse's; a for a disc, 0 for a rectangle
  btVector3 major_axis{0, 0, 0};      // unit, world, the ellipse's major axis (zero otherwise)
  ObjectSurfaceReading object_surface = ObjectSurfaceReading::flat;
  // A hemicylinder lying on a box face over only part of its length (the face's edge, a narrow
  // object): l and the centre are that part's, a carries the load over it.
  bool cut_by_edge = false;
  // A hemicylinder's line contact: the fingertip's indentation at the deeper end of the part in
  // contact, by the model's sections (docs/model.md section 6, "Tilted hemicylinders"; tilted,
  // the length in contact and the centre follow from it). 0 for a disc or an ellipse.
  double indentation = 0.0;  // m
  double force_limit = 0.0;     // mu N (N)
  double moment_limit = 0.0;    // m_z,max = lambda a mu N (N m)
  btVector3 friction_force{0, 0, 0};  // N, world, tangential
  double friction_moment = 0.0;       // N m about the normal
  double utilisation = 0.0;  // sqrt((|f_t|/(mu N))^2 + (m_z/m_z,max)^2), 0 without normal force
  // slip: the friction ended on the limit surface, or the patch is moving (sliding speed at the
  // patch centre plus a times its spin above kStickSpeed) whatever the solver's last block said.
  PatchRegime regime = PatchRegime::stick;
  btVector3 slip_velocity{0, 0, 0};  // m/s, world, tangential
  double slip_spin = 0.0;            // rad/s about the normal
  // The contact is outside what the model covers: the half-width a (an ellipse's minor
  // semi-axis b) above a third of the fingertip radius (Hertz's law and the fits assume a small
  // against R; the hemisphere of urdf/ reaches R/3 at 6.6 N, the hemicylinder at 23 N), or a
  // point or a line's indentation deeper than a fifth of the radius (interpenetration, for
  // example a static or kinematic fingertip pushed into a body). The plugin still applies the law with that a; the flag says
  // that the result is not the model's. Also set where the object's surface is an edge or was
  // not read (object_surface), so that the flat-face size the patch got is not the model's either.
  bool outside_model = false;
  // How many separate regions this fingertip touches the object in (docs/model.md section 8,
  // "Several regions"), each a patch and a report of its own: 1 but where the object's
  // compound children or a concave shape's parts lie apart under the fingertip.
  int regions = 1;
};

// Sliding speed (m/s) above which a patch is reported as slipping even if its last block solve
// stuck: a converged stick leaves a twist of order 1e-7 m/s in float Bullet; the grasp scenarios
// call 2e-4 m/s slip.
inline constexpr double kStickSpeed = 1e-4;

// Number of manifold points one patch holds (four manifolds of Bullet's four points). More
// points in one region of the same two bodies start a second patch.
inline constexpr int kMaxPatchPoints = 16;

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
  int fingertip_count() const { return static_cast<int>(fingertips_.size()); }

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
  struct Fingertip {
    explicit Fingertip(const FingertipDescription& d) : description(d), law(d) {}
    btRigidBody* body = nullptr;  // read only while it is in world_'s object array
    FingertipDescription description;
    int world_index = -1;  // where it was last found in world_'s object array
    int proxy_id = -1;     // its broadphase proxy's id when registered
    bool cylinder = true;
    btVector3 axis_local{0, 0, 1};  // unit, body frame
    models::SoftFingerLaw law;      // a, lambda and the limits (soft_finger_law.hpp)
  };

  // Everything a patch needs inside the iterations, copied at prepare time.
  struct Patch {
    // User-provided, so that emplace_back does not value-initialise (zero) the whole struct: with
    // its support chain's fixed-capacity storage that is 20 kB per patch and step.
    Patch() {}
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
    double mu = 0.0;
    double log_half_length = 0.0;             // ln(l), for the law's logarithmic form
    // A line contact's size law over the fingertip's whole length, before it is scaled to the
    // part in contact (size.log_c): what the next step's reuse of a curved object's law needs.
    double line_log_c = 0.0;
    double indentation = 0.0;                 // PatchReport's (a line contact's, else 0)
    const models::SoftFingerLaw* law = nullptr;  // the fingertip's
    int object_child = -1;                    // the object's compound child at the contact (-1: none)
    int region = -1;                          // its region of the pair (split_regions' unit)
    btVector3 anchor{0, 0, 0};                // the centroid of its points in contact (world)
    // The compound children whose points in contact make up this region (docs/model.md section
    // 8, "Several regions"): a line is clipped to the union of their faces.
    int children[kMaxPatchPoints];
    int child_count = 0;
    // A region cut out of a concave shape by a gap under the line (split_at_gaps): its extent
    // along the fingertip's axis from the fingertip's origin (m), to which its line is clipped
    // (-inf, inf: not cut out).
    double region_from = 0.0, region_to = 0.0;
    btVector3 region_normal{0, 0, 0};  // its face's outward normal, from its triangles (zero: not cut out)
    models::PatchSize size;                   // shape and size law: the law's flat_patch() on a face
    // On a curved object: what the size law was computed from (the contact's relative
    // curvatures, and the load), so that the next step can reuse it (prepare_patch_size).
    models::RelativeCurvatures size_curvatures;
    double size_load = 0.0;
    ObjectSurfaceReading object_surface = ObjectSurfaceReading::flat;
    btVector3 major_axis{0, 0, 0};            // the ellipse's, world
    bool cut_by_edge = false;                 // PatchReport's
    const models::IntegratedLimitSurface* surface = nullptr;  // null: the ellipse
    PatchBlock block;
    PatchSupport support;  // the fingertip's joint rows, solved with the block
    // The patch's normal rows as one row with the joint rows behind the fingertip (see
    // solve_chained_normal): c = mean over the rows of J_c M^-1 J_i^T, w = A^-1 c, and
    // 1 / (K - c^T w) with K the mean of J_i M^-1 J_k^T over the rows' pairs.
    bool normal_chained = false;
    SupportChain::Vector normal_coupling, normal_response;
    double normal_inverse_mass = 0.0;
    bool held = false;     // solved with its grasp in this iteration
    int grasp = -1;        // index into grasps_ if its object is held by several patches
    // lambda a mu at normal impulse cached_impulse and its exponent e = d ln(lambda a)/d ln N,
    // for the iterations (see torsion_per_impulse).
    double cached_impulse = -1.0, cached_torsion = 0.0, cached_exponent = 0.0;
    double cached_log_beta = 0.0;  // ln(beta) at cached_impulse, for the integrated surface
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

  struct Limits {
    double normal_impulse, half_width, semi_minor, beta, log_beta, pitch, force_limit, moment_limit;
  };
  struct WarmStart {
    const btCollisionObject* fingertip;
    const btCollisionObject* object;
    btVector3 linear;  // N s, world
    btVector3 angular; // N m s, world (spin about the old normal)
    double cached_impulse, cached_torsion, cached_exponent, cached_log_beta;  // Patch's, carried over
    double log_half_length;                                   // the l they were computed for
    double log_c;                                             // and the size law in use,
    models::PatchSize size;                                   // before a line's scaling to its part,
    models::RelativeCurvatures size_curvatures;               // on a curved object from this contact
    double size_load;                                         // at this load (0: a flat face)
    btVector3 centre_local;  // its points' centroid in the object's frame: which region (previous_of)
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

  int fingertip_index(const btCollisionObject* body) const;
  // Index of body in world_'s object array (hint: where it was last), -1 if not there.
  int world_index(const btCollisionObject* body, int hint) const;
  void forget_fingertip(int index);
  void drop_fingertips_not_in_world();
  Patch& patch_for(const StagedRow& row, int region);
  void split_regions(double time_step);
  bool footprints_touch(const RegionUnit& a, const RegionUnit& b, const StagedRow& pair, double reach) const;
  const WarmStart* previous_of(const Patch& patch, const btVector3& at) const;
  detail::LineSpan span_over_region(const Patch& patch, const btVector3& centre, const btVector3& direction,
                                    double half_length, const btVector3& normal) const;
  void prepare_patch(Patch& patch, const btContactSolverInfo& info);
  bool reuse_patch_size(Patch& patch, const WarmStart* previous, const models::RelativeCurvatures& curvatures,
                        double load) const;
  void prepare_patch_size(Patch& patch, const detail::ObjectSurfaceAt& surface, const btVector3& t1,
                          const btVector3& t2, const WarmStart* previous, double time_step);
  // A hemicylinder's line contact, on a face or along a cylinder (docs/model.md section 6,
  // "Tilted hemicylinders"): the part of its length in contact from its tilt, the load and the
  // object's edges.
  struct LinePatch {
    double centre = 0.0;       // along t1 from the fingertip body's origin (m)
    double half_length = 0.0;  // l on the face (m)
    double log_c = 0.0;        // ln c of a = c N^gamma over the part in contact
    double indentation = 0.0;  // at the deeper end (m)
    bool cut_by_edge = false;  // part of the length is not over the object
  };
  LinePatch line_patch(const Patch& patch, const detail::ObjectSurfaceAt& surface, const btVector3& centre,
                       const btVector3& t1, const btVector3& t2, double time_step) const;
  template <class Change>
  void reset_contact_row(btSolverConstraint& row, Change change);
  void move_contact_row(btSolverConstraint& row, const btVector3& shift);
  void turn_contact_row(btSolverConstraint& row, const btVector3& normal);
  double previous_normal_force(const Patch& patch, double dt) const;
  static Eigen::Matrix<double, 3, 6> fingertip_jacobian(const Patch& patch);
  Limits limits(const Patch& patch, double time_step) const;
  double normal_impulse(const Patch& patch) const;
  static double torsion_per_impulse(Patch& patch, double normal_impulse, double time_step);
  // The patch's limit set at a normal impulse > 0 (its surface scaled by mu N dt and m_z,max dt).
  static PatchBlock::Limit limit_at(Patch& patch, double normal_impulse, double time_step);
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
  std::vector<Fingertip> fingertips_;
  std::unordered_map<const btCollisionObject*, int> index_of_;
  std::vector<Patch> patches_;             // this solveGroup call; capacity kept across steps
  std::vector<Grasp> grasps_;              // this solveGroup call
  std::vector<PatchReport> reports_;       // this step
  std::vector<WarmStart> warm_previous_, warm_next_;
  PendingCarry pending_;
  PendingCarry warm_pending_;  // loads only, no residual: see warm_start_load
  std::vector<TakenChain> taken_chains_;  // the chains of this solveGroup call, whose rows Bullet skips
  int iteration_ = -1;                     // the iteration being solved
  std::vector<int> friction_row_index_;    // drop_patch_friction_rows' scratch, capacity kept
  std::vector<StagedRow> staged_;          // convertContacts' scratch, capacity kept
  std::vector<RegionUnit> units_;          // split_regions' scratch, capacity kept
};

}  // namespace softfinger::plugin
