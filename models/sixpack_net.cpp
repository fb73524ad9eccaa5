#include "models/sixpack_net.h"

#include "autograd/ops.h"
#include "core/errors.h"
#include "models/point_fusion.h"
#include "models/rgb_encoder.h"

namespace sixpack::models {

namespace {

constexpr int kHeadWidth = 90;

void check_frame(const core::PreparedFrame& frame) {
  const int64_t m = frame.points.dim() == 2 ? frame.points.size(0) : 0;
  core::check(frame.points.dim() == 2 && frame.points.size(1) == 3 && m > 0,
              "SixPackNet: points of shape {}, expected [M, 3] with M > 0",
              core::shape_string(frame.points.shape()));
  core::check(frame.anchors.dim() == 2 && frame.anchors.size(1) == 3 && frame.anchors.size(0) > 0,
              "SixPackNet: anchors of shape {}, expected [N, 3] with N > 0",
              core::shape_string(frame.anchors.shape()));
  core::check(static_cast<int64_t>(frame.pixel_index.size()) == m,
              "SixPackNet: {} pixel indices for {} points", frame.pixel_index.size(), m);
}

// The point features pooled into each anchor, psi: [N, C]. weights_ij = softmax_j(-||x_j - a_i||)
// are constants (the frame's geometry carries no gradient).
template <typename T>
Var<T> anchor_features(const ParameterLookup<T>& params, const NetConfig& config,
                       const core::Tensor<T>& points, const core::Tensor<T>& anchors,
                       const Var<T>& colour) {
  const int64_t m = points.size(0), n = anchors.size(0);
  if (!config.recentred_pooling) {
    const Var<T> p = autograd::constant(points);
    const Var<T> weights =
        autograd::softmax(autograd::neg(autograd::cdist(autograd::constant(anchors), p)), 1);
    return autograd::matmul(weights, point_fusion(params, config, p, colour));  // [N, M] x [M, C]
  }
  // Released-code variant: every anchor sees the cloud re-centred on itself, x_j - a_i.
  core::Tensor<T> rel({n * m, 3});
  std::vector<int64_t> repeat(static_cast<size_t>(n * m));
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = 0; j < m; ++j) {
      rel.matrix().row(i * m + j) = points.matrix().row(j) - anchors.matrix().row(i);
      repeat[static_cast<size_t>(i * m + j)] = j;
    }
  }
  const Var<T> r = autograd::constant(rel);
  const Var<T> weights =
      autograd::softmax(autograd::neg(autograd::reshape(autograd::norm(r, 1), {n, 1, m})), 2);
  const Var<T> phi = point_fusion(
      params, config, r, config.colour ? autograd::index_select(colour, 0, repeat) : colour);
  const Var<T> pooled = autograd::matmul(weights, autograd::reshape(phi, {n, m, -1}));
  return autograd::reshape(pooled, {n, -1});  // [N, 1, C] -> [N, C]
}

}  // namespace

template <typename T>
SixPackNet<T>::SixPackNet(const NetConfig& config, uint64_t seed) : config_(config) {
  core::check(config.num_keypoints > 0 && config.rgb_features > 0 && config.width_divisor > 0,
              "SixPackNet: num_keypoints, rgb_features and width_divisor must be positive");
  std::mt19937_64 rng(seed);
  if (config.colour) add_rgb_encoder(parameters_, config, rng);
  add_point_fusion(parameters_, config, rng);
  const int head_in = config.point_feature_size() + 3;
  add_linear(parameters_, "attention.fc1", head_in, config.width(kHeadWidth), rng);
  add_linear(parameters_, "attention.fc2", config.width(kHeadWidth), 1, rng);
  add_linear(parameters_, "keypoint.fc1", head_in, config.width(kHeadWidth), rng);
  add_linear(parameters_, "keypoint.fc2", config.width(kHeadWidth), 3 * config.num_keypoints, rng);
}

template <typename T>
typename SixPackNet<T>::Output SixPackNet<T>::forward(const core::PreparedFrame& frame) const {
  return forward(frame, [this](const std::string& name) { return parameters_.get(name); });
}

template <typename T>
typename SixPackNet<T>::Output SixPackNet<T>::forward(const core::PreparedFrame& frame,
                                                      const ParameterLookup<T>& params) const {
  check_frame(frame);
  const core::Tensor<T> anchors = frame.anchors.cast<T>();
  const int64_t n = anchors.size(0);
  // Without a colour path the crop is never read (and the colour Var stays undefined).
  const Var<T> colour =
      config_.colour ? rgb_point_features(params, config_, frame.rgb.cast<T>(), frame.pixel_index)
                     : Var<T>();
  const Var<T> psi = anchor_features(params, config_, frame.points.cast<T>(), anchors, colour);
  const Var<T> a = autograd::constant(anchors);
  const Var<T> head_in = autograd::concat<T>({psi, a}, 1);  // [N, C + 3]
  const auto head = [&](const std::string& name) {
    const Var<T> hidden =
        autograd::leaky_relu(apply_linear(params, name + ".fc1", head_in), T(0.01));
    return apply_linear(params, name + ".fc2", hidden);
  };
  Output out;
  out.confidence = autograd::softmax(autograd::reshape(head("attention"), {n}), 0);
  out.keypoints = autograd::add(autograd::reshape(head("keypoint"), {n, config_.num_keypoints, 3}),
                                autograd::reshape(a, {n, 1, 3}));
  return out;
}

template class SixPackNet<float>;
template class SixPackNet<double>;

template <typename T>
int64_t most_confident_anchor(const typename SixPackNet<T>::Output& output) {
  const core::Tensor<T>& confidence = output.confidence.value();
  core::check(confidence.numel() > 0, "most_confident_anchor: no anchors");
  Eigen::Index best = 0;
  confidence.array().maxCoeff(&best);
  return best;
}

template <typename T>
Eigen::Matrix<double, Eigen::Dynamic, 3> anchor_keypoints_camera(
    const typename SixPackNet<T>::Output& output, const core::PreparedFrame& frame,
    int64_t anchor) {
  const core::Tensor<T>& keypoints = output.keypoints.value();  // [N, K, 3]
  core::check(
      keypoints.dim() == 3 && keypoints.size(2) == 3 && anchor >= 0 && anchor < keypoints.size(0),
      "anchor_keypoints_camera: anchor {} of keypoints {}", anchor,
      core::shape_string(keypoints.shape()));
  const int64_t k = keypoints.size(1);
  Eigen::Matrix<double, Eigen::Dynamic, 3> out(k, 3);
  for (int64_t j = 0; j < k; ++j) {
    const T* p = keypoints.data() + (anchor * k + j) * 3;
    out.row(j) = frame.to_camera(Eigen::Vector3d(p[0], p[1], p[2])).transpose();
  }
  return out;
}

#define SIXPACK_INSTANTIATE_TRACKING(T)                                         \
  template int64_t most_confident_anchor<T>(const SixPackNet<T>::Output&);      \
  template Eigen::Matrix<double, Eigen::Dynamic, 3> anchor_keypoints_camera<T>( \
      const SixPackNet<T>::Output&, const core::PreparedFrame&, int64_t);
SIXPACK_INSTANTIATE_TRACKING(float)
SIXPACK_INSTANTIATE_TRACKING(double)
#undef SIXPACK_INSTANTIATE_TRACKING

}  // namespace sixpack::models
