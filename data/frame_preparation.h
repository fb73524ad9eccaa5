#pragma once
// Turns one RGB-D frame and a prior pose into the network's input (core::PreparedFrame), shared by
// training (data/training_pairs) and tracking (eval/). Only the crop around the search cube is
// touched, so this costs well under a millisecond at 640x480.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <random>

#include "core/camera.h"
#include "core/frame.h"
#include "core/se3.h"

namespace sixpack::data {

struct FrameSettings {
  int num_points = 500;      // M points sampled inside the cube
  int min_points = 50;       // fewer observed points: "no object here"
  int anchor_grid = 5;       // G: anchors form a G^3 grid over [-1, 1]^3 (1: the centre only)
  int crop_size = 64;        // S: the RGB crop is resized to S x S
  double cube_factor = 1.3;  // cube side = cube_factor * the box's longest side
  // The cube's axes: the prior's (the paper), or the camera's, so that only its centre follows
  // the prior and the keypoints cannot turn with an estimate that is off.
  bool cube_turns_with_prior = true;
  double point_noise = 0.0;  // Gaussian noise on the points, metres (std), for training
  // Systematic instead of simple random sampling of the M pixels: every (n/M)-th observed pixel
  // in raster order from a random start. Each pixel is as likely to be chosen as under random
  // sampling, but the points spread evenly over the object, so what the network pools over
  // varies less from one sample (or frame) to the next.
  bool stratified = false;
};

// ImageNet statistics applied to the [0, 1] RGB crop.
inline constexpr float kImageMean[3] = {0.485f, 0.456f, 0.406f};
inline constexpr float kImageStd[3] = {0.229f, 0.224f, 0.225f};

// Half side of the search cube for a box of `extents` (metres).
double search_scale(const Eigen::Vector3d& extents, const FrameSettings& settings);

// The G^3 anchor grid [G^3, 3]; anchor (ix, iy, iz) is row (ix * G + iy) * G + iz.
core::Tensor<float> anchor_grid(int grid);

// CV_8UC3 RGB [S, S] -> [3, S, S] float, ImageNet mean/std normalised.
core::Tensor<float> normalise_crop(const cv::Mat& crop);
// The inverse for crops made by normalise_crop: exact, since they came from 8-bit values.
cv::Mat denormalise_crop(const core::Tensor<float>& rgb);

// Where the search cube sits for this prior: centred on it, with the prior's axes or the camera's
// (settings.cube_turns_with_prior).
core::Pose cube_pose(const core::Pose& prior, const FrameSettings& settings);

// The image rectangle prepare_frame reads for this prior: the projected search cube clamped to
// the image; empty when the cube is out of view.
cv::Rect search_crop(const core::Intrinsics& intrinsics, const core::Pose& prior,
                     const Eigen::Vector3d& extents, const FrameSettings& settings);

// rgb: CV_8UC3 RGB, depth: CV_32FC1 metres (0 = missing), both of the intrinsics' size.
// prior: camera from object guess; the search cube sits at cube_pose(prior, settings).
// Returns std::nullopt when fewer than settings.min_points depth points fall inside the cube
// (or the cube is not in view). Throws core::Error on images of the wrong type or size.
std::optional<core::PreparedFrame> prepare_frame(const cv::Mat& rgb, const cv::Mat& depth,
                                                 const core::Intrinsics& intrinsics,
                                                 const core::Pose& prior,
                                                 const Eigen::Vector3d& extents,
                                                 const FrameSettings& settings,
                                                 std::mt19937_64& rng);

}  // namespace sixpack::data
