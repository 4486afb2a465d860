// Prints the Hertz hemisphere's characteristic pitch through the installed package.
#include <cstdio>

#include "softfinger/models/limit_surface.hpp"

int main() {
  std::printf("%.6f\n", softfinger::models::disc_pitch(2.0));
  return 0;
}
