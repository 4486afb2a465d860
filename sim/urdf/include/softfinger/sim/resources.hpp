#pragma once
// Where the command and the benchmarks find the project's data files.
#include <filesystem>

namespace softfinger::sim {

// The directory holding the gripper and object URDFs: $SOFTFINGER_URDF_DIR if set; else the
// installed copy beside the running program (<prefix>/share/softfinger/urdf for
// <prefix>/bin/softfinger, wherever the install was moved to); else urdf/ of the source tree this
// library was built from; else the install prefix it was configured with. A program of another
// project that links softfinger::sim from an install finds the folder through the package's
// CMake variable softfinger_URDF_DIR or the environment.
std::filesystem::path urdf_directory();

}  // namespace softfinger::sim
