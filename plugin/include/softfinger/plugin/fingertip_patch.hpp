#pragma once
// What the soft-finger solvers share: SoftFingerSolver (btDiscreteDynamicsWorld, rigid bodies) and
// MultiBodySoftFingerSolver (btMultiBodyDynamicsWorld, Featherstone links). The patch report, the
// registry of fingertips, a patch's state and what carries over from one step to the next. The
// patch's geometry and law (docs/model.md sections 6 and 8) are computed by one implementation
// on this state (the plugin's patch_steps); the solvers differ only in how a patch's rows reach
// the bodies. Users need only the report types at the top.
#include <btBulletDynamicsCommon.h>

#include <unordered_map>
#include <vector>

#include "softfinger/models/soft_finger_law.hpp"
#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/plugin/patch_block.hpp"

namespace softfinger::plugin {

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
  // compound children or a concave shape's parts lie apart under the fingertip (SoftFingerSolver;
  // MultiBodySoftFingerSolver keeps one patch per pair).
  int regions = 1;
};

// Sliding speed (m/s) above which a patch is reported as slipping even if its last block solve
// stuck: a converged stick leaves a twist of order 1e-7 m/s in float Bullet; the grasp scenarios
// call 2e-4 m/s slip.
inline constexpr double kStickSpeed = 1e-4;

// Number of manifold points one patch holds (four manifolds of Bullet's four points). More
// points in one region of the same two bodies start a second patch.
inline constexpr int kMaxPatchPoints = 16;

namespace detail {

// A registered fingertip: its description, its law and where its body was last seen.
struct Fingertip {
  explicit Fingertip(const FingertipDescription& d);  // validates d (throws naming the field)
  btCollisionObject* body = nullptr;  // read only while it is in the world's object array
  FingertipDescription description;
  int world_index = -1;  // where it was last found in the world's object array
  int proxy_id = -1;     // its broadphase proxy's id when registered
  bool cylinder = true;
  btVector3 axis_local{0, 0, 1};  // unit, body frame
  models::SoftFingerLaw law;      // a, lambda and the limits (soft_finger_law.hpp)
};

// What a patch carries into the same pair's patch of the next step.
struct WarmStart {
  const btCollisionObject* fingertip;
  const btCollisionObject* object;
  btVector3 linear;   // N s, world
  btVector3 angular;  // N m s, world (spin about the old normal)
  double cached_impulse, cached_torsion, cached_exponent, cached_log_beta;  // PatchState's, carried over
  double log_half_length;                                   // the l they were computed for
  double log_c;                                             // and the size law in use,
  models::PatchSize size;                                   // before a line's scaling to its part,
  models::RelativeCurvatures size_curvatures;               // on a curved object from this contact
  double size_load;                                         // at this load (0: a flat face)
  btVector3 centre_local;  // its points' centroid in the object's frame: which region (previous)
};

// The previous step's warm starts, and this step's as they are recorded.
class WarmStarts {
 public:
  void next_step() {
    previous_.swap(next_);
    next_.clear();
  }
  void record(const WarmStart& w) { next_.push_back(w); }
  // The previous step's patch of the same region: of the pair's patches, the one whose points'
  // centroid, in the object's frame, was nearest to `at` (world). A pair with one patch finds its
  // own; with several (docs/model.md section 8, "Several regions") each region keeps its own warm
  // start, since regions lie apart by more than they move in a step. Null if the pair had none.
  const WarmStart* previous(const btCollisionObject* fingertip, const btCollisionObject* object,
                            const btVector3& at) const;
  void forget(const btCollisionObject* fingertip);  // computed with a description no longer in use

 private:
  std::vector<WarmStart> previous_, next_;
};

// The fingertips registered with one solver for the bodies of its world. A registration lasts
// while its body is in the world: drop_not_in forgets the fingertips no longer in the world's
// object array (removed, or removed and deleted: the pointer is searched for in the array, never
// read), and those whose broadphase proxy changed (a body built at the same address).
class FingertipRegistry {
 public:
  explicit FingertipRegistry(WarmStarts& warm_starts) : warm_starts_(warm_starts) {}
  // Registers body of world (replacing its description if it is registered); returns its index.
  // Throws std::invalid_argument naming the field, or if the body is not in the world;
  // std::logic_error if there is no world (the solver is not attached), after the description's
  // check.
  int add(btCollisionObject& body, const FingertipDescription& description, const btCollisionWorld* world);
  bool remove(const btCollisionObject& body);  // false if not registered; the body is not read
  const FingertipDescription* description(const btCollisionObject& body) const;  // nullptr if not registered
  void drop_not_in(const btCollisionWorld& world);
  int index(const btCollisionObject* body) const;  // -1 if not registered
  const Fingertip& operator[](int index) const { return fingertips_[std::size_t(index)]; }
  int size() const { return static_cast<int>(fingertips_.size()); }

 private:
  void forget(int index);
  WarmStarts& warm_starts_;
  std::vector<Fingertip> fingertips_;
  std::unordered_map<const btCollisionObject*, int> index_of_;
};

// What reads of a contact and the law make of one patch in a step, whichever solver rows it has.
struct PatchState {
  int fingertip = -1;  // index in the registry
  const btCollisionObject* fingertip_object = nullptr;
  const btCollisionObject* object = nullptr;
  int row_count = 0;  // manifold points in the patch (one normal row each)
  btVector3 points[kMaxPatchPoints];
  double distances[kMaxPatchPoints];  // m, Bullet's signed distance (< 0: penetration)
  btVector3 normal_sum{0, 0, 0};      // of the points' normals, object -> fingertip
  int object_child = -1;              // the object's compound child at the contact (-1: none)
  int region = -1;                    // its region of the pair (the solver's split into regions)
  btVector3 anchor{0, 0, 0};          // the centroid of its points in contact (world)
  // The compound children whose points in contact make up this region (docs/model.md section
  // 8, "Several regions"): a line is clipped to the union of their faces (span_over_region).
  int children[kMaxPatchPoints];
  int child_count = 0;
  // A region cut out of a concave shape by a gap under the line: its extent along the
  // fingertip's axis from the fingertip's origin (m), to which its line is clipped (from > to:
  // not cut out), and its face's outward normal from its triangles (zero: not cut out).
  double region_from = 0.0, region_to = 0.0;
  btVector3 region_normal{0, 0, 0};
  PatchFrame frame;
  double half_length = 0.0;
  double mu = 0.0;
  double log_half_length = 0.0;  // ln(l), for the law's logarithmic form
  // A line contact's size law over the fingertip's whole length, before it is scaled to the
  // part in contact (size.log_c): what the next step's reuse of a curved object's law needs.
  double line_log_c = 0.0;
  double indentation = 0.0;                    // PatchReport's (a line contact's, else 0)
  const models::SoftFingerLaw* law = nullptr;  // the fingertip's
  models::PatchSize size;                      // shape and size law: the law's flat_patch() on a face
  // On a curved object: what the size law was computed from (the contact's relative
  // curvatures, and the load), so that the next step can reuse it (prepare_patch_size).
  models::RelativeCurvatures size_curvatures;
  double size_load = 0.0;
  ObjectSurfaceReading object_surface = ObjectSurfaceReading::flat;
  btVector3 major_axis{0, 0, 0};  // the ellipse's, world
  bool cut_by_edge = false;       // PatchReport's
  const models::IntegratedLimitSurface* surface = nullptr;  // null: the ellipse
  PatchBlock block;
  // lambda a mu at normal impulse cached_impulse and its exponent e = d ln(lambda a)/d ln N,
  // for the iterations (see torsion_per_impulse).
  double cached_impulse = -1.0, cached_torsion = 0.0, cached_exponent = 0.0;
  double cached_log_beta = 0.0;  // ln(beta) at cached_impulse, for the integrated surface
};

}  // namespace detail
}  // namespace softfinger::plugin
