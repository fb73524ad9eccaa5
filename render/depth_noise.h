#pragma once
// Structured-light / stereo depth-sensor noise on a rendered metric depth map. Deterministic for a
// given seed. Holes stay holes; dropped pixels become 0; the mask is not touched.
#include <cstdint>
#include <opencv2/core.hpp>

#include "core/camera.h"

namespace sixpack::render {

struct DepthNoiseOptions {
  bool enabled = true;
  // Axial noise sigma_z = axial_base + axial_quadratic * (z - axial_offset)^2 metres
  // (Nguyen et al. 2012, Kinect); both zero disables it.
  double axial_base = 0.0012;
  double axial_quadratic = 0.0019;
  double axial_offset = 0.4;
  // Each pixel reads the depth of a neighbour offset by round(N(0, sigma)) pixels per axis.
  double lateral_sigma_px = 0.5;
  // Disparity quantisation Z_q = s f b / round(s f b / Z), f = fx; baseline 0 disables it.
  double baseline = 0.075;
  double subpixel_steps = 8;
  // Pixels with a 4-neighbour whose depth differs by more than edge_threshold (holes count as a
  // jump) are dropped with probability edge_dropout.
  double edge_threshold = 0.02;
  double edge_dropout = 0.5;
  // Pixels whose surface normal (from depth gradients) is more than grazing_angle from the view
  // ray are dropped with probability grazing_dropout.
  double grazing_angle = 80.0 * 3.14159265358979323846 / 180.0;
  double grazing_dropout = 0.8;
};

double axial_sigma(const DepthNoiseOptions& options, double z);

// depth: CV_32FC1 metres, 0 = no depth. Returns a new map of the same size and type. Only pixels
// inside `region` get a reading, the rest become 0: a caller that uses one crop of the frame
// pays for the crop only. An empty region means the whole image.
cv::Mat add_depth_noise(const cv::Mat& depth, const core::Intrinsics& intrinsics,
                        const DepthNoiseOptions& options, uint64_t seed,
                        const cv::Rect& region = {});

}  // namespace sixpack::render
