#pragma once
// One patch's geometry and soft-finger law in a step, on the state both solvers keep
// (fingertip_patch.hpp): the frame and the object's surface from the points, the shape and size
// law (docs/model.md section 8), a hemicylinder's line contact (section 6, "Tilted
// hemicylinders"), the limits (section 6) and the report. Nothing here touches a solver row or a
// body; the solvers apply what it gives through their own rows.
#include <Eigen/Core>

#include "object_surface.hpp"
#include "softfinger/plugin/fingertip_patch.hpp"

namespace softfinger::plugin::detail {

// The patch's frame as the points and the object's surface give it.
struct PatchFrameReading {
  ObjectSurfaceAt surface;
  btVector3 centre{0, 0, 0};  // the middle of the points' extent along t1 and t2
  btVector3 normal{0, 0, 1};  // unit, object -> fingertip
  btVector3 t1{1, 0, 0}, t2{0, 1, 0};
  bool have_axis = false;     // t1 is a hemicylinder's axis (not lying along the normal)
  // The normal is a box face's, off Bullet's by more than 1 mrad: Bullet's normal rows must be
  // turned to it (left along GJK's, the pair's normal forces would push the object along the
  // face). Only where the caller allowed it (take_face_normal).
  bool turned_to_face = false;
  double lo1 = 0.0, hi1 = 0.0;  // the points' extent along t1 from their centroid (m)
  double in_contact = 0.0;      // a point is in contact at a signed distance up to this (m)
  btVector3 centroid{0, 0, 0};  // of the points in contact: the patch's anchor (PatchState)
};
PatchFrameReading read_patch_frame(const PatchState& patch, const Fingertip& tip, PatchGeometry geometry,
                                   bool take_face_normal);

// The patch's shape and size law from the object's surface (prepare_patch_size in the source),
// at `load` (N: the warm-started one, or 1 N without): the fingertip's own on a flat face, else
// the Hertz contact of both curvatures, reused from `previous` (the same region's patch of the
// previous step, or null) for the same contact.
void prepare_patch_size(PatchState& patch, const ObjectSurfaceAt& surface, const btVector3& t1, const btVector3& t2,
                        double load, const WarmStart* previous);

// The part of a line over the patch's region (line_over_object's span): the union of its compound
// children's spans, or the object's own, and within a concave shape's region its extent.
LineSpan span_over_region(const PatchState& patch, const Fingertip& tip, const btVector3& centre,
                          const btVector3& direction, double half_length, const btVector3& normal);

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
LinePatch line_patch(const PatchState& patch, const Fingertip& tip, const ObjectSurfaceAt& surface,
                     const btVector3& centre, const btVector3& t1, const btVector3& t2, double previous_load);

// The patch's l, centre, indentation and edge cut where they follow from the fingertip's pose
// and the points: a hemicylinder's line contact (line_patch, at the previous step's load in N),
// or a hemicylinder standing on its end (the points' extent); l = 0 for a disc or an ellipse.
// Returns the patch centre.
btVector3 place_patch(PatchState& patch, const Fingertip& tip, const PatchFrameReading& reading, double previous_load);

// The body as the patch block sees it (patch_block.hpp): Bullet's impulse-to-velocity map and
// the arm from its centre of mass to the patch centre; zero for the fixed body.
BodyAtPatch body_at_patch(const btSolverBody& body, const Eigen::Vector3d& centre);

// R' across a line contact (docs/model.md section 8).
double line_radius(double radius, const ObjectSurfaceAt& surface, const btVector3& t2);

// Runs convert (a solver's conversion of `manifold`) with its points' lateral, rolling and spinning
// friction at zero, unless keep_friction: the patch block owns all friction of a fingertip's
// contact, so Bullet's conversion leaves only the normal rows (and friction rows bounded by
// zero). The points get their values back at once, so nothing of this outlives the call (the
// manifold may be solved by another solver next step, or the body unregistered).
template <class Convert>
void convert_without_point_friction(btPersistentManifold& manifold, bool keep_friction, Convert convert) {
  btScalar saved[MANIFOLD_CACHE_SIZE][3];
  const int points = keep_friction ? 0 : manifold.getNumContacts();
  for (int j = 0; j < points; ++j) {
    btManifoldPoint& cp = manifold.getContactPoint(j);
    saved[j][0] = cp.m_combinedFriction;
    saved[j][1] = cp.m_combinedRollingFriction;
    saved[j][2] = cp.m_combinedSpinningFriction;
    cp.m_combinedFriction = cp.m_combinedRollingFriction = cp.m_combinedSpinningFriction = 0;
  }
  convert();
  for (int j = 0; j < points; ++j) {
    btManifoldPoint& cp = manifold.getContactPoint(j);
    cp.m_combinedFriction = saved[j][0];
    cp.m_combinedRollingFriction = saved[j][1];
    cp.m_combinedSpinningFriction = saved[j][2];
  }
}

// Adds a manifold point (the contact of a normal row) to the patch: its position, Bullet's
// signed distance and its normal turned to point from the object into the fingertip.
void add_patch_point(PatchState& patch, const btManifoldPoint& point, bool tip_is_body0);

// Sets the patch's frame and ln(l) once its centre and l are known.
void set_patch_frame(PatchState& patch, const btVector3& centre, const btVector3& n, const btVector3& t1,
                     const btVector3& t2);

// m_z,max / (N dt) = lambda a mu for the iterations (see the source).
double torsion_per_impulse(PatchState& patch, double normal_impulse, double time_step);
// The patch's limit set at a normal impulse > 0 (its surface scaled by mu N dt and m_z,max dt).
PatchBlock::Limit limit_at(PatchState& patch, double normal_impulse, double time_step);

// The law's limits at a normal impulse, in impulses (force x dt).
struct PatchImpulseLimits {
  double normal_impulse, half_width, semi_minor, beta, log_beta, pitch, force_limit, moment_limit;
};
PatchImpulseLimits limits(const PatchState& patch, double normal_impulse, double time_step);

// The report of a patch whose rows carried normal_impulse, with friction impulse (t1, t2, n
// moment) on the object and twist of the object relative to the fingertip; on_bound: the
// friction ended on its limit.
PatchReport patch_report(const PatchState& patch, const Fingertip& tip, double normal_impulse,
                         const Eigen::Vector3d& friction_impulse, const Eigen::Vector3d& twist, bool on_bound,
                         double time_step);

// What the patch leaves for the same pair next step, with its friction impulse.
WarmStart warm_start_of(const PatchState& patch, const Eigen::Vector3d& friction_impulse);
// Takes over the previous step's torsion linearisation where it holds for this patch's l and
// size law, and returns the previous friction impulse in this patch's frame.
Eigen::Vector3d take_warm_start(PatchState& patch, const WarmStart& previous);

}  // namespace softfinger::plugin::detail
