// The tracker's contract apart from accuracy: never NaN, never an exception for lack of data,
// lost frames marked and extrapolated, keypoint helpers exact.
#include "eval/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "core/kabsch.h"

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

// Keypoints whose centroid lies halfway from the cube's centre to a point 10 cm along x: each
// round's gap halves, so the refinement walks all the way there: a biased network carries the
// cube off the object this way (a laptop model walked 15 cm from its GT pose in 10 rounds).
std::optional<Keypoints> biased_keypoints(const core::Pose& prior, int /*round*/) {
  const Eigen::Vector3d bias_target = object_pose().t + Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d centroid = prior.t + 0.5 * (bias_target - prior.t);
  Keypoints k(4, 3);
  k << 0.01, 0, 0, -0.01, 0, 0, 0, 0.02, 0, 0, -0.02, 0;
  return Keypoints(k.rowwise() + centroid.transpose());
}

TEST(TrackerTest, RefinementKeepsTheMostSelfConsistentRound) {
  const Refinement r = refine_to_centroid(object_pose(), 10, biased_keypoints);
  // The last round's prior: 10 cm * (1 - 2^-9) along x; its gap is the smallest.
  EXPECT_NEAR(r.pose.t.x(), 0.1 * (1 - std::pow(0.5, 9)), 1e-12);
  EXPECT_NEAR((r.keypoints.colwise().mean().transpose() - r.pose.t).norm(), 0.1 * std::pow(0.5, 10),
              1e-12);
}

TEST(TrackerTest, RefinementThatSeesNothingHasNoKeypoints) {
  const Refinement r = refine_to_centroid(
      object_pose(), 10, [](const core::Pose&, int) { return std::optional<Keypoints>(); });
  EXPECT_EQ(r.keypoints.rows(), 0);
  EXPECT_TRUE(r.pose.t.isApprox(object_pose().t));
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

TEST(TrackerTest, ObjectFrameReferenceGivesTheCameraChainsPose) {
  // Matching against object-frame keypoints gives the pose the camera-frame chain gives:
  // kabsch(object_keypoints(A, P), B) = kabsch(A, B) * P, even for keypoints with noise.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.005);
  const core::Pose seen_at = core::Pose::from_euler({0.3, -0.1, 0.2}, {0.05, -0.02, 0.7});
  const core::Pose motion = core::Pose::from_euler({0.02, 0.05, -0.01}, {0.004, 0.0, -0.003});
  Keypoints reference = Keypoints::Random(8, 3) * 0.05;
  reference.rowwise() += seen_at.t.transpose();
  Keypoints current(8, 3);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d x = motion.apply(reference.row(i).transpose());
    current.row(i) = (x + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).transpose();
  }
  const Keypoints in_object = object_keypoints(reference, seen_at);
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(
        seen_at.apply(in_object.row(i).transpose()).isApprox(reference.row(i).transpose(), 1e-12));
  }
  const core::Pose chained = core::kabsch(reference, current) * seen_at;
  const core::Pose direct = core::kabsch(in_object, current);
  EXPECT_LT(core::rotation_angle(chained.R, direct.R), 1e-9);
  EXPECT_LT((chained.t - direct.t).norm(), 1e-9);
}

TEST(TrackerTest, ViewChangeAddsTheObjectsTurnAndTheRaysTurn) {
  const core::Pose a = object_pose();  // 0.8 m straight ahead
  core::Pose turned = a;
  turned.R = core::Pose::from_euler({0.0, 10.0 * M_PI / 180, 0.0}, Eigen::Vector3d::Zero()).R;
  EXPECT_NEAR(view_change_degrees(a, turned), 10.0, 1e-9);
  core::Pose aside = a;
  aside.t.x() = 0.8;  // the ray turns by 45 degrees
  EXPECT_NEAR(view_change_degrees(a, aside), 45.0, 1e-9);
  aside.R = turned.R;
  EXPECT_NEAR(view_change_degrees(a, aside), 55.0, 1e-9);
  EXPECT_NEAR(view_change_degrees(a, a), 0.0, 1e-9);
}

// A steady motion as a camera orbit gives: the object turns 1 degree about its centre (about the
// camera's y axis) and its centre moves 2 mm along x, every frame.
core::Pose steady_step(const core::Pose& p) {
  const Eigen::Matrix3d turn =
      core::Pose::from_euler({0.0, M_PI / 180, 0.0}, Eigen::Vector3d::Zero()).R;
  return core::Pose{turn * p.R, p.t + Eigen::Vector3d(0.002, 0.0, 0.0)};
}

void expect_same_pose(const core::Pose& a, const core::Pose& b, double tolerance) {
  EXPECT_LT(core::rotation_angle(a.R, b.R), tolerance);
  EXPECT_LT((a.t - b.t).norm(), tolerance);
}

// A perfect keypoint detector: the object's keypoints at `truth`, wherever the cube is, unless
// the cube's centre is more than 5 cm from the object's or `hidden` is set (too few points).
struct ExactDetector {
  core::Pose truth = object_pose();
  bool hidden = false;
  Eigen::Vector3d jump = Eigen::Vector3d::Zero();  // added to every keypoint (a detector failure)
  Keypoints object =
      (Keypoints(5, 3) << 0.03, 0, 0, -0.03, 0, 0, 0, 0.04, 0, 0, -0.04, 0.01, 0, 0, -0.01)
          .finished();            // centroid at the object's origin
  std::vector<core::Pose> cubes;  // every search cube it was given
  std::vector<bool> centre;       // whether each call asked for the centre anchor's keypoints

  KeypointDetector as_detector() {
    return [this](const cv::Mat&, const cv::Mat&, const core::Pose& prior, const Eigen::Vector3d&,
                  bool centre_anchor) -> std::optional<Keypoints> {
      cubes.push_back(prior);
      centre.push_back(centre_anchor);
      if (hidden || (prior.t - truth.t).norm() > 0.05) return std::nullopt;
      Keypoints camera = (object * truth.R.transpose()).rowwise() + (truth.t + jump).transpose();
      return camera;
    };
  }
};

TrackerOptions exact_options(bool temporal) {
  TrackerOptions o;
  o.temporal = temporal;
  return o;
}

const cv::Mat& no_image() {
  static const cv::Mat kEmpty;
  return kEmpty;
}

// The first frame's refinement asks for the centre anchor in its first round only, or in every
// round when init_centre_every_round is set; tracking after it never does.
TEST(TrackerWithExactKeypoints, InitialRefinementTakesTheCentreAnchorAsConfigured) {
  for (const bool every_round : {false, true}) {
    ExactDetector detector;
    TrackerOptions options = exact_options(false);
    options.init_centre_every_round = every_round;
    KeypointTracker tracker(detector.as_detector(), options);
    core::Pose start = detector.truth;
    start.t += Eigen::Vector3d(0.012, -0.018, 0.009);
    ASSERT_FALSE(tracker.init(no_image(), no_image(), start, Eigen::Vector3d::Ones()).lost);
    ASSERT_EQ(detector.centre.size(), static_cast<size_t>(options.init_rounds));
    for (size_t call = 0; call < detector.centre.size(); ++call)
      EXPECT_EQ(detector.centre[call], call == 0 || every_round) << "round " << call;
    tracker.track(no_image(), no_image());
    EXPECT_FALSE(detector.centre.back());
  }
}

TEST(TrackerWithExactKeypoints, RecoversEveryPoseExactly) {
  for (const bool temporal : {false, true}) {
    ExactDetector detector;
    KeypointTracker tracker(detector.as_detector(), exact_options(temporal));
    core::Pose start = detector.truth;
    start.t += Eigen::Vector3d(0.012, -0.018, 0.009);  // the refinement moves it to the centroid
    const TrackResult first = tracker.init(no_image(), no_image(), start, Eigen::Vector3d::Ones());
    ASSERT_FALSE(first.lost);
    expect_same_pose(first.pose, detector.truth, 1e-12);
    for (int i = 0; i < 40; ++i) {  // 40 degrees of turn: the keyframe chain renews about 4 times
      detector.truth = steady_step(detector.truth);
      const TrackResult r = tracker.track(no_image(), no_image());
      ASSERT_FALSE(r.lost) << "frame " << i;
      // 1e-7: the floor of rotation_angle's acos near 1, not a tracking error.
      expect_same_pose(r.pose, detector.truth, 1e-7);
    }
  }
}

TEST(TrackerWithExactKeypoints, CubeTurnsTheGivenFractionFromTheReferenceToThePrediction) {
  for (const double cube_turn : {0.0, 0.5}) {
    ExactDetector detector;
    TrackerOptions options = exact_options(false);  // prediction: the previous pose
    options.cube_turn = cube_turn;
    KeypointTracker tracker(detector.as_detector(), options);
    tracker.init(no_image(), no_image(), detector.truth, Eigen::Vector3d::Ones());
    const core::Pose reference = detector.truth;
    // 1 degree a frame: the reference (10 degrees of view change) is not renewed in 5 frames.
    for (int i = 1; i <= 5; ++i) {
      const core::Pose previous = detector.truth;
      detector.truth = steady_step(detector.truth);
      detector.cubes.clear();
      expect_same_pose(tracker.track(no_image(), no_image()).pose, detector.truth, 1e-7);
      ASSERT_EQ(detector.cubes.size(), 1U);
      const core::Pose& cube = detector.cubes.front();
      EXPECT_NEAR(core::rotation_angle(reference.R, cube.R), cube_turn * (i - 1) * M_PI / 180,
                  1e-7);
      EXPECT_LT(core::rotation_angle(core::interpolate(reference, previous, cube_turn).R, cube.R),
                1e-7);
      EXPECT_LT((cube.t - previous.t).norm(), 1e-12);  // the centre follows the prediction
    }
  }
}

TEST(TrackerWithExactKeypoints, ImplausibleStepKeepsThePredictionAndRecovers) {
  ExactDetector detector;
  KeypointTracker tracker(detector.as_detector(), exact_options(false));
  tracker.init(no_image(), no_image(), detector.truth, Eigen::Vector3d::Ones());
  const core::Pose before = detector.truth;
  detector.jump = Eigen::Vector3d(0.15, 0, 0);  // beyond the 10 cm gate
  const TrackResult jumped = tracker.track(no_image(), no_image());
  EXPECT_FALSE(jumped.lost);
  expect_same_pose(jumped.pose, before, 1e-12);
  // Measured against the jumped keypoints, the good ones move 15 cm back: also rejected, and
  // the reference is renewed from them, so the frames after are exact again.
  detector.jump.setZero();
  expect_same_pose(tracker.track(no_image(), no_image()).pose, before, 1e-12);
  for (int i = 0; i < 5; ++i) {
    detector.truth = steady_step(detector.truth);
    expect_same_pose(tracker.track(no_image(), no_image()).pose, detector.truth, 1e-7);
  }
}

TEST(TrackerWithExactKeypoints, LostFramesHoldThePoseAndTheObjectIsReacquired) {
  ExactDetector detector;
  KeypointTracker tracker(detector.as_detector(), exact_options(false));
  tracker.init(no_image(), no_image(), detector.truth, Eigen::Vector3d::Ones());
  const core::Pose seen = detector.truth;
  detector.hidden = true;
  detector.truth.t += Eigen::Vector3d(0.02, 0.01, 0);  // moves while hidden, without turning
  for (int i = 0; i < 3; ++i) {
    const TrackResult r = tracker.track(no_image(), no_image());
    EXPECT_TRUE(r.lost);
    expect_same_pose(r.pose, seen, 1e-12);
  }
  detector.hidden = false;  // seen again: the refinement re-centres on it
  const TrackResult back = tracker.track(no_image(), no_image());
  EXPECT_FALSE(back.lost);
  expect_same_pose(back.pose, detector.truth, 1e-12);
  detector.truth = steady_step(detector.truth);
  expect_same_pose(tracker.track(no_image(), no_image()).pose, detector.truth, 1e-7);
}

TEST(MotionFilterTest, UnitGainsAreThePapersConstantVelocity) {
  MotionFilter filter(1.0, 1.0);
  filter.reset(object_pose());
  const core::Pose first = steady_step(object_pose());
  expect_same_pose(filter.update(first), first, 1e-12);
  expect_same_pose(filter.predict(), steady_step(first), 1e-12);  // the last change again
}

TEST(MotionFilterTest, ZeroVelocityGainPredictsThePreviousPose) {
  MotionFilter filter(1.0, 0.0);
  filter.reset(object_pose());
  const core::Pose moved = steady_step(object_pose());
  filter.update(moved);
  expect_same_pose(filter.predict(), moved, 1e-12);
}

TEST(MotionFilterTest, LocksOntoASteadyMotion) {
  // Exact measurements of a steady motion: the smoothed filter's lag dies out.
  MotionFilter filter(0.3, 0.1);
  core::Pose truth = object_pose();
  filter.reset(truth);
  for (int i = 0; i < 300; ++i) filter.update(truth = steady_step(truth));
  expect_same_pose(filter.pose(), truth, 1e-5);
  expect_same_pose(filter.predict(), steady_step(truth), 1e-5);
}

TEST(MotionFilterTest, SymmetricVelocityHasNoTurnAboutTheAxis) {
  // A can seen spinning about its own y axis while it moves: the spin, which its keypoints cannot
  // show, stays out of the velocity; the shift and any other turn stay in.
  MotionFilter filter(1.0, 1.0, true);
  core::Pose can = object_pose();
  can.R = core::Pose::from_euler({0.5, 0.0, 0.0}, Eigen::Vector3d::Zero()).R;  // y axis tilted
  filter.reset(can);
  core::Pose spun = can;
  spun.R = can.R * core::Pose::from_euler({0.0, 0.3, 0.0}, Eigen::Vector3d::Zero()).R;
  spun.t.x() += 0.01;
  filter.update(spun);
  const core::Pose predicted = filter.predict();
  EXPECT_LT(core::rotation_angle(predicted.R, spun.R), 1e-9);
  EXPECT_NEAR(predicted.t.x() - spun.t.x(), 0.01, 1e-12);
  // A turn that tilts the axis (about camera x, normal to the can's axis) is kept whole.
  MotionFilter tilting(1.0, 1.0, true);
  tilting.reset(can);
  core::Pose tilted = can;
  tilted.R = core::Pose::from_euler({M_PI / 180, 0.0, 0.0}, Eigen::Vector3d::Zero()).R * can.R;
  tilting.update(tilted);
  EXPECT_NEAR(core::rotation_angle(tilting.predict().R, tilted.R), M_PI / 180, 1e-12);
}

TEST(MotionFilterTest, SmoothsMeasurementNoise) {
  // Measurements off by random 3-degree turns about a steady motion. An alpha-beta filter leaves
  // a noise variance of (2a^2 + 2b - 3ab) / (a (4 - 2a - b)) of the measurements' (0.29 for
  // a = 0.3, b = 0.1), so its mean error should be about sqrt(0.29) = 0.54 of theirs.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0 * M_PI / 180 / std::sqrt(3.0));
  MotionFilter filter(0.3, 0.1);
  core::Pose truth = object_pose();
  filter.reset(truth);
  double raw_error = 0, filtered_error = 0;
  for (int i = 0; i < 300; ++i) {
    truth = steady_step(truth);
    const Eigen::Vector3d turn(noise(rng), noise(rng), noise(rng));
    core::Pose measured = truth;
    measured.R = Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix() * truth.R;
    filter.update(measured);
    if (i < 50) continue;  // past the start-up
    raw_error += core::rotation_angle(measured.R, truth.R);
    filtered_error += core::rotation_angle(filter.pose().R, truth.R);
  }
  EXPECT_NEAR(filtered_error / raw_error, 0.54, 0.08);
}

}  // namespace
}  // namespace sixpack::eval
