#include "softfinger/sim/resources.hpp"

#include <cstdlib>
#include <system_error>

namespace softfinger::sim {
namespace {

// <prefix>/share/softfinger/urdf next to the running program's <prefix>/bin: the install the
// program came from, wherever that install was copied to. Empty if the program cannot be found
// (no /proc) or has no such folder beside it (a build tree, or a program of another project).
std::filesystem::path beside_the_program() {
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  const std::filesystem::path data = program.parent_path().parent_path() / "share" / "softfinger" / "urdf";
  return std::filesystem::is_directory(data, error) ? data : std::filesystem::path{};
}

}  // namespace

std::filesystem::path urdf_directory() {
  if (const char* dir = std::getenv("SOFTFINGER_URDF_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  if (std::filesystem::path installed = beside_the_program(); !installed.empty()) return installed;
  // A build tree uses its own sources (edits to urdf/ take effect without installing).
  const std::filesystem::path source = SOFTFINGER_SOURCE_URDF_DIR;
  std::error_code error;
  if (std::filesystem::is_directory(source, error)) return source;
  return SOFTFINGER_INSTALLED_URDF_DIR;
}

}  // namespace softfinger::sim
