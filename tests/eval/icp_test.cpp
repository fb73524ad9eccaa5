#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/errors.h"
#include "eval/icp_baseline.h"

namespace sixpack::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kBox(0.12, 0.08, 0.05);  // sides differ: no symmetry

// n points uniform on the surface of the box, object frame.
std::vector<Eigen::Vector3d> box_surface(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Eigen::Vector3d areas(kBox.y() * kBox.z(), kBox.x() * kBox.z(), kBox.x() * kBox.y());
  std::discrete_distribution<int> face_axis({areas.x(), areas.y(), areas.z()});
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const int axis = face_axis(rng);
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    p[axis] = u(rng) < 0 ? -0.5 : 0.5;
    points.push_back(p.cwiseProduct(kBox));
  }
  return points;
}

std::vector<Eigen::Vector3d> in_camera(const std::vector<Eigen::Vector3d>& points,
                                       const core::Pose& pose) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(pose.apply(p));
  return out;
}

core::Pose start_pose() { return core::Pose::from_euler({0.4, -0.3, 0.2}, {0.05, -0.02, 0.6}); }

// 3° about a tilted axis through the object centre, then 1 cm: camera-frame motion dT.
core::Pose small_motion(const core::Pose& at) {
  core::Pose d;
  d.R = Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  d.t = at.t - d.R * at.t + 0.01 * Eigen::Vector3d(2, -1, 2) / 3.0;
  return d;
}

TEST(IcpTest, RecoversSmallMotion) {
  const core::Pose pose0 = start_pose();
  const core::Pose pose1 = small_motion(pose0) * pose0;
  const core::Pose pose2 = small_motion(pose1) * pose1;
  IcpTracker tracker;
  // Every frame sees freshly sampled surface points, as a new depth image would.
  tracker.init(in_camera(box_surface(4000, 1), pose0), pose0);
  for (const auto& [gt, seed] : {std::pair{pose1, 2}, std::pair{pose2, 3}}) {
    const core::Pose est = tracker.track(in_camera(box_surface(4000, seed), gt));
    EXPECT_LT(core::rotation_angle(est.R, gt.R) / kDeg, 0.5);
    EXPECT_LT((est.t - gt.t).norm(), 0.001);
  }
}

TEST(IcpTest, TooFewPointsKeepThePose) {
  const core::Pose pose0 = start_pose();
  IcpTracker tracker;
  tracker.init(in_camera(box_surface(4000, 1), pose0), pose0);
  const core::Pose moved = small_motion(pose0) * pose0;
  EXPECT_EQ(tracker.track({}).matrix(), pose0.matrix());
  EXPECT_EQ(tracker.track(in_camera(box_surface(3, 4), moved)).matrix(), pose0.matrix());
  const double nan = std::nan("");
  EXPECT_EQ(tracker.track({Eigen::Vector3d(nan, 0, 0)}).matrix(), pose0.matrix());
  // The last usable cloud is still the reference, so the next good frame is tracked.
  const core::Pose est = tracker.track(in_camera(box_surface(4000, 5), moved));
  EXPECT_LT(core::rotation_angle(est.R, moved.R) / kDeg, 0.5);
  EXPECT_LT((est.t - moved.t).norm(), 0.001);
}

TEST(IcpTest, EmptyStartAdoptsTheFirstUsableCloud) {
  const core::Pose pose0 = start_pose();
  IcpTracker tracker;
  tracker.init({}, pose0);
  EXPECT_EQ(tracker.track(in_camera(box_surface(4000, 1), pose0)).matrix(), pose0.matrix());
  const core::Pose moved = small_motion(pose0) * pose0;
  const core::Pose est = tracker.track(in_camera(box_surface(4000, 2), moved));
  EXPECT_LT((est.t - moved.t).norm(), 0.001);
  EXPECT_FALSE(estimate_motion({}, {}, IcpConfig{}).has_value());
}

// The object-points diagnostic keeps the depth of the instance's mask pixels and removes the rest
// (the table, neighbours and occluders that the search cube also holds).
TEST(IcpTest, InstanceDepthKeepsOnlyTheMaskedPixels) {
  cv::Mat depth(4, 5, CV_32FC1), mask(4, 5, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) depth.at<float>(r, c) = 0.5f + 0.01f * (r * 5 + c);
  }
  mask.at<uint8_t>(1, 2) = 3;
  mask.at<uint8_t>(2, 4) = 3;
  mask.at<uint8_t>(3, 0) = 7;  // another instance
  const cv::Mat kept = instance_depth(depth, mask, 3);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float expected = mask.at<uint8_t>(r, c) == 3 ? depth.at<float>(r, c) : 0.0f;
      EXPECT_EQ(kept.at<float>(r, c), expected) << r << ", " << c;
    }
  }
  EXPECT_EQ(depth.at<float>(0, 0), 0.5f);  // the input is left alone
  EXPECT_THROW(instance_depth(depth, cv::Mat(3, 5, CV_8UC1), 3), core::Error);
  EXPECT_THROW(instance_depth(mask, mask, 3), core::Error);
}

}  // namespace
}  // namespace sixpack::eval
