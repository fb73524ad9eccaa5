#pragma once
// The checks of every float read from outside (weights, poses, intrinsics, extents): finite, and
// within what a camera can see; an Error naming what was read, and the element.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "core/errors.h"
#include "core/limits.h"

namespace sixpack::core {

// An Error "WHAT: expected a finite number, got nan" unless `value` is finite.
inline void check_finite(double value, const std::string& what) {
  check(std::isfinite(value), "{}: expected a finite number, got {}", what, value);
}

// The same for each element: "WHAT: element I: expected a finite number, got inf".
template <typename T>
void check_all_finite(std::span<const T> values, const std::string& what) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      fail("{}: element {}: expected a finite number, got {}", what, i, values[i]);
  }
}

// An Error "WHAT: (x, y, z) m is beyond the 65.535 m a depth image can see" unless every
// coordinate is within limits::kSceneMetres of 0: a translation or a box no camera could show.
inline void check_in_scene(const Eigen::Vector3d& v, const std::string& what) {
  check(v.cwiseAbs().maxCoeff() <= limits::kSceneMetres,
        "{}: ({}, {}, {}) m is beyond the {} m a depth image can see", what, v.x(), v.y(), v.z(),
        limits::kSceneMetres);
}

}  // namespace sixpack::core
