#include "models/sixpack_net.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "autograd/gradcheck.h"
#include "autograd/ops.h"
#include "autograd/product_threads.h"
#include "core/errors.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::models {
namespace {

NetConfig small_config() {
  NetConfig config;
  config.crop_size = 8;
  config.rgb_features = 8;
  config.num_keypoints = 4;
  config.width_divisor = 8;
  return config;
}

core::PreparedFrame small_frame() { return testing::make_synthetic_pair().frames[0]; }

double max_difference(const core::Tensor<double>& a, const core::Tensor<double>& b) {
  return (a.array() - b.array()).abs().maxCoeff();
}

TEST(SixPackNet, RegistersNamedParametersWithPytorchInit) {
  const SixPackNet<float> net(NetConfig{}, 1);
  const auto& p = net.parameters();
  EXPECT_EQ(p.count(), 34u);  // 17 layers
  EXPECT_EQ(p.get("rgb.conv1.weight").shape(), (core::Shape{32, 3, 3, 3}));
  EXPECT_EQ(p.get("rgb.project.weight").shape(), (core::Shape{32, 128, 1, 1}));
  EXPECT_EQ(p.get("fusion.all1.weight").shape(), (core::Shape{320, 640}));
  EXPECT_EQ(p.get("fusion.all2.bias").shape(), (core::Shape{160}));
  EXPECT_EQ(p.get("attention.fc1.weight").shape(), (core::Shape{90, 163}));
  EXPECT_EQ(p.get("keypoint.fc2.weight").shape(), (core::Shape{24, 90}));
  for (const auto& name : p.names()) {
    const bool bias = name.ends_with(".bias");
    const auto& w = p.get(bias ? name.substr(0, name.size() - 5) + ".weight" : name).value();
    const int64_t fan_in = w.numel() / w.size(0);  // rows are output channels
    const double bound = 1 / std::sqrt(static_cast<double>(fan_in));
    const auto values = p.get(name).value().array();
    EXPECT_LE(values.abs().maxCoeff(), bound) << name;
    EXPECT_GT(values.abs().maxCoeff(), 0.5 * bound) << name;  // spread over the range
  }
}

TEST(SixPackNet, SameSeedSameNetwork) {
  const SixPackNet<float> a(small_config(), 3), b(small_config(), 3), c(small_config(), 4);
  const auto& w = [](const SixPackNet<float>& n) {
    return n.parameters().get("fusion.mix.weight").value().values();
  };
  EXPECT_EQ(w(a), w(b));
  EXPECT_NE(w(a), w(c));
}

TEST(SixPackNet, OutputShapesAndConfidenceIsADistribution) {
  const core::PreparedFrame frame = small_frame();
  for (bool recentred : {false, true}) {
    NetConfig config = small_config();
    config.recentred_pooling = recentred;
    const SixPackNet<double> net(config, 2);
    const auto out = net.forward(frame);
    EXPECT_EQ(out.confidence.shape(), (core::Shape{8}));
    EXPECT_EQ(out.keypoints.shape(), (core::Shape{8, 4, 3}));
    EXPECT_NEAR(out.confidence.value().array().sum(), 1.0, 1e-12);
    EXPECT_GT(out.confidence.value().array().minCoeff(), 0.0);
    autograd::clear_tape<double>();
  }
}

TEST(SixPackNet, KeypointsAreOffsetsFromTheAnchors) {
  SixPackNet<double> net(small_config(), 2);
  autograd::Var<double> weight = net.parameters().get("keypoint.fc2.weight");
  autograd::Var<double> bias_var = net.parameters().get("keypoint.fc2.bias");
  weight.mutable_value().fill(0);
  core::Tensor<double>& bias = bias_var.mutable_value();
  for (int64_t i = 0; i < bias.numel(); ++i) bias[i] = 0.1 * static_cast<double>(i);
  const core::PreparedFrame frame = small_frame();
  autograd::NoGradGuard guard;
  const core::Tensor<double> k = net.forward(frame).keypoints.value();
  for (int64_t a = 0; a < 8; ++a) {
    for (int64_t j = 0; j < 4; ++j) {
      for (int64_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(k.at({a, j, c}), frame.anchors.at({a, c}) + bias[3 * j + c], 1e-12);
      }
    }
  }
}

TEST(SixPackNet, PoolingIgnoresThePointOrder) {
  const core::PreparedFrame frame = small_frame();
  core::PreparedFrame shuffled = frame;
  const int64_t m = frame.points.size(0);
  for (int64_t j = 0; j < m; ++j) {  // reverse the points with their pixels
    shuffled.points.matrix().row(j) = frame.points.matrix().row(m - 1 - j);
    shuffled.pixel_index[static_cast<size_t>(j)] =
        frame.pixel_index[static_cast<size_t>(m - 1 - j)];
  }
  autograd::NoGradGuard guard;
  for (bool recentred : {false, true}) {
    NetConfig config = small_config();
    config.recentred_pooling = recentred;
    const SixPackNet<double> net(config, 6);
    const auto a = net.forward(frame), b = net.forward(shuffled);
    EXPECT_LT(max_difference(a.keypoints.value(), b.keypoints.value()), 1e-12);
    EXPECT_LT(max_difference(a.confidence.value(), b.confidence.value()), 1e-12);
  }
}

TEST(SixPackNet, RecentredVariantSharesParametersButDiffers) {
  NetConfig config = small_config();
  const SixPackNet<double> plain(config, 6);
  config.recentred_pooling = true;
  const SixPackNet<double> recentred(config, 6);
  EXPECT_EQ(plain.parameters().names(), recentred.parameters().names());
  autograd::NoGradGuard guard;
  const core::PreparedFrame frame = small_frame();
  EXPECT_GT(max_difference(plain.forward(frame).keypoints.value(),
                           recentred.forward(frame).keypoints.value()),
            1e-6);
}

// A colour layer whose units are all negative for every input (a large negative bias) is dead
// under ReLU: the output ignores the image and the RGB encoder gets no gradient. With a negative
// slope both come back.
TEST(SixPackNet, ColourSlopeKeepsADeadColourLayerAlive) {
  const core::PreparedFrame frame = small_frame();
  core::PreparedFrame flat = frame;  // the same points under a uniform image
  flat.rgb.fill(0);
  for (double slope : {0.0, 0.01}) {
    NetConfig config = small_config();
    config.colour_slope = slope;
    SixPackNet<double> net(config, 5);
    autograd::Var<double> bias = net.parameters().get("fusion.col1.bias");
    bias.mutable_value().fill(-1e3);
    {
      autograd::NoGradGuard guard;
      const double change =
          max_difference(net.forward(frame).keypoints.value(), net.forward(flat).keypoints.value());
      if (slope == 0) {
        EXPECT_EQ(change, 0.0);
      } else {
        EXPECT_GT(change, 1e-9);
      }
    }
    net.parameters().zero_grad();
    autograd::backward(autograd::sum(net.forward(frame).keypoints));
    const double encoder_grad =
        net.parameters().get("rgb.project.weight").grad().array().abs().maxCoeff();
    if (slope == 0) {
      EXPECT_EQ(encoder_grad, 0.0);
    } else {
      EXPECT_GT(encoder_grad, 1e-9);
    }
  }
}

// Without the colour path the network has no RGB encoder and no col1 and never reads the crop; with
// the other parameters of a full network whose col1 is dead (every unit negative for every
// input), it gives that network's output to the last bit.
TEST(SixPackNet, ColourFreeNetworkIsTheFullOneWithADeadColourLayer) {
  for (bool recentred : {false, true}) {
    NetConfig config = small_config();
    config.recentred_pooling = recentred;
    SixPackNet<double> full(config, 5);
    autograd::Var<double> bias = full.parameters().get("fusion.col1.bias");
    bias.mutable_value().fill(-1e3);
    config.colour = false;
    SixPackNet<double> cut(config, 5);
    std::vector<std::string> kept;
    for (const std::string& name : full.parameters().names()) {
      if (name.rfind("rgb.", 0) != 0 && name.rfind("fusion.col1.", 0) != 0) kept.push_back(name);
    }
    EXPECT_EQ(cut.parameters().names(), kept);
    cut.parameters().assign(full.parameters().values(), "full");

    autograd::NoGradGuard guard;
    const core::PreparedFrame frame = small_frame();
    core::PreparedFrame no_image = frame;
    no_image.rgb = core::Tensor<float>();
    const auto a = full.forward(frame), b = cut.forward(no_image);
    EXPECT_EQ(max_difference(a.keypoints.value(), b.keypoints.value()), 0.0);
    EXPECT_EQ(max_difference(a.confidence.value(), b.confidence.value()), 0.0);
    EXPECT_THROW(full.forward(no_image), core::Error);
  }
}

TEST(SixPackNet, FloatAgreesWithDouble) {
  const SixPackNet<float> f(small_config(), 8);
  const SixPackNet<double> d(small_config(), 8);
  const core::PreparedFrame frame = small_frame();
  autograd::NoGradGuard guard;
  const auto of = f.forward(frame);
  const auto od = d.forward(frame);
  EXPECT_LT(max_difference(of.keypoints.value().cast<double>(), od.keypoints.value()), 1e-5);
  EXPECT_LT(max_difference(of.confidence.value().cast<double>(), od.confidence.value()), 1e-5);
}

TEST(SixPackNet, TwoProductThreadsGiveTheSameBits) {
  // The default sizes (64 x 64 crop, 500 points, 125 anchors), whose products are split.
  const SixPackNet<float> net(NetConfig{}, 3);
  core::PreparedFrame frame;
  frame.points = autograd::random_tensor({500, 3}, 11).cast<float>();
  frame.rgb = autograd::random_tensor({3, 64, 64}, 12).cast<float>();
  frame.anchors = autograd::random_tensor({125, 3}, 13).cast<float>();
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) frame.pixel_index.push_back(static_cast<int64_t>(rng() % 4096));
  autograd::NoGradGuard guard;
  const auto one = net.forward(frame);
  autograd::set_product_threads(2);
  const auto two = net.forward(frame);
  autograd::set_product_threads(1);
  EXPECT_EQ(one.keypoints.value().values(), two.keypoints.value().values());
  EXPECT_EQ(one.confidence.value().values(), two.confidence.value().values());
}

TEST(SixPackNet, TrackingForwardRecordsNothing) {
  const SixPackNet<float> net(small_config(), 1);
  autograd::NoGradGuard guard;
  net.forward(small_frame());
  EXPECT_EQ(autograd::tape_size<float>(), 0u);
}

TEST(SixPackNet, KeypointsOfTheMostConfidentAnchorInCameraMetres) {
  core::PreparedFrame frame = small_frame();
  SixPackNet<double>::Output out;
  out.confidence = autograd::constant(core::Tensor<double>({3}, {0.1, 0.7, 0.2}));
  out.keypoints = autograd::constant(autograd::random_tensor({3, 2, 3}, 9));
  ASSERT_EQ(most_confident_anchor<double>(out), 1);
  const auto k = anchor_keypoints_camera<double>(out, frame, 1);
  EXPECT_THROW(anchor_keypoints_camera<double>(out, frame, 3), core::Error);
  ASSERT_EQ(k.rows(), 2);
  for (int64_t j = 0; j < 2; ++j) {
    const Eigen::Vector3d p(out.keypoints.value().at({1, j, 0}),
                            out.keypoints.value().at({1, j, 1}),
                            out.keypoints.value().at({1, j, 2}));
    const Eigen::Vector3d expected = frame.prior.R * (frame.scale * p) + frame.prior.t;
    EXPECT_LT((k.row(j).transpose() - expected).norm(), 1e-12);
  }
}

TEST(SixPackNet, BadFramesAreErrors) {
  const SixPackNet<float> net(small_config(), 1);
  autograd::NoGradGuard guard;
  core::PreparedFrame frame = small_frame();
  frame.pixel_index[0] = 64;  // outside the 8 x 8 crop
  EXPECT_THROW(net.forward(frame), core::Error);
  frame = small_frame();
  frame.pixel_index.pop_back();
  EXPECT_THROW(net.forward(frame), core::Error);
  frame = small_frame();
  frame.rgb = core::Tensor<float>({3, 16, 16});
  EXPECT_THROW(net.forward(frame), core::Error);
}

}  // namespace
}  // namespace sixpack::models
