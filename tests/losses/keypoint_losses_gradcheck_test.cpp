#include <Eigen/Geometry>

#include "autograd/ops.h"
#include "losses/keypoint_losses.h"
#include "tests/losses/gradcheck_testing.h"

namespace sixpack::losses {
namespace {

using autograd::random_tensor;
using Vars = std::vector<Var<double>>;

const Eigen::Matrix3d kGtRotation =
    Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();

// Two keypoint sets related by roughly kGtRotation, so the Kabsch fit is well conditioned.
std::vector<core::Tensor<double>> keypoint_pair(int k, uint64_t seed) {
  core::Tensor<double> a = random_tensor({k, 3}, seed);
  core::Tensor<double> b = random_tensor({k, 3}, seed + 100, -0.1, 0.1);
  b.matrix() += a.matrix() * kGtRotation.transpose();
  return {a, b};
}

TEST(KeypointLossesGradcheck, RigidMapAndCentroid) {
  const Eigen::Matrix3d r = kGtRotation;
  EXPECT_GRADCHECK([&](const Vars& v) { return rigid_map(v[0], r, Eigen::Vector3d(1, 2, 3)); },
                   {random_tensor({4, 3}, 1)});
  EXPECT_GRADCHECK([](const Vars& v) { return centroid_loss(v[0]); }, {random_tensor({4, 3}, 2)});
}

TEST(KeypointLossesGradcheck, AnchorLoss) {
  const core::Tensor<double> anchors = random_tensor({8, 3}, 3);
  EXPECT_GRADCHECK(
      [&](const Vars& v) {
        return anchor_loss(autograd::softmax(v[0], 0), anchors, Eigen::Vector3d(0.1, 0.2, -0.3));
      },
      {random_tensor({8}, 4)});
}

TEST(KeypointLossesGradcheck, MvcAndTranslation) {
  EXPECT_GRADCHECK([](const Vars& v) { return mvc_loss(v[0], v[1]); }, keypoint_pair(5, 5));
  EXPECT_GRADCHECK(
      [](const Vars& v) { return translation_loss(v[0], v[1], Eigen::Vector3d(0.1, 0, 0.2)); },
      keypoint_pair(5, 6));
}

TEST(KeypointLossesGradcheck, SymmetricMvc) {
  for (double theta_scale : {0.01, 1.0}) {
    EXPECT_GRADCHECK([&](const Vars& v) { return rho(v[0], theta_scale); },
                     {random_tensor({6, 3}, 7)});
    EXPECT_GRADCHECK([&](const Vars& v) { return symmetric_mvc_loss(v[0], v[1], theta_scale); },
                     keypoint_pair(6, 8));
  }
}

TEST(KeypointLossesGradcheck, KabschRotation) {
  EXPECT_GRADCHECK([](const Vars& v) { return keypoint_rotation(v[0], v[1]); },
                   keypoint_pair(5, 9));
  // Random, unrelated sets: a generic (possibly reflected) fit.
  EXPECT_GRADCHECK([](const Vars& v) { return keypoint_rotation(v[0], v[1]); },
                   {random_tensor({6, 3}, 10), random_tensor({6, 3}, 11)});
}

TEST(KeypointLossesGradcheck, RotationLosses) {
  const Eigen::Matrix3d gt = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_GRADCHECK([&](const Vars& v) { return rotation_loss(keypoint_rotation(v[0], v[1]), gt); },
                   keypoint_pair(5, 12));
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1, 0.2).normalized();
  EXPECT_GRADCHECK(
      [&](const Vars& v) {
        return symmetric_rotation_loss(keypoint_rotation(v[0], v[1]), gt, axis);
      },
      keypoint_pair(5, 13));
}

TEST(KeypointLossesGradcheck, SeparationAndSilhouette) {
  // Margin 1 on points in [-1, 1]^3: some pairs inside the margin, some outside.
  EXPECT_GRADCHECK([](const Vars& v) { return separation_loss(v[0], 1.0); },
                   {random_tensor({6, 3}, 14)});
  const core::Tensor<double> surface = random_tensor({20, 3}, 15);
  EXPECT_GRADCHECK([&](const Vars& v) { return silhouette_loss(v[0], surface); },
                   {random_tensor({6, 3}, 16)});
}

}  // namespace
}  // namespace sixpack::losses
