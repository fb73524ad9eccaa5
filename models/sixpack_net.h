#pragma once
// The 6-PACK network: per-point colour+geometry features (rgb_encoder, point_fusion), pooled
// into every anchor with weights softmax_j(-||x_j - a_i||); from [psi_i ; a_i] an attention head
// gives a confidence per anchor (softmax over anchors) and a keypoint head K offsets from a_i.
// Without NetConfig::colour the features are the points' alone (no RGB encoder, col1 = 0).
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "autograd/parameters.h"
#include "core/frame.h"
#include "models/layers.h"
#include "models/net_config.h"

namespace sixpack::models {

template <typename T>
class SixPackNet {
 public:
  struct Output {
    Var<T> confidence;  // [N], softmax over anchors
    Var<T> keypoints;   // [N, K, 3], normalised coordinates of the frame
  };

  // Registers every parameter (names like "rgb.conv1.weight") initialised from `seed`.
  SixPackNet(const NetConfig& config, uint64_t seed);

  Output forward(const core::PreparedFrame& frame) const;
  // The network as a function of its parameters: `params` maps each name of parameters() to a
  // Var, e.g. stand-ins for some of them in a gradient check.
  Output forward(const core::PreparedFrame& frame, const ParameterLookup<T>& params) const;

  autograd::ParameterStore<T>& parameters() { return parameters_; }
  const autograd::ParameterStore<T>& parameters() const { return parameters_; }
  const NetConfig& config() const { return config_; }

 private:
  NetConfig config_;
  autograd::ParameterStore<T> parameters_;
};

// Tracking: the anchor of highest confidence, and the keypoints of one anchor in camera metres
// ([K, 3]) of an output for `frame`.
template <typename T>
int64_t most_confident_anchor(const typename SixPackNet<T>::Output& output);
template <typename T>
Eigen::Matrix<double, Eigen::Dynamic, 3> anchor_keypoints_camera(
    const typename SixPackNet<T>::Output& output, const core::PreparedFrame& frame, int64_t anchor);

extern template class SixPackNet<float>;
extern template class SixPackNet<double>;

}  // namespace sixpack::models
