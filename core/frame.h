#pragma once
// The network's input for one RGB-D frame around a prior pose (made by data/frame_preparation,
// consumed by models/ and eval/). All geometry is in the prior's frame divided by `scale`, so the
// search cube is [-1, 1]^3.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/se3.h"
#include "core/tensor.h"

namespace sixpack::core {

struct PreparedFrame {
  Tensor<float> points;              // [M, 3] normalised
  Tensor<float> rgb;                 // [3, S, S] crop, ImageNet mean/std normalised
  std::vector<int64_t> pixel_index;  // [M] row-major index v * S + u of each point in the crop
  Tensor<float> anchors;             // [N, 3] = G^3 grid over [-1, 1]^3 (G = 1: the centre)
  double scale = 1.0;                // half side of the search cube, metres
  Pose prior;                        // pose of the cube (camera from cube)
  int observed_points = 0;           // depth points found in the cube before resampling

  // Camera-frame metres of a normalised point: prior.R * (scale * p) + prior.t.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p) const { return prior.apply(scale * p); }
  // All points in camera metres (e.g. the cloud the ICP baseline registers).
  std::vector<Eigen::Vector3d> camera_points() const {
    const auto m = points.matrix();
    std::vector<Eigen::Vector3d> out;
    out.reserve(static_cast<size_t>(m.rows()));
    for (int64_t i = 0; i < m.rows(); ++i)
      out.push_back(to_camera(m.row(i).transpose().cast<double>()));
    return out;
  }
  Eigen::Vector3d to_normalised(const Eigen::Vector3d& x) const {
    return prior.R.transpose() * (x - prior.t) / scale;
  }
};

// One training sample: two frames of one instance with known poses (frame 0 = t-1, frame 1 = t).
struct TrainingPair {
  PreparedFrame frames[2];
  Pose gt_pose[2];         // camera from object (NOCS canonical frame), each frame
  int category = 0;        // index into data::categories()
  bool symmetric = false;  // symmetry axis y (bottle, bowl, can)
  Eigen::Vector3d extents = Eigen::Vector3d::Ones();  // tight box size in the object frame, metres
  std::vector<Eigen::Vector3f> surface_samples;       // object frame, metres (silhouette loss)
};

}  // namespace sixpack::core
