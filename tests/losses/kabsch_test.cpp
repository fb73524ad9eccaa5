#include "core/kabsch.h"

#include <gtest/gtest.h>

#include <random>

#include "autograd/ops.h"
#include "core/errors.h"
#include "losses/keypoint_losses.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::losses {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

Points random_points(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  return Points::NullaryExpr(n, 3, [&] { return u(rng); });
}

autograd::Var<double> as_var(const Points& p) {
  core::Tensor<double> t({p.rows(), 3});
  t.matrix() = p;
  return autograd::constant(t);
}

Eigen::Matrix3d as_matrix(const autograd::Var<double>& r) { return r.value().matrix(3, 3); }

TEST(Kabsch, RecoversRandomRigidMotions) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d r = testing::random_rotation(rng);
    const Eigen::Vector3d t = random_points(1, rng).transpose();
    const Points p = random_points(8, rng);
    const Points q = (p * r.transpose()).rowwise() + t.transpose();
    const core::Pose pose = core::kabsch(p, q);
    EXPECT_LT((pose.R - r).norm(), 1e-9);
    EXPECT_LT((pose.t - t).norm(), 1e-9);
    EXPECT_LT((as_matrix(keypoint_rotation(as_var(p), as_var(q))) - r).norm(), 1e-9);
  }
}

TEST(Kabsch, MirroredPointsGiveAProperRotation) {
  std::mt19937_64 rng(3);
  const Points p = random_points(10, rng);
  Points q = p;
  q.col(2) *= -1;  // a reflection: the best orthogonal fit has det -1
  const core::Pose pose = core::kabsch(p, q);
  EXPECT_NEAR(pose.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const Eigen::Matrix3d r = as_matrix(keypoint_rotation(as_var(p), as_var(q)));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
  EXPECT_LT((r - pose.R).norm(), 1e-9);
}

TEST(Kabsch, RejectsMismatchedSets) {
  EXPECT_THROW(core::kabsch(Points::Zero(3, 3), Points::Zero(4, 3)), core::Error);
  EXPECT_THROW(keypoint_rotation(as_var(Points::Zero(3, 3)), as_var(Points::Zero(4, 3))),
               core::Error);
}

}  // namespace
}  // namespace sixpack::losses
