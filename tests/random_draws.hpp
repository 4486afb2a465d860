#pragma once
// Random vectors for the randomised tests, drawn component by component in a fixed order. Written
// as Eigen::Vector3d(d(rng), d(rng), d(rng)) the three draws are function arguments, whose order
// of evaluation C++ leaves unspecified (g++ evaluates them right to left, clang left to right): the
// same seed then gives each compiler its own samples, and a bound fitted to one compiler's samples
// says nothing about the other's.
#include <Eigen/Core>

namespace softfinger::testing {

// (x, y, z), each drawn from `distribution` in that order.
template <class Distribution, class Engine>
Eigen::Vector3d draw_vector3(Distribution& distribution, Engine& engine) {
  Eigen::Vector3d v;
  v.x() = distribution(engine);
  v.y() = distribution(engine);
  v.z() = distribution(engine);
  return v;
}

}  // namespace softfinger::testing
