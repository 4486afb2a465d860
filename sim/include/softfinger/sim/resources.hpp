#pragma once
// Where the command and the benchmarks find the project's data files.
#include <filesystem>

namespace softfinger::sim {

// The directory holding the gripper and object URDFs: $SOFTFINGER_URDF_DIR if set, else the
// installed copy (<prefix>/share/softfinger/urdf) when this library runs from an install, else
// urdf/ of the source tree it was built from.
std::filesystem::path urdf_directory();

}  // namespace softfinger::sim
