// Every URDF in urdf/ (and the good test models) passes urdfdom's own checker, check_urdf
// (Debian package liburdfdom-tools): the softfinger:* extension elements must not break other
// URDF tools. A malformed file must fail it, which shows that the check can fail.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

const std::string kUrdfDir = SOFTFINGER_URDF_DIR;
const std::string kDataDir = std::string(SOFTFINGER_TEST_DATA_DIR) + "/urdf";

// Exit status of `check_urdf <path>`, its output discarded (it prints the tree).
int check_urdf(const std::string& path) {
  const std::string command = "check_urdf '" + path + "' > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> urdf_files(const std::string& directory) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    if (entry.path().extension() == ".urdf") files.push_back(entry.path().string());
  return files;
}

TEST(CheckUrdf, IsInstalled) {
  ASSERT_EQ(std::system("command -v check_urdf > /dev/null 2>&1"), 0)
      << "check_urdf not found: install liburdfdom-tools (scripts/install-deps.sh)";
}

TEST(CheckUrdf, PassesOnEveryFileInUrdfDir) {
  const std::vector<std::string> files = urdf_files(kUrdfDir);
  EXPECT_GE(files.size(), 5u);  // two grippers, box, cylinder, bar
  for (const auto& file : files) EXPECT_EQ(check_urdf(file), 0) << file;
}

TEST(CheckUrdf, PassesOnTheGoodTestModels) {
  for (const char* file : {"pendulum.urdf", "fingertip_fit.urdf"})
    EXPECT_EQ(check_urdf(kDataDir + "/" + file), 0) << file;
}

TEST(CheckUrdf, FailsOnAMalformedFile) { EXPECT_NE(check_urdf(kDataDir + "/malformed.urdf"), 0); }

}  // namespace
