// The tracker's contract apart from accuracy: never NaN, never an exception for lack of data,
// lost frames marked and extrapolated, keypoint helpers exact.
#include "eval/tracker.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace sixpack::eval {
namespace {

models::NetConfig tiny_net() {
  models::NetConfig n;
  n.crop_size = 16;
  n.num_keypoints = 4;
  n.width_divisor = 8;
  return n;
}

data::FrameSettings tiny_frames() {
  data::FrameSettings f;
  f.num_points = 32;
  f.min_points = 10;
  f.anchor_grid = 3;
  f.crop_size = 16;
  return f;
}

core::Intrinsics small_camera() { return {150.0, 150.0, 79.5, 59.5, 160, 120}; }

core::Pose object_pose() {
  core::Pose p;
  p.t = Eigen::Vector3d(0.0, 0.0, 0.8);
  return p;
}

TEST(TrackerTest, EmptyDepthIsLostNotAnError) {
  const models::SixPackNet<float> net(tiny_net(), 3);
  KeypointTracker tracker(net, tiny_frames(), small_camera(), {}, 1);
  const cv::Mat rgb(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(0.0f));
  const TrackResult first = tracker.init(rgb, depth, object_pose(), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_TRUE(first.lost);
  EXPECT_TRUE(first.pose.t.isApprox(object_pose().t));
  for (int i = 0; i < 3; ++i) {
    const TrackResult r = tracker.track(rgb, depth);
    EXPECT_TRUE(r.lost);
    EXPECT_TRUE(r.pose.R.allFinite() && r.pose.t.allFinite());
  }
}

TEST(TrackerTest, FlatDepthGivesFiniteProperPoses) {
  // An untrained network may walk the cube off the wall (then frames are lost): either way every
  // pose is finite and proper, and a tracked frame carries K keypoints.
  const models::SixPackNet<float> net(tiny_net(), 3);
  KeypointTracker tracker(net, tiny_frames(), small_camera(), {}, 1);
  const cv::Mat rgb(120, 160, CV_8UC3, cv::Scalar(120, 60, 30));
  const cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(0.8f));  // a wall through the cube
  const TrackResult first = tracker.init(rgb, depth, object_pose(), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_FALSE(first.lost);
  EXPECT_EQ(first.keypoints.rows(), 4);
  for (int i = 0; i < 5; ++i) {
    const TrackResult r = tracker.track(rgb, depth);
    EXPECT_TRUE(r.pose.R.allFinite() && r.pose.t.allFinite());
    EXPECT_NEAR(r.pose.R.determinant(), 1.0, 1e-6);
    EXPECT_EQ(r.keypoints.rows(), r.lost ? 0 : 4);
  }
}

TEST(TrackerTest, KeypointResidualOfExactMotionIsZero) {
  Keypoints a(4, 3);
  a << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  const core::Pose motion = core::Pose::from_euler({0.1, -0.2, 0.3}, {0.01, 0.02, -0.03});
  Keypoints b(4, 3);
  for (int i = 0; i < 4; ++i) b.row(i) = motion.apply(a.row(i).transpose()).transpose();
  EXPECT_NEAR(keypoint_residual(a, b, motion), 0.0, 1e-12);
  // Moving every point 1 cm further gives a residual of exactly 1 cm.
  Keypoints c = b;
  c.col(0).array() += 0.01;
  EXPECT_NEAR(keypoint_residual(a, c, motion), 0.01, 1e-12);
}

}  // namespace
}  // namespace sixpack::eval
