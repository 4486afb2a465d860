// `softfinger pinch`: JSON contents, determinism, and the bad-input contract (exit 2, one line).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

namespace {

struct CommandRun {
  int code;
  std::string out, err;
};

CommandRun run(const std::string& args) {
  // One file per process: ctest runs this file's tests in parallel processes (and other builds may
  // run them at the same time), which must not share it.
  const std::string err_file = testing::TempDir() + "pinch_command_err_" + std::to_string(getpid()) + ".txt";
  const std::string command = std::string(SOFTFINGER_EXE) + " pinch " + args + " 2>" + err_file;
  CommandRun r{};
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(err_file.c_str(), "r")) {
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f)) r.err.append(buffer.data(), n);
    std::fclose(f);
  }
  std::remove(err_file.c_str());
  return r;
}

TEST(PinchCommand, JsonReportsTheIssuesFields) {
  const CommandRun r = run("--fingertip hemisphere --grip-force 2 --load-angle 30 --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"fingertip", "grip_force", "a", "beta", "lambda", "force_capacity", "torque_capacity",
                          "load_angle_deg", "slip_load_fraction", "creep", "normality_angle_deg", "friction",
                          "steps", "dt"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"shape", "radius", "length", "mu", "k", "c", "gamma"})
    EXPECT_TRUE(j["fingertip"].contains(key)) << key;
  EXPECT_EQ(j["fingertip"]["shape"], "hemisphere");
  EXPECT_EQ(j["friction"], "soft");
  EXPECT_EQ(j["creep"]["load_fraction"], 0.9);
  EXPECT_EQ(j["creep"]["duration_s"], 1.0);
  EXPECT_NEAR(j["slip_load_fraction"].get<double>(), 1.0, 0.01);
  EXPECT_EQ(j["force_capacity"], 2 * 0.8 * 2.0);
}

// The integrated limit surface: chosen, reported, and its own prediction next to the measured
// onset (the ellipse predicts 1 in every direction).
TEST(PinchCommand, IntegratedSurfaceIsAnOptionWithItsOwnPrediction) {
  const CommandRun r = run("--fingertip hemicylinder --limit-surface integrated --load-azimuth 0 --load-angle 60 --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fingertip"]["limit_surface"], "integrated");
  EXPECT_EQ(j["load_azimuth_deg"], 0.0);
  const double predicted = j["predicted_load_fraction"].get<double>();
  EXPECT_LT(predicted, 0.99);  // across the axis with torsion the integrated surface is inside the ellipse
  EXPECT_NEAR(j["slip_load_fraction"].get<double>() / predicted, 1.0, 0.005);
  const CommandRun ellipse = run("--fingertip hemicylinder --load-azimuth 0 --load-angle 60 --format json");
  ASSERT_EQ(ellipse.code, 0) << ellipse.err;
  const nlohmann::json e = nlohmann::json::parse(ellipse.out);
  EXPECT_EQ(e["fingertip"]["limit_surface"], "ellipse");
  EXPECT_EQ(e["predicted_load_fraction"], 1.0);
}

// A curved object: the patch from both curvatures, named in the report, and the onset at it.
TEST(PinchCommand, CylinderCrossingAHemicylinderIsAnEllipse) {
  const CommandRun r =
      run("--fingertip hemicylinder --object cylinder --object-radius 0.02 --object-axis 90 --load-angle 90 --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["object"], "cylinder");
  EXPECT_EQ(j["object_radius"], 0.02);
  EXPECT_EQ(j["object_axis_deg"], 90.0);
  EXPECT_EQ(j["patch_shape"], "ellipse");
  EXPECT_LT(j["b"].get<double>(), j["a"].get<double>());
  EXPECT_NEAR(j["slip_load_fraction"].get<double>(), 1.0, 0.005);
  const CommandRun box = run("--fingertip hemicylinder --format json");
  ASSERT_EQ(box.code, 0) << box.err;
  EXPECT_EQ(nlohmann::json::parse(box.out)["patch_shape"], "rectangle");
}

TEST(PinchCommand, SameInputsGiveIdenticalJson) {
  const std::string args = "--fingertip hemicylinder --load-angle 60 --format json";
  const CommandRun a = run(args), b = run(args);
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  const CommandRun native_a = run(args + " --friction native"), native_b = run(args + " --friction native");
  EXPECT_EQ(native_a.out, native_b.out);
  EXPECT_EQ(nlohmann::json::parse(native_a.out)["friction"], "native");
}

TEST(PinchCommand, BadInputExitsWithCodeTwoAndOneLine) {
  for (const std::string& args : {std::string("--fingertip cube"), std::string("--fingertip hemisphere --mu -1"),
                                   std::string("--fingertip hemisphere --k 0"),
                                   std::string("--fingertip hemisphere --grip-force 0"),
                                   std::string("--fingertip hemisphere --mass -1"),
                                   std::string("--fingertip hemisphere --load-angle 91"),
                                   std::string("--fingertip hemisphere --friction sticky"),
                                   std::string("--fingertip hemisphere --limit-surface polygon"),
                                   std::string("--fingertip hemisphere --load-azimuth nan"),
                                   std::string("--fingertip hemisphere --grip-force 1e9"),
                                   std::string("--fingertip hemisphere --object cone"),
                                   std::string("--fingertip hemisphere --object sphere --object-radius 0"),
                                   std::string("--fingertip hemisphere --object-radius 0.02"),
                                   std::string("--fingertip hemisphere --object sphere --object-axis 10"),
                                   std::string("--fingertip hemicylinder --object cylinder --object-axis inf")}) {
    const CommandRun r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line for " << args << ": " << r.err;
  }
}

}  // namespace
