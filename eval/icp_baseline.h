#pragma once
// The paper's ICP baseline: frame-to-frame point-to-plane ICP (Open3D), started from the previous
// pose. Open3D stays inside icp_baseline.cpp: its headers are slow to compile.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/se3.h"

namespace sixpack::eval {

struct IcpConfig {
  double max_correspondence = 0.015;  // metres
  int max_iterations = 50;
  double voxel = 0.004;         // downsampling voxel side, metres (0 = none)
  double normal_radius = 0.01;  // target normals: hybrid KD-tree search radius, metres
  int normal_max_nn = 30;       // ... and maximum neighbours
  int min_points = 10;          // fewer points (after downsampling) or correspondences: no update
};

// Rigid motion dT (camera frame) with current ≈ dT * previous, by point-to-plane ICP from the
// identity. Clouds are camera-frame metres; non-finite points are ignored. Empty when either
// cloud or the final correspondence set has fewer than config.min_points points.
std::optional<core::Pose> estimate_motion(const std::vector<Eigen::Vector3d>& previous,
                                          const std::vector<Eigen::Vector3d>& current,
                                          const IcpConfig& config);

// The depth map (CV_32F metres) with every pixel outside `instance_id`'s mask (CV_8U ids) set to
// 0, no depth: ICP on the object's own points, without the static scene around it.
cv::Mat instance_depth(const cv::Mat& depth, const cv::Mat& mask, int instance_id);

class IcpTracker {
 public:
  explicit IcpTracker(IcpConfig config = {}) : config_(config) {}

  // Starts a track: the object cloud of the first frame and its pose (camera from object).
  void init(const std::vector<Eigen::Vector3d>& cloud, const core::Pose& pose);
  // pose_t = dT * pose_{t-1}. With too few points, or no match, the pose is kept and the last
  // usable cloud stays the reference; never throws for that.
  core::Pose track(const std::vector<Eigen::Vector3d>& cloud);
  const core::Pose& pose() const { return pose_; }

 private:
  IcpConfig config_;
  core::Pose pose_;
  std::vector<Eigen::Vector3d> reference_;  // usable (finite, downsampled) points
};

}  // namespace sixpack::eval
