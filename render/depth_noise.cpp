#include "render/depth_noise.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/errors.h"

namespace sixpack::render {

namespace {

bool on_depth_edge(const cv::Mat& depth, int v, int u, double threshold) {
  const float z = depth.at<float>(v, u);
  const int dv[] = {-1, 1, 0, 0}, du[] = {0, 0, -1, 1};
  for (int i = 0; i < 4; ++i) {
    const int nv = v + dv[i], nu = u + du[i];
    if (nv < 0 || nu < 0 || nv >= depth.rows || nu >= depth.cols) continue;
    if (std::abs(depth.at<float>(nv, nu) - z) > threshold) return true;
  }
  return false;
}

// Angle between the surface normal (cross product of central differences of back-projected
// points) and the view ray; 0 where a neighbour is missing (those are edges, handled there).
double view_angle(const cv::Mat& depth, const core::Intrinsics& k, int v, int u) {
  if (v < 1 || u < 1 || v + 1 >= depth.rows || u + 1 >= depth.cols) return 0;
  const auto point = [&](int pv, int pu) {
    return k.back_project(pu, pv, depth.at<float>(pv, pu));
  };
  for (const auto& [pv, pu] : {std::pair{v - 1, u}, {v + 1, u}, {v, u - 1}, {v, u + 1}}) {
    if (depth.at<float>(pv, pu) <= 0) return 0;
  }
  const Eigen::Vector3d normal =
      (point(v, u + 1) - point(v, u - 1)).cross(point(v + 1, u) - point(v - 1, u));
  const Eigen::Vector3d ray = point(v, u);
  return std::acos(std::min(1.0, std::abs(normal.dot(ray)) / (normal.norm() * ray.norm())));
}

void check_options(const DepthNoiseOptions& o) {
  core::check(o.axial_base >= 0 && o.axial_quadratic >= 0 && o.lateral_sigma_px >= 0 &&
                  o.baseline >= 0 && o.subpixel_steps > 0 && o.edge_threshold >= 0,
              "depth noise: sigmas, baseline and threshold must be >= 0, subpixel_steps > 0");
  for (double p : {o.edge_dropout, o.grazing_dropout}) {
    core::check(p >= 0 && p <= 1, "depth noise: dropout probability {} outside [0, 1]", p);
  }
}

}  // namespace

double axial_sigma(const DepthNoiseOptions& o, double z) {
  return o.axial_base + o.axial_quadratic * (z - o.axial_offset) * (z - o.axial_offset);
}

cv::Mat add_depth_noise(const cv::Mat& depth, const core::Intrinsics& k, const DepthNoiseOptions& o,
                        uint64_t seed, const cv::Rect& region) {
  core::check(depth.type() == CV_32FC1, "depth noise: expected a CV_32FC1 depth map");
  core::check(depth.cols == k.width && depth.rows == k.height,
              "depth noise: depth is {}x{} but the intrinsics are {}x{}", depth.cols, depth.rows,
              k.width, k.height);
  check_options(o);
  if (!o.enabled) return depth.clone();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double disparity_scale = o.subpixel_steps * k.fx * o.baseline;  // Z * disparity steps
  const cv::Rect image(0, 0, depth.cols, depth.rows);
  const cv::Rect area = region.empty() ? image : region & image;
  cv::Mat noisy(depth.size(), CV_32FC1, cv::Scalar(0));
  for (int v = area.y; v < area.y + area.height; ++v) {
    for (int u = area.x; u < area.x + area.width; ++u) {
      if (depth.at<float>(v, u) <= 0) continue;  // holes stay holes
      // The draws per pixel are fixed in number and order, so one seed gives one result.
      const int sv = std::clamp(v + static_cast<int>(std::lround(o.lateral_sigma_px * normal(rng))),
                                0, depth.rows - 1);
      const int su = std::clamp(u + static_cast<int>(std::lround(o.lateral_sigma_px * normal(rng))),
                                0, depth.cols - 1);
      const double edge_draw = uniform(rng), grazing_draw = uniform(rng), axial_draw = normal(rng);
      double z = depth.at<float>(sv, su);
      if (z <= 0) continue;
      if (edge_draw < o.edge_dropout && on_depth_edge(depth, sv, su, o.edge_threshold)) continue;
      if (grazing_draw < o.grazing_dropout && view_angle(depth, k, sv, su) > o.grazing_angle)
        continue;
      z += axial_sigma(o, z) * axial_draw;
      if (z <= 0) continue;
      if (o.baseline > 0) {
        const double steps = std::round(disparity_scale / z);
        if (steps < 1) continue;  // beyond the sensor's range
        z = disparity_scale / steps;
      }
      noisy.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return noisy;
}

}  // namespace sixpack::render
