// `softfinger simulate`: the JSON contract, the trace file, and bad input (exit code 2, one line
// on stderr naming the argument, no trace file left behind).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"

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
  // A soft grasp at 5 N: no patch is ever outside the model (a << R/2, shallow points).
  EXPECT_FALSE(j.at("outside_model").get<bool>());
  EXPECT_EQ(j.at("steps_outside_model").get<long>(), 0);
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
  EXPECT_EQ(last.substr(last.size() - 7), ",flat,0") << last;
  // Only the trace itself is in the directory (the temporary file was renamed).
  long files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1);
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
