#include "losses/pair_loss.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "autograd/ops.h"
#include "core/errors.h"
#include "losses/keypoint_losses.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::losses {
namespace {

using autograd::constant;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;
constexpr int kKeypoints = 4;

// Keypoints given in the object frame of each frame, repeated on every anchor, with all the
// confidence on the anchor nearest the GT centre.
std::array<FramePrediction<double>, 2> predict(const core::TrainingPair& pair,
                                               const std::array<Points, 2>& object) {
  std::array<FramePrediction<double>, 2> out;
  for (int f = 0; f < 2; ++f) {
    const core::PreparedFrame& frame = pair.frames[f];
    const int64_t n = frame.anchors.size(0), k = object[f].rows();
    core::Tensor<double> keypoints({n, k, 3}), confidence({n});
    for (int64_t i = 0; i < n; ++i) {
      for (int64_t j = 0; j < k; ++j) {
        const Eigen::Vector3d p =
            frame.to_normalised(pair.gt_pose[f].apply(object[f].row(j).transpose()));
        for (int c = 0; c < 3; ++c) keypoints.at({i, j, c}) = p[c];
      }
    }
    confidence[nearest_anchor(frame, pair.gt_pose[f])] = 1;
    out[f] = {constant(confidence), constant(keypoints)};
  }
  return out;
}

Points surface_keypoints(const core::TrainingPair& pair) {
  Points k(kKeypoints, 3);
  for (int j = 0; j < kKeypoints; ++j) k.row(j) = pair.surface_samples[j].cast<double>();
  return k;
}

double value(const Var<double>& v) { return v.value()[0]; }

double separation(const Points& k, double margin) {
  double sum = 0;
  int pairs = 0;
  for (int i = 0; i < k.rows(); ++i) {
    for (int j = i + 1; j < k.rows(); ++j, ++pairs) {
      sum += std::max(0.0, margin - (k.row(i) - k.row(j)).norm());
    }
  }
  return sum / pairs;
}

TEST(PairLosses, ConsistentKeypointsOnTheSurface) {
  for (bool symmetric : {false, true}) {
    const core::TrainingPair pair = testing::make_synthetic_pair({.symmetric = symmetric});
    const Points k = surface_keypoints(pair);
    const LossTerms<double> terms = pair_losses(predict(pair, {k, k}), pair);
    EXPECT_NEAR(value(terms.anchor), 0, 1e-12);
    EXPECT_NEAR(value(terms.mvc), 0, 1e-9);
    EXPECT_NEAR(value(terms.rotation), 0, 1e-6);
    EXPECT_NEAR(value(terms.silhouette), 0, 1e-7);
    // L_tra compares with the motion of the object centre, not of the keypoint centroid c.
    const Eigen::Vector3d c = k.colwise().mean().transpose();
    EXPECT_NEAR(value(terms.translation), ((pair.gt_pose[1].R - pair.gt_pose[0].R) * c).norm(),
                1e-9);
    EXPECT_NEAR(value(terms.centroid), k.colwise().mean().norm(), 1e-9);
    EXPECT_NEAR(value(terms.separation), separation(k, pair.extents.norm() / 8), 1e-9);
    // The total: metric terms per cube half side (default) or per metre.
    const LossWeights w;
    const auto total = [&](const LossTerms<double>& t, double unit) {
      return w.anchor * value(t.anchor) + w.rotation * value(t.rotation) +
             unit * (w.mvc * value(t.mvc) + w.centroid * value(t.centroid) +
                     w.silhouette * value(t.silhouette) + w.separation * value(t.separation) +
                     w.translation * value(t.translation));
    };
    EXPECT_NEAR(value(terms.total), total(terms, 1 / pair.frames[0].scale), 1e-12);
    LossConfig in_metres;
    in_metres.cube_units = false;
    const LossTerms<double> metres = pair_losses(predict(pair, {k, k}), pair, in_metres);
    EXPECT_NEAR(value(metres.total), total(metres, 1.0), 1e-12);
    EXPECT_GT(value(terms.total), value(metres.total));  // the cube is smaller than a metre
    EXPECT_NEAR(terms.validation,
                4 * value(terms.anchor) + 3 * value(terms.mvc) + value(terms.centroid) +
                    0.2 * value(terms.rotation),
                1e-12);
  }
}

TEST(PairLosses, SpinAboutTheSymmetryAxisCostsOnlyForAsymmetricObjects) {
  const double spin = 0.9;
  for (bool symmetric : {false, true}) {
    const core::TrainingPair pair = testing::make_synthetic_pair({.symmetric = symmetric});
    const Points k0 = surface_keypoints(pair);
    const Points k1 = k0 * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const LossTerms<double> terms = pair_losses(predict(pair, {k0, k1}), pair);
    if (symmetric) {
      EXPECT_NEAR(value(terms.mvc), 0, 1e-9);
      EXPECT_NEAR(value(terms.rotation), 0, 1e-6);
    } else {
      EXPECT_GT(value(terms.mvc), 1e-3);
      EXPECT_NEAR(value(terms.rotation), spin, 1e-9);
    }
  }
}

TEST(PairLosses, AnchorLossAveragesTheFrames) {
  const core::TrainingPair pair = testing::make_synthetic_pair();
  auto predictions = predict(pair, {surface_keypoints(pair), surface_keypoints(pair)});
  const int64_t n = pair.frames[0].anchors.size(0);
  predictions[1].confidence = constant(core::Tensor<double>({n}, 1.0 / static_cast<double>(n)));
  const double expected =
      value(anchor_loss(predictions[1].confidence, pair.frames[1].anchors.cast<double>(),
                        pair.frames[1].to_normalised(pair.gt_pose[1].t))) /
      2;
  EXPECT_GT(expected, 0);
  EXPECT_NEAR(value(pair_losses(predictions, pair).anchor), expected, 1e-12);
}

TEST(PairLosses, BadInputIsAnError) {
  core::TrainingPair pair = testing::make_synthetic_pair();
  auto predictions = predict(pair, {surface_keypoints(pair), surface_keypoints(pair)});
  predictions[0].keypoints = constant(core::Tensor<double>({3, kKeypoints, 3}));
  EXPECT_THROW(pair_losses(predictions, pair), core::Error);
  pair.surface_samples.clear();
  EXPECT_THROW(pair_losses(predict(pair, {surface_keypoints(testing::make_synthetic_pair()),
                                          surface_keypoints(testing::make_synthetic_pair())}),
                           pair),
               core::Error);
}

}  // namespace
}  // namespace sixpack::losses
