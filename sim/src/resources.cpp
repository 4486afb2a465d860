#include "softfinger/sim/resources.hpp"

#include <cstdlib>

namespace softfinger::sim {

std::filesystem::path urdf_directory() {
  if (const char* dir = std::getenv("SOFTFINGER_URDF_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  const std::filesystem::path installed = SOFTFINGER_INSTALLED_URDF_DIR;
  const std::filesystem::path source = SOFTFINGER_SOURCE_URDF_DIR;
  // A build tree prefers its own sources (edits to urdf/ take effect without installing).
  if (std::filesystem::is_directory(source)) return source;
  return installed;
}

}  // namespace softfinger::sim
