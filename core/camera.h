#pragma once
// Pinhole intrinsics, OpenCV convention: x right, y down, z forward; pixel centres at integers.
#include <Eigen/Core>
#include <string>

namespace sixpack::core {

struct Intrinsics {
  // Default: the NOCS REAL275 camera.
  double fx = 591.0125, fy = 590.16775, cx = 322.525, cy = 244.11084;
  int width = 640, height = 480;

  bool operator==(const Intrinsics&) const = default;

  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  Eigen::Vector3d back_project(double u, double v, double depth) const {
    return {(u - cx) * depth / fx, (v - cy) * depth / fy, depth};
  }
};

// The same camera resampled to width x height (pixel centres kept consistent).
Intrinsics scaled_intrinsics(const Intrinsics& k, int width, int height);

// Reads "fx fy cx cy width height" (whitespace separated, '#' comments) from a file.
Intrinsics load_intrinsics(const std::string& path);
void save_intrinsics(const Intrinsics& k, const std::string& path);

}  // namespace sixpack::core
