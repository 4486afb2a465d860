// `softfinger simulate`: the JSON contract, the trace file, and bad input (exit code 2, one line
// on stderr naming the argument, no trace file left behind).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_runner.hpp"
#include "oracle/soft_finger_oracle.hpp"
#include "softfinger/models/hertz_contact.hpp"
#include "softfinger/models/limit_surface.hpp"

namespace softfinger::test {
namespace {

// The solver settings are options, and the report says what it ran with. The hold at 10
// iterations and 2 ms steps takes 1.1 s of simulated time in fewer steps than at 1 ms.
TEST(SimulateCli, JointCouplingIsAnOptionAndReported) {
  const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere",
                                      "--joint-coupling", "off", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("solver").at("joint_coupling").get<bool>());
  EXPECT_EQ(j.at("solver").at("iterations"), 10);  // Bullet's default
}

TEST(SimulateCli, SolverSettingsAreOptionsAndReported) {
  const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere",
                                      "--iterations", "10", "--dt", "0.002", "--warm-starting",
                                      "off", "--randomize-order", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("iterations"), 10);
  EXPECT_DOUBLE_EQ(j.at("dt").get<double>(), 0.002);
  EXPECT_EQ(j.at("solver").at("iterations"), 10);
  EXPECT_FALSE(j.at("solver").at("warm_starting").get<bool>());
  EXPECT_TRUE(j.at("solver").at("randomize_order").get<bool>());
  EXPECT_TRUE(j.at("solver").at("split_impulse").get<bool>());
  EXPECT_TRUE(j.at("solver").at("joint_coupling").get<bool>());  // on unless switched off
  EXPECT_NEAR(j.at("sim_time_s").get<double>(), 0.002 * j.at("steps").get<double>(), 1e-9);
  // A soft grasp at 5 N (a = 3.0 mm, under R/3 = 3.3 mm): outside the model only while the
  // object is held still for the grip to settle (0.2 s), when how the coupled fingers share the
  // push is undetermined and one fingertip took 8 to 11 N (measured: 99 of those 100 steps).
  EXPECT_LE(j.at("steps_outside_model").get<long>(), std::lround(0.2 / 0.002) + 1);
  EXPECT_TRUE(j.at("measured").contains("largest_relative_spin_rad_per_s"));
  EXPECT_TRUE(j.at("measured").contains("largest_relative_speed_m_per_s"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--iterations", "0"}, {"--dt", "1"}, {"--dt", ""},
        {"--warm-starting", "maybe"}, {"--joint-coupling", "yes"}}) {
    std::vector<std::string> args = {"simulate", "--scenario", "hold", "--fingertip", "hemisphere"};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliResult e = run_softfinger(args);
    EXPECT_EQ(e.exit_code, 2) << bad[0];
    EXPECT_NE(e.err.find(bad[0]), std::string::npos) << e.err;
  }
}

// --friction native: Bullet's own friction, reported with the spinning and rolling friction it
// set; soft is the default and is reported too.
TEST(SimulateCli, FrictionIsAnOptionAndReported) {
  const CliResult soft = run_softfinger({"simulate", "--scenario", "hold", "--fingertip",
                                         "hemisphere", "--format", "json"});
  ASSERT_EQ(soft.exit_code, 0) << soft.err;
  const nlohmann::json s = nlohmann::json::parse(soft.out);
  EXPECT_EQ(s.at("friction"), "soft");
  EXPECT_FALSE(s.contains("native_spinning_friction"));
  const CliResult native =
      run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--friction",
                      "native", "--native-rolling-friction", "1e-9", "--format", "json"});
  ASSERT_EQ(native.exit_code, 0) << native.err;
  const nlohmann::json n = nlohmann::json::parse(native.out);
  EXPECT_EQ(n.at("friction"), "native");
  EXPECT_GT(n.at("native_spinning_friction").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(n.at("native_rolling_friction").get<double>(), 1e-9);
  EXPECT_FALSE(n.at("solver").at("joint_coupling").get<bool>());
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--friction", "coulomb"}, {"--native-rolling-friction", "1e-3"}}) {
    std::vector<std::string> args = {"simulate", "--scenario", "hold", "--fingertip", "hemisphere"};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliResult e = run_softfinger(args);
    EXPECT_EQ(e.exit_code, 2) << bad[0];
    ASSERT_EQ(e.error_lines().size(), 1u) << e.err;
    EXPECT_NE(e.err.find(bad[0]), std::string::npos) << e.err;
  }
}

TEST(SimulateCli, ReleaseJsonHasTheContractFields) {
  TemporaryDirectory dir;
  const auto trace = dir.path() / "release.csv";
  const CliResult r = run_softfinger({"simulate", "--scenario", "release", "--fingertip",
                                      "hemisphere", "--format", "json", "--trace", trace.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("scenario"), "release");
  for (const char* key : {"shape", "radius", "length", "mu", "k", "c", "gamma"})
    EXPECT_TRUE(j.at("fingertip").contains(key)) << key;
  EXPECT_EQ(j.at("fingertip").at("shape"), "hemisphere");
  EXPECT_TRUE(j.at("object").contains("mass"));
  EXPECT_TRUE(j.at("object").contains("offset"));
  const double predicted = j.at("predicted").at("onset_grip_force").get<double>();
  const double measured = j.at("measured").at("onset_grip_force").get<double>();
  EXPECT_DOUBLE_EQ(j.at("ratio").get<double>(), measured / predicted);
  EXPECT_TRUE(j.at("slipped").get<bool>());
  EXPECT_GT(j.at("steps").get<long>(), 0);
  EXPECT_GT(j.at("sim_time_s").get<double>(), 0.0);
  EXPECT_TRUE(j.contains("wall_s"));

  // One row per step after the header, with the per-patch columns.
  std::ifstream in(trace);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("left_utilisation"), std::string::npos);
  EXPECT_NE(header.find("right_regime"), std::string::npos);
  EXPECT_NE(header.find("left_patch_shape,left_a_m,left_b_m,left_object_surface,left_cut_by_edge"), std::string::npos);
  long rows = 0;
  std::string last;
  for (std::string line; std::getline(in, line);) ++rows, last = line;
  EXPECT_EQ(rows, j.at("steps").get<long>());
  // A hemisphere on the box's face: a disc (b = a) on a flat surface, at the end of each row.
  EXPECT_NE(last.find(",disc,"), std::string::npos) << last;
  // ... then l and the indentation of each side, 0 for a disc.
  EXPECT_NE(header.find("left_l_m,left_indentation_m,right_l_m,right_indentation_m"), std::string::npos);
  EXPECT_EQ(last.substr(last.size() - 15), ",flat,0,0,0,0,0") << last;
  // Only the trace itself is in the directory (the temporary file was renamed).
  long files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1);
}

// The report says what each patch assumed (docs/model.md section 8): "patches", one object per
// fingertip side, at the step "patches_at" names. The expected values come from the URDF's text
// (the oracle's reader) and closed forms: l = L / 2, a = sqrt(4 N R / (pi L E*)) for the
// hemicylinder's rectangle, (3 N R / (4 E*))^(1/3) for the hemisphere's disc, at each patch's
// reported normal force; lambda by integration (models/, not the solver's table).
double closed_form_half_width(const oracle::Fingertip& f, double normal_force) {
  const double e_star = f.modulus / (1.0 - f.poisson * f.poisson);
  if (!f.hertz) return f.c * std::pow(normal_force, f.gamma);
  return f.shape == oracle::Shape::hemicylinder
             ? std::sqrt(4.0 * normal_force * f.radius / (std::numbers::pi * f.length * e_star))
             : std::cbrt(3.0 * normal_force * f.radius / (4.0 * e_star));
}

TEST(SimulateCli, JsonSaysWhatEachPatchAssumed) {
  for (const char* shape : {"hemicylinder", "hemisphere"}) {
    SCOPED_TRACE(shape);
    const oracle::Fingertip tip =
        oracle::fingertip_from_urdf(std::string(SOFTFINGER_URDF_DIR) + "/gripper_" + shape + ".urdf");
    ASSERT_TRUE(tip.hertz);
    const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", shape, "--format", "json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    // No onset in a hold: the last step's patches.
    EXPECT_EQ(j.at("patches_at"), "end");
    EXPECT_DOUBLE_EQ(j.at("patches_time_s").get<double>(), j.at("sim_time_s").get<double>());
    const nlohmann::json& patches = j.at("patches");
    ASSERT_EQ(patches.size(), 2u);
    EXPECT_EQ(patches[0].at("side"), "left");
    EXPECT_EQ(patches[1].at("side"), "right");
    for (const nlohmann::json& p : patches) {
      ASSERT_TRUE(p.at("in_contact").get<bool>()) << p;
      const double n = p.at("normal_force").get<double>();
      const double a = p.at("half_width").get<double>();
      // Measured: N within 2.1e-7 of the grip force; a the closed form at it to rounding (6e-16);
      // lambda within 1.3e-8 of the integration (the solver's pitch table), the disc's to the last
      // digit; beta l / a to rounding.
      EXPECT_NEAR(n / j.at("grip_force").get<double>(), 1.0, 1e-6);
      EXPECT_NEAR(a / closed_form_half_width(tip, n), 1.0, 1e-12);
      EXPECT_EQ(p.at("object_surface"), "flat");
      EXPECT_FALSE(p.at("cut_by_edge").get<bool>());
      EXPECT_FALSE(p.at("outside_model").get<bool>());
      EXPECT_EQ(p.at("regions").get<int>(), 1);  // a box face: one region per fingertip
      ASSERT_EQ(p.at("centre").size(), 3u);
      EXPECT_EQ(p.at("major_axis"), nlohmann::json::array({0.0, 0.0, 0.0}));
      if (tip.shape == oracle::Shape::hemicylinder) {
        EXPECT_EQ(p.at("shape"), "rectangle");
        EXPECT_NEAR(p.at("half_length").get<double>(), 0.5 * tip.length, 1e-9);
        EXPECT_EQ(p.at("semi_minor").get<double>(), 0.0);
        EXPECT_NEAR(p.at("beta").get<double>() / (0.5 * tip.length / a), 1.0, 1e-12);
        EXPECT_NEAR(p.at("pitch").get<double>() / models::rectangle_pitch(tip.k, p.at("beta").get<double>()), 1.0, 5e-8);
      } else {
        EXPECT_EQ(p.at("shape"), "disc");
        EXPECT_EQ(p.at("semi_minor").get<double>(), a);
        EXPECT_EQ(p.at("half_length").get<double>(), 0.0);
        EXPECT_EQ(p.at("beta").get<double>(), 1.0);
        EXPECT_NEAR(p.at("pitch").get<double>() / models::disc_pitch(tip.k), 1.0, 1e-12);
      }
    }
    // The centres are on the object's faces either side of it: as far apart as it is wide along
    // the grip axis (measured: 3.7e-9 m further apart).
    double gap = 0.0;
    for (int i = 0; i < 3; ++i)
      gap += std::pow(patches[0].at("centre")[i].get<double>() - patches[1].at("centre")[i].get<double>(), 2);
    EXPECT_NEAR(std::sqrt(gap), j.at("object").at("grasped_width").get<double>(), 2e-8);
  }
}

// The hemisphere on the upright cylinder: the Hertz ellipse of a sphere on a cylinder (the Hertz
// solution of models/ from the URDFs' radii, at the reported normal force), its major axis along
// the cylinder's (world z), read as a curved surface.
TEST(SimulateCli, JsonSaysAPatchOnTheCylinderIsAnEllipse) {
  const oracle::Fingertip tip =
      oracle::fingertip_from_urdf(std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemisphere.urdf");
  const std::string cylinder = read_whole_file(std::string(SOFTFINGER_URDF_DIR) + "/cylinder.urdf");
  const std::string attribute = "<cylinder radius=\"";
  const std::size_t at = cylinder.find(attribute);
  ASSERT_NE(at, std::string::npos);
  const double object_radius = std::stod(cylinder.substr(at + attribute.size()));
  const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--object",
                                      "cylinder", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const nlohmann::json& p : j.at("patches")) {
    ASSERT_TRUE(p.at("in_contact").get<bool>()) << p;
    EXPECT_EQ(p.at("shape"), "ellipse");
    EXPECT_EQ(p.at("object_surface"), "curved");
    EXPECT_FALSE(p.at("outside_model").get<bool>());
    models::HertzGeometry geometry;
    geometry.fingertip = models::sphere_surface(tip.radius);
    geometry.object = models::cylinder_surface(object_radius);
    const models::HertzContact hertz = models::hertz_contact(
        geometry, tip.modulus / (1.0 - tip.poisson * tip.poisson), p.at("normal_force").get<double>());
    // Measured: a within 6.7e-10 of Hertz's, b within 2.2e-9 (Bullet's float radius), the axis
    // along z to float rounding.
    EXPECT_NEAR(p.at("half_width").get<double>() / hertz.semi_major, 1.0, 5e-9);
    EXPECT_NEAR(p.at("semi_minor").get<double>() / hertz.semi_minor, 1.0, 1e-8);
    EXPECT_LT(p.at("semi_minor").get<double>(), 0.9 * p.at("half_width").get<double>());
    EXPECT_NEAR(std::abs(p.at("major_axis")[2].get<double>()), 1.0, 1e-7);
  }
}

// With an onset the patches are the last step's before the motion began: the step at which the
// measurement's patch_normal_force (their mean) was taken, one step before onset_time_s.
TEST(SimulateCli, PatchesOfAnOnsetAreTheLastStepsBeforeIt) {
  const CliResult r =
      run_softfinger({"simulate", "--scenario", "release", "--fingertip", "hemisphere", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("patches_at"), "before_onset");
  EXPECT_NEAR(j.at("patches_time_s").get<double>(),
              j.at("measured").at("onset_time_s").get<double>() - j.at("dt").get<double>(), 1e-9);
  EXPECT_LT(j.at("patches_time_s").get<double>(), j.at("sim_time_s").get<double>());
  const nlohmann::json& patches = j.at("patches");
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_DOUBLE_EQ(0.5 * (patches[0].at("normal_force").get<double>() + patches[1].at("normal_force").get<double>()),
                   j.at("measured").at("patch_normal_force").get<double>());
  for (const nlohmann::json& p : patches) {
    EXPECT_EQ(p.at("shape"), "disc");
    EXPECT_EQ(p.at("semi_minor"), p.at("half_width"));
  }
  // The text report has them too.
  const CliResult text = run_softfinger({"simulate", "--scenario", "release", "--fingertip", "hemisphere"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("patches at: the last step before the onset"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("left patch: disc, a "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("right patch: disc, a "), std::string::npos) << text.out;
}

struct BadInput {
  std::vector<std::string> args;
  std::string names;  // what the one stderr line must mention
};

class SimulateBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(SimulateBadInput, ExitsTwoWithOneLineAndNoTrace) {
  TemporaryDirectory dir;
  const auto trace = dir.path() / "trace.csv";
  std::vector<std::string> args = {"simulate"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  args.insert(args.end(), {"--trace", trace.string()});
  const CliResult r = run_softfinger(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_NE(r.error_lines()[0].find(GetParam().names), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

INSTANTIATE_TEST_SUITE_P(
    Arguments, SimulateBadInput,
    ::testing::Values(
        BadInput{{"--scenario", "juggle", "--fingertip", "hemisphere"}, "--scenario"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--object", "sphere"},
                 "--object"},
        BadInput{{"--scenario", "hold", "--fingertip", "cube"}, "--fingertip"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--mass", "-1"}, "--mass"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--grip-force", "-3"},
                 "--grip-force"},
        BadInput{{"--scenario", "pivot", "--fingertip", "hemisphere", "--object", "box"},
                 "--object"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--urdf",
                  std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf/malformed.urdf"},
                 "malformed.urdf"},
        // Object files: pivot's default offset of 20 mm is beyond the 50 mm box's reach (15 mm);
        // release grips an object file at its centre of mass; too wide for the open gripper; no
        // collision to grip.
        BadInput{{"--scenario", "pivot", "--fingertip", "hemisphere", "--object",
                  std::string(SOFTFINGER_URDF_DIR) + "/box.urdf"},
                 "--offset"},
        BadInput{{"--scenario", "release", "--fingertip", "hemisphere", "--object",
                  std::string(SOFTFINGER_URDF_DIR) + "/box.urdf", "--offset", "0.01"},
                 "--offset"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--object",
                  std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf/object_too_wide.urdf"},
                 "--object"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--object",
                  std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf/object_without_collision.urdf"},
                 "--object"},
        // Perturbed grasps: beyond the largest turn, the grip point off the bar's 40 mm face,
        // the round cylinder shifted across, a turn in lift, not a number.
        BadInput{{"--scenario", "pivot", "--fingertip", "hemisphere", "--grasp-angle", "60"}, "--grasp-angle"},
        BadInput{{"--scenario", "pivot", "--fingertip", "hemisphere", "--grasp-shift-z", "0.015"},
                 "--grasp-shift-z"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--object", "cylinder", "--grasp-shift-x",
                  "0.002"},
                 "--grasp-shift-x"},
        BadInput{{"--scenario", "lift", "--fingertip", "hemisphere", "--grasp-angle", "3"}, "--grasp-angle"},
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--grasp-shift-x", "nan"}, "--grasp-shift-x"},
        // The box shifted up by 30 mm (its face allows 40) reaches into the palm.
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--grasp-shift-z", "0.03"}, "--grasp-shift-z"},
        // The shape asked for must be the URDF's (it used to simulate the URDF's silently).
        BadInput{{"--scenario", "hold", "--fingertip", "hemisphere", "--urdf",
                  std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemicylinder.urdf"},
                 "--fingertip"}));

// A gripper whose fingertips slide on the integrated limit surface (the URDF's limit_surface
// attribute) is simulated on it and predicted on it, the ellipse's prediction next to it;
// --limit-surface overrides the URDF, and a surface it does not know is refused.
TEST(SimulateCli, PredictsOnTheFingertipsLimitSurfaceAndShowsTheOther) {
  TemporaryDirectory dir;
  std::string urdf = read_whole_file(std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemisphere.urdf");
  const std::string attribute = "limit_surface=\"integrated\" ";
  int inserted = 0;
  for (std::size_t at = urdf.find("poisson=\"0.5\""); at != std::string::npos;
       at = urdf.find("poisson=\"0.5\"", at + attribute.size() + 1), ++inserted)
    urdf.insert(at, attribute);
  ASSERT_EQ(inserted, 2);  // both fingertips
  const auto path = dir.path() / "gripper_integrated.urdf";
  std::ofstream(path) << urdf;
  const auto pivot = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"simulate", "--scenario", "pivot", "--fingertip", "hemisphere",
                                  "--urdf", path.string(), "--format", "json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_softfinger(args);
  };
  for (const std::string surface : {"integrated", "ellipse"}) {
    const CliResult r = surface == "integrated" ? pivot({}) : pivot({"--limit-surface", "ellipse"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["fingertip"]["limit_surface"], surface);
    const double own = j["predicted"]["onset_grip_force"];
    EXPECT_EQ(own, j["predicted"]["onset_grip_force_" + surface].get<double>());
    // The two surfaces give different onsets (the disc's integrated surface lies inside the
    // ellipse at this load: 0.2 % more grip force).
    EXPECT_GT(std::abs(j["predicted"]["onset_grip_force_ellipse"].get<double>() /
                       j["predicted"]["onset_grip_force_integrated"].get<double>() - 1.0), 1e-3);
  }
  const CliResult bad = pivot({"--limit-surface", "paraboloid"});
  EXPECT_EQ(bad.exit_code, 2);
  ASSERT_EQ(bad.error_lines().size(), 1u) << bad.err;
  EXPECT_NE(bad.err.find("--limit-surface"), std::string::npos) << bad.err;
}

// --object takes a URDF object file as well as a built-in name: urdf/box.urdf by its path (absolute,
// and relative to the current directory) gives the run that `--object box` gives, to the last digit,
// and the report names the file.
TEST(SimulateCli, AnObjectFileGivesTheSameRunAsItsBuiltInName) {
  const auto box = std::filesystem::path(SOFTFINGER_URDF_DIR) / "box.urdf";
  const std::string relative = std::filesystem::relative(box).string();
  ASSERT_FALSE(std::filesystem::path(relative).is_absolute());
  for (const char* scenario : {"release", "hold"}) {
    const auto simulate = [&](const std::string& object) {
      const CliResult r = run_softfinger({"simulate", "--scenario", scenario, "--fingertip", "hemicylinder",
                                          "--object", object, "--format", "json"});
      EXPECT_EQ(r.exit_code, 0) << r.err;
      return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
    };
    nlohmann::json by_name = simulate("box");
    ASSERT_FALSE(by_name.empty());
    EXPECT_EQ(by_name["object"]["name"], "box");
    by_name.erase("wall_s");
    for (const std::string& file : {box.string(), relative}) {
      nlohmann::json by_file = simulate(file);
      ASSERT_FALSE(by_file.empty());
      EXPECT_EQ(by_file["object"]["name"], file);
      EXPECT_EQ(by_file["object_urdf"], file);
      by_file.erase("wall_s");
      by_file["object"]["name"] = "box";
      by_file["object_urdf"] = by_name["object_urdf"];
      EXPECT_EQ(by_file, by_name) << scenario << " " << file;
    }
    // The grasped width is the box's 50 mm across the grip axis (its URDF), its one link the grasped one.
    EXPECT_NEAR(by_name["object"]["grasped_width"].get<double>(), 0.05, 1e-6);
    EXPECT_EQ(by_name["object"]["grasped_link"], "box");
    EXPECT_EQ(by_name["object"]["links"], 1);
  }
}

// An object file that is missing, or that is not an object (not well-formed URDF; a gripper),
// exits 2 with one line naming --object and the file.
TEST(SimulateCli, AnObjectFileThatIsMissingOrNotAnObjectIsNamed) {
  const std::string data = std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf/";
  for (const std::string& file : {std::string("missing_object.urdf"), data + "missing/box.urdf", data + "malformed.urdf",
                                  std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemisphere.urdf"}) {
    const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--object", file});
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
    ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find("--object: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

// A gripper whose fingers cannot close on the object (their travel limited to 1 mm) fails the
// grasp with one line naming the gripper's file and the object's.
TEST(SimulateCli, AGraspThatCannotCloseNamesTheFiles) {
  TemporaryDirectory dir;
  std::string urdf = read_whole_file(std::string(SOFTFINGER_URDF_DIR) + "/gripper_hemisphere.urdf");
  const std::string travel = "upper=\"0.058\"";
  int changed = 0;
  for (std::size_t at = urdf.find(travel); at != std::string::npos; at = urdf.find(travel, at), ++changed)
    urdf.replace(at, travel.size(), "upper=\"0.001\"");
  ASSERT_EQ(changed, 2);  // both fingers
  const auto path = dir.path() / "gripper_short_fingers.urdf";
  std::ofstream(path) << urdf;
  const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--urdf", path.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("gripper_short_fingers.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("box.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did not reach"), std::string::npos) << r.err;
}

// --trace never replaces what is not a regular file (it writes a temporary file and renames it
// over the target): a FIFO and a directory are refused before the simulation, and survive.
TEST(SimulateCli, TraceRefusesATargetThatIsNotARegularFile) {
  TemporaryDirectory dir;
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto folder = dir.path() / "folder";
  std::filesystem::create_directory(folder);
  for (const auto& target : {fifo, folder}) {
    const CliResult r = run_softfinger({"simulate", "--scenario", "hold", "--fingertip",
                                        "hemisphere", "--trace", target.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    ASSERT_EQ(r.error_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find("--trace"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(target.string()), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_TRUE(std::filesystem::is_directory(folder));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            2);  // no temporary file left beside them
}

}  // namespace
}  // namespace softfinger::test
