#include <map>

#include "autograd/ops.h"
#include "losses/pair_loss.h"
#include "models/sixpack_net.h"
#include "tests/losses/gradcheck_testing.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::losses {
namespace {

using autograd::random_tensor;
using Vars = std::vector<Var<double>>;

// Keypoints of every anchor near the true ones (so every term is active but not degenerate).
core::Tensor<double> noisy_keypoints(const core::TrainingPair& pair, int f, int k, uint64_t seed) {
  const core::PreparedFrame& frame = pair.frames[f];
  const int64_t n = frame.anchors.size(0);
  core::Tensor<double> out = random_tensor({n, k, 3}, seed, -0.2, 0.2);
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = 0; j < k; ++j) {
      const Eigen::Vector3d p = frame.to_normalised(
          pair.gt_pose[f].apply(pair.surface_samples[static_cast<size_t>(j)].cast<double>()));
      for (int c = 0; c < 3; ++c) out.at({i, j, c}) += p[c];
    }
  }
  return out;
}

TEST(PairLossGradcheck, TotalOverPredictions) {
  for (bool symmetric : {false, true}) {
    const core::TrainingPair pair = testing::make_synthetic_pair({.symmetric = symmetric});
    const int64_t n = pair.frames[0].anchors.size(0);
    const auto f = [&](const Vars& v) {
      const std::array<FramePrediction<double>, 2> p = {
          FramePrediction<double>{autograd::softmax(v[0], 0), v[1]},
          FramePrediction<double>{autograd::softmax(v[2], 0), v[3]}};
      return pair_losses(p, pair).total;
    };
    EXPECT_GRADCHECK(f, {random_tensor({n}, 1), noisy_keypoints(pair, 0, 4, 2),
                         random_tensor({n}, 3), noisy_keypoints(pair, 1, 4, 4)});
  }
}

// The whole model and the total loss on a tiny network, over every parameter.
void check_whole_model(bool symmetric, bool recentred, bool colour = true) {
  const core::TrainingPair pair = testing::make_synthetic_pair({.symmetric = symmetric});
  models::NetConfig config;
  config.crop_size = 8;
  config.rgb_features = 4;
  config.num_keypoints = 4;
  config.width_divisor = 16;
  config.recentred_pooling = recentred;
  config.colour = colour;
  const models::SixPackNet<double> net(config, 5);
  const std::vector<std::string>& names = net.parameters().names();
  std::vector<core::Tensor<double>> inputs;
  inputs.reserve(names.size());
  for (const auto& name : names) inputs.push_back(net.parameters().get(name).value());
  const auto f = [&](const Vars& v) {
    std::map<std::string, Var<double>> params;
    for (size_t i = 0; i < names.size(); ++i) params[names[i]] = v[i];
    const models::ParameterLookup<double> lookup = [&](const std::string& n) {
      return params.at(n);
    };
    std::array<FramePrediction<double>, 2> p;
    for (int fr = 0; fr < 2; ++fr) {
      const auto out = net.forward(pair.frames[fr], lookup);
      p[fr] = {out.confidence, out.keypoints};
    }
    return pair_losses(p, pair).total;
  };
  EXPECT_GRADCHECK(f, inputs);
  // The check means something only if no layer is dead: every tensor gets a gradient above the
  // check's atol, so a wrong one would be told from a right one. The exceptions are exact: the
  // attention's output bias shifts every anchor's logit alike, which the softmax over anchors
  // ignores, and without colour col2's weight multiplies col1 = 0.
  std::vector<Var<double>> leaves;
  leaves.reserve(inputs.size());
  for (const auto& x : inputs) leaves.push_back(autograd::parameter(x));
  autograd::backward(f(leaves));
  for (size_t i = 0; i < names.size(); ++i) {
    const double largest = leaves[i].grad().array().abs().maxCoeff();
    if (names[i] == "attention.fc2.bias" || (!colour && names[i] == "fusion.col2.weight")) {
      EXPECT_LT(largest, 1e-12);
    } else {
      EXPECT_GT(largest, autograd::GradcheckOptions{}.atol) << names[i];
    }
  }
}

TEST(PairLossGradcheck, WholeModel) { check_whole_model(false, false); }
TEST(PairLossGradcheck, WholeModelSymmetric) { check_whole_model(true, false); }
TEST(PairLossGradcheck, WholeModelRecentred) { check_whole_model(false, true); }
TEST(PairLossGradcheck, WholeModelWithoutColour) { check_whole_model(false, false, false); }

}  // namespace
}  // namespace sixpack::losses
