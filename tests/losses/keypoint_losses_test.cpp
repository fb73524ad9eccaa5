#include "losses/keypoint_losses.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "autograd/gradcheck.h"
#include "core/errors.h"

namespace sixpack::losses {
namespace {

using autograd::constant;
using core::Tensor;
constexpr double kPi = std::numbers::pi;

Var<double> points(std::vector<double> values) {
  const int64_t n = static_cast<int64_t>(values.size()) / 3;
  return constant(Tensor<double>({n, 3}, std::move(values)));
}

double value(const Var<double>& v) {
  EXPECT_EQ(v.shape(), core::Shape{1});
  return v.value()[0];
}

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Var<double> rotated(const Var<double>& k, const Eigen::Matrix3d& r) {
  return rigid_map(k, r, Eigen::Vector3d::Zero());
}

Var<double> random_points(int n, uint64_t seed) {
  return constant(autograd::random_tensor({n, 3}, seed));
}

TEST(KeypointLosses, AnchorLossByHand) {
  const Tensor<double> anchors({3, 3}, {0, 0, 0, 1, 0, 0, 0, 2, 0});
  const Var<double> c = constant(Tensor<double>({3}, {0.2, 0.3, 0.5}));
  const double expected = (0.3 * 0.8 + 0.5 * (std::sqrt(4.01) - 0.1)) / 3;
  EXPECT_NEAR(value(anchor_loss(c, anchors, Eigen::Vector3d(0.1, 0, 0))), expected, 1e-12);
  EXPECT_THROW(anchor_loss(constant(Tensor<double>({2})), anchors, Eigen::Vector3d::Zero()),
               core::Error);
}

TEST(KeypointLosses, SeparationCentroidSilhouetteByHand) {
  EXPECT_NEAR(value(separation_loss(points({0, 0, 0, 0.1, 0, 0, 1, 0, 0}), 0.3)), 0.2 / 3, 1e-12);
  EXPECT_NEAR(value(centroid_loss(points({1, 2, 3, 3, 2, 1}))), 2 * std::sqrt(3.0), 1e-12);
  const Tensor<double> surface({2, 3}, {1, 0, 0, 0, 0, 3});
  EXPECT_NEAR(value(silhouette_loss(points({0, 0, 0, 2, 0, 0}), surface)), 1.0, 1e-12);
}

TEST(KeypointLosses, MvcAndTranslationByHand) {
  const Var<double> a = random_points(5, 1);
  const Eigen::Vector3d dt(0.1, -0.2, 0.3);
  const Var<double> b = rigid_map(a, Eigen::Matrix3d::Identity(), dt);
  EXPECT_NEAR(value(mvc_loss(a, a)), 0, 1e-12);
  EXPECT_NEAR(value(mvc_loss(a, rigid_map(a, Eigen::Matrix3d::Identity(), {0.3, 0.4, 0}))), 0.5,
              1e-12);
  EXPECT_NEAR(value(translation_loss(a, b, dt)), 0, 1e-12);
  EXPECT_NEAR(value(translation_loss(a, b, dt + Eigen::Vector3d(0, 0, 0.2))), 0.2, 1e-12);
}

TEST(KeypointLosses, RigidMapMatchesEigen) {
  const Eigen::Matrix3d r = rotation(0.4, {1, 2, 3});
  const Eigen::Vector3d t(1, -2, 0.5);
  const Var<double> k = random_points(4, 2);
  const Tensor<double> mapped = rigid_map(k, r, t).value();
  for (int64_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d expected = r * k.value().matrix().row(i).transpose() + t;
    EXPECT_LT((mapped.matrix().row(i).transpose() - expected).norm(), 1e-12);
  }
}

TEST(KeypointLosses, RotationLossIsTheAngle) {
  for (double angle : {0.0, 0.3, 1.7, kPi}) {
    Tensor<double> t({3, 3});
    t.matrix() = rotation(angle, {1, -1, 2});
    EXPECT_NEAR(value(rotation_loss(constant(t), Eigen::Matrix3d::Identity())), angle, 1e-7);
  }
}

TEST(KeypointLosses, SymmetricRotationLossIgnoresSpinAboutTheAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1, -0.3).normalized();
  const Eigen::Matrix3d gt = rotation(0.8, {1, 0, 1});
  const Eigen::Matrix3d tilt = rotation(0.5, axis.cross(Eigen::Vector3d::UnitX()));
  Tensor<double> t({3, 3});
  t.matrix() = gt * tilt;
  EXPECT_NEAR(value(symmetric_rotation_loss(constant(t), gt, axis)), 0.5, 1e-9);
  t.matrix() = gt * tilt * rotation(1.3, axis);  // spinning about the axis changes nothing
  EXPECT_NEAR(value(symmetric_rotation_loss(constant(t), gt, axis)), 0.5, 1e-9);
}

TEST(KeypointLosses, RhoByHand) {
  // phi = atan2(z, x) = 0, pi/2, pi: steps to the next keypoint pi/2, pi/2 and pi (wrapping).
  const Tensor<double> r = rho(points({1, 0, 0, 0, 5, 1, -2, 1, 0}), 1.0).value();
  const std::vector<double> expected = {1, 0, kPi / 2, 1, 5, kPi / 2, 2, 1, kPi};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(r[i], expected[i], 1e-12) << i;
  EXPECT_NEAR(rho(points({1, 0, 0, 0, 5, 1, -2, 1, 0}), 0.01).value()[8], 0.01 * kPi, 1e-12);
}

TEST(KeypointLosses, RhoAndSymmetricMvcAreInvariantToSpinAboutY) {
  const Var<double> a = random_points(6, 3), b = random_points(6, 4);
  const Tensor<double> before = rho(a, 0.01).value();
  const double loss = value(symmetric_mvc_loss(a, b, 0.01));
  for (double angle : {0.4, 2.0, -2.9}) {
    const Var<double> spun = rotated(a, rotation(angle, Eigen::Vector3d::UnitY()));
    const Tensor<double> after = rho(spun, 0.01).value();
    EXPECT_LT((after.array() - before.array()).abs().maxCoeff(), 1e-12);
    const Var<double> b_spun = rotated(b, rotation(1.1 * angle, Eigen::Vector3d::UnitY()));
    EXPECT_NEAR(value(symmetric_mvc_loss(spun, b_spun, 0.01)), loss, 1e-12);
  }
  // ... but not to a tilt of the axis.
  const Var<double> tilted = rotated(a, rotation(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_GT(value(symmetric_mvc_loss(tilted, a, 0.01)), 1e-3);
}

}  // namespace
}  // namespace sixpack::losses
