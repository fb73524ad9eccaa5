#include "eval/icp_baseline.h"

#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <algorithm>

#include "core/errors.h"

namespace sixpack::eval {
namespace {

namespace o3d = open3d;
namespace reg = open3d::pipelines::registration;

// Finite points, voxel-downsampled.
std::vector<Eigen::Vector3d> usable_points(const std::vector<Eigen::Vector3d>& points,
                                           double voxel) {
  o3d::geometry::PointCloud cloud;
  for (const auto& p : points) {
    if (p.allFinite()) cloud.points_.push_back(p);
  }
  if (voxel <= 0.0 || cloud.IsEmpty()) return cloud.points_;
  return cloud.VoxelDownSample(voxel)->points_;
}

size_t min_points(const IcpConfig& config) {
  return static_cast<size_t>(std::max(config.min_points, 3));
}

// ICP on usable points: source = previous frame, target = current frame, so the result maps the
// previous cloud onto the current one.
std::optional<core::Pose> register_usable(const std::vector<Eigen::Vector3d>& previous,
                                          const std::vector<Eigen::Vector3d>& current,
                                          const IcpConfig& config) {
  if (previous.size() < min_points(config) || current.size() < min_points(config)) {
    return std::nullopt;
  }
  // Open3D reduces its ICP sums over OpenMP threads in whatever order they finish; one thread
  // keeps the baseline bit-reproducible (the eval parallelises over tracks instead).
  omp_set_num_threads(1);
  const o3d::geometry::PointCloud source(previous);
  o3d::geometry::PointCloud target(current);
  // Point-to-plane needs normals on the target only; their sign does not matter.
  target.EstimateNormals(
      o3d::geometry::KDTreeSearchParamHybrid(config.normal_radius, config.normal_max_nn));
  const reg::RegistrationResult result =
      reg::RegistrationICP(source, target, config.max_correspondence, Eigen::Matrix4d::Identity(),
                           reg::TransformationEstimationPointToPlane(),
                           reg::ICPConvergenceCriteria(1e-6, 1e-6, config.max_iterations));
  if (result.correspondence_set_.size() < min_points(config)) return std::nullopt;
  const Eigen::Matrix4d motion = result.transformation_;
  return core::Pose::from_matrix(motion);
}

}  // namespace

cv::Mat instance_depth(const cv::Mat& depth, const cv::Mat& mask, int instance_id) {
  core::check(depth.type() == CV_32FC1 && mask.type() == CV_8UC1 && depth.size() == mask.size(),
              "instance_depth: depth and mask must be CV_32F and CV_8U maps of one size");
  cv::Mat out = depth.clone();
  out.setTo(0, mask != instance_id);
  return out;
}

std::optional<core::Pose> estimate_motion(const std::vector<Eigen::Vector3d>& previous,
                                          const std::vector<Eigen::Vector3d>& current,
                                          const IcpConfig& config) {
  return register_usable(usable_points(previous, config.voxel),
                         usable_points(current, config.voxel), config);
}

void IcpTracker::init(const std::vector<Eigen::Vector3d>& cloud, const core::Pose& pose) {
  pose_ = pose;
  reference_ = usable_points(cloud, config_.voxel);
}

core::Pose IcpTracker::track(const std::vector<Eigen::Vector3d>& cloud) {
  std::vector<Eigen::Vector3d> current = usable_points(cloud, config_.voxel);
  if (reference_.size() < min_points(config_)) {
    reference_ = std::move(current);  // nothing to register against yet: start from this cloud
  } else if (const auto motion = register_usable(reference_, current, config_)) {
    pose_ = *motion * pose_;
    reference_ = std::move(current);
  }
  return pose_;
}

}  // namespace sixpack::eval
