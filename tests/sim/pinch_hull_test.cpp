// The pinch scene on polyhedra and on a disc (docs/model.md section 8, "In the solver" and
// "Edges"): a convex hull of the box's 8 corners gives the box's patches and onsets (level,
// overhanging its edge, tilted); a hemicylinder across a prism's polygon or a cylinder's cap
// longer than the face gets the part of its length over it. The prediction is the rectangle of
// that length L_c, found here from the scene options' own geometry (the line's crossings with
// the polygon's sides, the disc's chord 2 sqrt(r^2 - d^2)), with section 3's Hertz line contact
// over it, a = sqrt(4 N R / (pi L_c E*)), and lambda(k, (L_c / 2) / a) by integration: not the
// solver's table or its clipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/sim/pinch_scene.hpp"

namespace softfinger::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

PinchSceneOptions scene(PinchObject object) {
  PinchSceneOptions o;
  o.fingertip.shape = models::FingertipShape::hemicylinder;
  o.object = object;
  o.grip_force = 5.0;
  o.load_angle_deg = 90.0;  // pure torsion
  return o;
}

// The fingertip's line: y from -L/2 to L/2 at z = 0; the object's face centred at (shift along,
// shift across). {from, to} in y of the part over the face.
struct Span {
  double from, to;
};
Span over_face(const PinchSceneOptions& o) {
  const double tip = 0.5 * o.fingertip.length, y0 = o.box_shift_along_axis, z0 = o.object_shift_across;
  double lo = -tip, hi = tip;
  if (o.object == PinchObject::disc) {
    const double half = std::sqrt(o.object_radius * o.object_radius - z0 * z0);
    lo = std::max(lo, y0 - half), hi = std::min(hi, y0 + half);
  } else if (o.object == PinchObject::prism) {
    // The crossings of the polygon's sides with z = 0.
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (int k = 0; k < o.object_sides; ++k) {
      const double a = o.object_turn_deg * kDegree + 2.0 * std::numbers::pi * k / o.object_sides;
      const double b = a + 2.0 * std::numbers::pi / o.object_sides;
      const double py = y0 + o.object_radius * std::cos(a), pz = z0 + o.object_radius * std::sin(a);
      const double qy = y0 + o.object_radius * std::cos(b), qz = z0 + o.object_radius * std::sin(b);
      if (pz * qz > 0.0 || pz == qz) continue;
      const double y = py + (qy - py) * (0.0 - pz) / (qz - pz);
      first = std::min(first, y), last = std::max(last, y);
    }
    lo = std::max(lo, first), hi = std::min(hi, last);
  } else {
    const double half = 0.5 * (o.box_length_along_axis > 0.0 ? o.box_length_along_axis : o.box_edge);
    lo = std::max(lo, y0 - half), hi = std::min(hi, y0 + half);
  }
  return {lo, hi};
}

double half_width(const PinchSceneOptions& o, double normal_force, double length) {
  const double nu = o.fingertip.contact_size.poisson;
  const double e_star = o.fingertip.contact_size.modulus / (1.0 - nu * nu);
  return std::sqrt(4.0 * normal_force * o.fingertip.radius / (std::numbers::pi * length * e_star));
}

struct Measured {
  std::vector<plugin::PatchReport> patches;  // after the grip settled and 50 steps more
  double onset;                              // the pair's torque at slip (N m)
};
Measured measure(const PinchSceneOptions& o) {
  Measured m;
  {
    PinchScene scene(o);
    scene.settle(0.2);
    for (int i = 0; i < 50; ++i) scene.step(0.0);
    m.patches = scene.soft_solver()->patch_reports();
  }
  PinchProtocol protocol;
  protocol.measure_creep = false;
  const PinchResult r = run_pinch(o, protocol);
  m.onset = r.slip_load_fraction.has_value() ? *r.slip_load_fraction * r.capacity.torque
                                             : std::numeric_limits<double>::quiet_NaN();
  return m;
}

struct Case {
  const char* name;
  PinchSceneOptions options;
};

Case with(const char* name, PinchObject object, double shift_along, double shift_across, double radius = 0.02,
          int sides = 6, double turn_deg = 90.0) {
  PinchSceneOptions o = scene(object);
  o.box_shift_along_axis = shift_along;
  o.object_shift_across = shift_across;
  o.object_radius = radius;
  o.object_sides = sides;
  o.object_turn_deg = turn_deg;
  return {name, o};
}

class PinchOverAFace : public ::testing::TestWithParam<Case> {};

TEST_P(PinchOverAFace, PatchIsThePartOnTheFaceAndSpinsAtItsTorque) {
  const PinchSceneOptions& o = GetParam().options;
  const Span span = over_face(o);
  const double length = span.to - span.from;
  ASSERT_LT(length, o.fingertip.length * (1.0 - 1e-3)) << "the case must cut the line";
  const Measured m = measure(o);
  ASSERT_EQ(m.patches.size(), 2u);
  for (const plugin::PatchReport& r : m.patches) {
    EXPECT_EQ(r.object_surface, plugin::ObjectSurfaceReading::flat);
    EXPECT_FALSE(r.outside_model);
    EXPECT_TRUE(r.cut_by_edge);
    EXPECT_GT(std::abs(double(r.normal.x())), 1.0 - 1e-9);
    // Measured: l within 1.3e-9 m, the centre within 2.7e-10 m, a within 9.5e-8 relative (at
    // the report's normal force; the solver's a is from the previous step's).
    EXPECT_NEAR(r.half_length, 0.5 * length, 1e-8);
    EXPECT_NEAR(double(r.centre.y()), 0.5 * (span.from + span.to), 1e-8);
    EXPECT_NEAR(r.half_width / half_width(o, r.normal_force, length), 1.0, 5e-7);
  }
  ASSERT_TRUE(std::isfinite(m.onset)) << "no slip";
  const double a = half_width(o, o.grip_force, length);
  const double predicted =
      2.0 * models::rectangle_pitch(o.fingertip.k, 0.5 * length / a) * a * o.fingertip.mu * o.grip_force;
  std::printf("%s: L_c %.4f mm, centre %+.4f mm, onset %.6g N m, predicted %.6g N m (%+.3f %%)\n", GetParam().name,
              1e3 * length, 0.5e3 * (span.from + span.to), m.onset, predicted, 100.0 * (m.onset / predicted - 1.0));
  // Measured: +0.010 to +0.035 % (the ramp's detection lag, as on the box); about four times it.
  EXPECT_NEAR(m.onset / predicted, 1.0, 1.5e-3);
}

INSTANTIATE_TEST_SUITE_P(
    Faces, PinchOverAFace,
    ::testing::Values(
        // The box's corners as a hull, overhung by 5 mm; prisms whose polygon the line crosses
        // through its centre and off it (both ends cut by slanted sides); a disc's chord.
        with("hull_overhanging_by_5_mm", PinchObject::hull, 0.015, 0.0),
        with("hexagon_across", PinchObject::prism, 0.0, 0.0, 0.009, 6, 90.0),
        with("hexagon_off_centre", PinchObject::prism, 0.002, 0.003, 0.009, 6, 100.0),
        with("pentagon_off_centre", PinchObject::prism, -0.001, -0.002, 0.008, 5, 20.0),
        with("disc_across", PinchObject::disc, 0.0, 0.0, 0.008),
        with("disc_off_centre", PinchObject::disc, 0.002, 0.004, 0.008)),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// The hull of the box's corners against the box: level, overhanging by 2 and 8 mm, a plate
// narrower than the fingertip and tilted 3 and 10 degrees, the same patches (l, centre, a, normal)
// and the same onset.
struct Pair {
  const char* name;
  double box_length, shift, tilt_deg;
};
class HullAsBox : public ::testing::TestWithParam<Pair> {};

TEST_P(HullAsBox, SamePatchesAndOnset) {
  PinchSceneOptions box = scene(PinchObject::box);
  box.box_length_along_axis = GetParam().box_length;
  box.box_shift_along_axis = GetParam().shift;
  box.fingertip_tilt_deg = GetParam().tilt_deg;
  PinchSceneOptions hull = box;
  hull.object = PinchObject::hull;
  const Measured on_box = measure(box), on_hull = measure(hull);
  ASSERT_EQ(on_box.patches.size(), 2u);
  ASSERT_EQ(on_hull.patches.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const plugin::PatchReport &b = on_box.patches[i], &h = on_hull.patches[i];
    EXPECT_EQ(h.object_surface, plugin::ObjectSurfaceReading::flat);
    EXPECT_EQ(h.cut_by_edge, b.cut_by_edge);
    EXPECT_EQ(h.outside_model, b.outside_model);
    EXPECT_GT(double(h.normal.dot(b.normal)), 1.0 - 1e-9);
    // Measured: l and the centre within 3e-9 m, a within 2e-6 relative (Bullet's box and hull
    // contacts settle to normal forces that differ at float rounding), the normals equal.
    EXPECT_NEAR(h.half_length, b.half_length, 1e-8);
    EXPECT_NEAR(double(h.centre.y()), double(b.centre.y()), 1e-8);
    EXPECT_NEAR(h.half_width / b.half_width, 1.0, 1e-5);
  }
  ASSERT_TRUE(std::isfinite(on_box.onset) && std::isfinite(on_hull.onset));
  std::printf("%s: onset on the hull / on the box %.9f\n", GetParam().name, on_hull.onset / on_box.onset);
  // Measured: the same step of the ramp (a step is 5e-5 of the load); four steps.
  EXPECT_NEAR(on_hull.onset / on_box.onset, 1.0, 2e-4);
}

INSTANTIATE_TEST_SUITE_P(Boxes, HullAsBox,
                         ::testing::Values(Pair{"level", 0.0, 0.0, 0.0}, Pair{"overhanging_by_2_mm", 0.04, 0.012, 0.0},
                                           Pair{"overhanging_by_8_mm", 0.04, 0.018, 0.0},
                                           Pair{"plate_4_mm_off_centre", 0.004, 0.003, 0.0},
                                           Pair{"tilted_3_deg", 0.0, 0.0, 3.0}, Pair{"tilted_10_deg", 0.0, 0.0, 10.0}),
                         [](const ::testing::TestParamInfo<Pair>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace softfinger::sim

namespace softfinger::sim {
namespace {

// A scene that cannot be built says which option is wrong.
TEST(PinchOverAFaceOptions, BadOnesAreRefusedByName) {
  const auto message = [](const PinchSceneOptions& o) {
    try {
      PinchScene scene(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  PinchSceneOptions o = scene(PinchObject::prism);
  o.object_sides = 2;
  EXPECT_EQ(message(o).rfind("object_sides:", 0), 0u) << message(o);
  o = scene(PinchObject::disc);
  o.object_shift_across = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(o).rfind("object_shift_across:", 0), 0u) << message(o);
  o.object_shift_across = 0.03;  // beyond the 20 mm disc: the line misses its cap
  EXPECT_EQ(message(o).rfind("object_shift_across:", 0), 0u) << message(o);
  o = scene(PinchObject::prism);
  o.object_turn_deg = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(o).rfind("object_turn_deg:", 0), 0u) << message(o);
  o = scene(PinchObject::disc);
  o.fingertip_tilt_deg = 5.0;
  EXPECT_EQ(message(o).rfind("fingertip_tilt_deg:", 0), 0u) << message(o);
}

}  // namespace
}  // namespace softfinger::sim
