#pragma once
// The 6-PACK tracker (paper, Model section): refine the given initial pose by moving it to the
// keypoint centroid T times, then per frame place the anchor cube at a constant-velocity
// prediction, generate keypoints and get the inter-frame motion from the previous and current
// keypoints by Kabsch. Also usable as a library: init(frame, pose, extents) / track(frame).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string>

#include "core/camera.h"
#include "core/se3.h"
#include "data/frame_preparation.h"
#include "models/sixpack_net.h"

namespace sixpack::eval {

using Keypoints = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // [K, 3], camera metres

// An alpha-beta filter on object poses (camera from object): it predicts with a smoothed
// velocity and moves the prediction a fraction `alpha` of the way to each measurement; `beta` is
// the fraction of each measured change's surprise taken into the velocity. The velocity is
// object-centred: a turn about the object's centre and a shift of the centre, so smoothing one
// does not move the other through the lever arm of a camera-frame motion. For a body symmetric
// about its y axis the velocity drops the turn about that axis, which keypoints cannot see.
// alpha = beta = 1 is the paper's constant-velocity model (the output is the measurement, the
// velocity the last change); alpha = 1, beta = 0 keeps the previous pose as the prediction.
class MotionFilter {
 public:
  MotionFilter(double alpha, double beta, bool symmetric = false)
      : alpha_(alpha), beta_(beta), symmetric_(symmetric) {}
  void reset(const core::Pose& pose);  // at rest at `pose`
  core::Pose predict() const;
  const core::Pose& update(const core::Pose& measured);  // the filtered pose
  const core::Pose& pose() const { return pose_; }

 private:
  double alpha_, beta_;
  bool symmetric_;
  core::Pose pose_;
  core::Pose velocity_;  // R: turn per frame (camera axes, about the centre); t: centre shift
};

struct TrackerOptions {
  bool temporal = true;    // motion-filter prediction; off: previous pose as prior, no smoothing
  bool symmetric = false;  // the object is symmetric about its y axis (bottle, bowl, can)
  // Gains of the temporal MotionFilter; 1 and 1 are the paper's constant velocity. The last
  // change alone is mostly keypoint noise, so the velocity is smoothed; smoothing the pose itself
  // (measurement gain < 1) only lagged (docs/experiments.md, "Temporal prediction").
  double measurement_gain = 1.0;
  double velocity_gain = 0.05;
  // The released code's 27 translation candidates per frame: off, since it gained nothing on the
  // validation sequences at 27 network passes a frame (docs/experiments.md, "Translation
  // candidates").
  bool candidate_search = false;
  // The keypoints the next frame is matched against are renewed once the view has changed by
  // more than this since they were seen: 0 renews every frame (the paper's consecutive frames),
  // 360 never (the released code's frame-0 reference), in between a keyframe chain (10: chosen on
  // the validation sequences; docs/experiments.md, "Reference keypoints").
  double keyframe_degrees = 10.0;
  // How far the search cube's axes turn from the reference's pose towards the prediction: 1 is
  // the paper's cube at the prediction; below 1 an error of the last estimate turns the cube
  // (which the keypoints partly follow) only that fraction, and at 0 the axes change only when
  // the reference is renewed. The cube's centre always follows the prediction.
  double cube_turn = 1.0;
  int init_rounds = 10;  // T of the initial refinement
  // The first frame's refinement takes the centre anchor's keypoints in every round, as the
  // released tracker does; off, in the first round only (later rounds the most confident's).
  bool init_centre_every_round = false;
  // Points sampled in the search cube per frame; 0: as many as the model was trained with.
  // Pooling averages over points, so more points lower the keypoints' sampling noise.
  int num_points = 0;
  // Systematic point sampling (data::FrameSettings::stratified): the points cover the object
  // evenly, so the pooled features vary less from frame to frame; chosen on the validation
  // sequences (docs/experiments.md, "Points per frame and their sampling").
  bool stratified = true;
  // Keypoints of the most confident anchor (the paper), or always of the cube's centre anchor
  // (the one training supervises most, since training priors are near the GT centre).
  bool centre_anchor = false;
  // An inter-frame motion beyond these is taken as a keypoint failure, not as motion: the pose
  // keeps the prediction and the keypoints are re-referenced (0 disables the gate).
  double max_step_translation = 0.1;  // metres
  double max_step_rotation = 0.6;     // radians
};

struct TrackResult {
  core::Pose pose;
  bool lost = false;  // too few depth points in the search volume: pose extrapolated
  Keypoints keypoints;
};

// Keypoints ([K, 3], camera metres) of a frame with the search cube at `prior` around a box of
// `extents`: of the most confident anchor, or of the cube's centre anchor when `centre_anchor`.
// nullopt when the cube holds too few points.
using KeypointDetector = std::function<std::optional<Keypoints>(
    const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& prior,
    const Eigen::Vector3d& extents, bool centre_anchor)>;

// The network's detector: frames prepared with `settings` (points sampled from `seed`).
KeypointDetector network_detector(const models::SixPackNet<float>& net,
                                  const data::FrameSettings& settings,
                                  const core::Intrinsics& intrinsics, uint64_t seed);

// A model's frame settings as the tracker with `options` prepares frames (points per frame,
// sampling).
data::FrameSettings tracking_settings(data::FrameSettings settings, const TrackerOptions& options);

class KeypointTracker {
 public:
  // The network's keypoints, points per frame and sampling as the options say.
  KeypointTracker(const models::SixPackNet<float>& net, const data::FrameSettings& settings,
                  const core::Intrinsics& intrinsics, const TrackerOptions& options, uint64_t seed);
  // Any detector's keypoints (tests, other keypoint sources).
  KeypointTracker(KeypointDetector detector, const TrackerOptions& options);

  // rgb: CV_8UC3 RGB, depth: CV_32F metres. Never throws for lack of data; never returns NaN.
  TrackResult init(const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& initial,
                   const Eigen::Vector3d& extents);
  TrackResult track(const cv::Mat& rgb, const cv::Mat& depth);

 private:
  // Keypoints of the frame with the search cube at `prior`: of the most confident anchor, or of
  // the centre anchor (first frame, as the released code). nullopt when the cube is empty.
  std::optional<Keypoints> detect(const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& prior,
                                  bool centre_anchor);
  // Best of 27 translation candidates around `prior` by Kabsch residual to the reference.
  std::optional<Keypoints> detect_with_search(const cv::Mat& rgb, const cv::Mat& depth,
                                              const core::Pose& prior);
  // refine_to_centroid from `start` with this frame's keypoints; sets the reference.
  TrackResult acquire(const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& start,
                      bool first_frame);
  TrackResult extrapolate(const core::Pose& predicted);
  // The reference becomes these camera keypoints, seen at `pose`, in the object's frame.
  void renew_reference(const Keypoints& keypoints, const core::Pose& pose);
  bool implausible(const core::Pose& from, const core::Pose& to) const;

  KeypointDetector detector_;
  TrackerOptions options_;
  Eigen::Vector3d extents_ = Eigen::Vector3d::Ones();

  MotionFilter filter_;         // last estimate and velocity
  core::Pose reference_pose_;   // pose at the last renewal of reference_
  Keypoints reference_;         // object-frame keypoints matched against the next frame's
  double search_step_ = 0.01;   // candidate offset, metres (10 x last keypoint residual)
  bool need_reference_ = true;  // after a lost stretch: re-acquire before estimating motion
};

// The paper's initial refinement: T = `rounds` times generate keypoints with the cube at the
// pose and move the pose to their centroid (stopping early when nothing is seen); the result is
// the round's pose that lay closest to its keypoints' centroid, with those keypoints (none:
// nothing was seen).
struct Refinement {
  core::Pose pose;
  Keypoints keypoints;
};
// Keypoints generated with the search cube at `prior` in refinement round `round`; nullopt when
// the cube is empty.
using KeypointSource = std::function<std::optional<Keypoints>(const core::Pose& prior, int round)>;
Refinement refine_to_centroid(const core::Pose& start, int rounds,
                              const KeypointSource& keypoints_at);

// One line naming the options a report's "ours" ran with.
std::string describe(const TrackerOptions& options);

// How much the camera's view of an object changed between two of its poses, degrees: the
// object's turn plus the turn of the viewing ray to its centre.
double view_change_degrees(const core::Pose& a, const core::Pose& b);

// Object-frame keypoints of camera keypoints seen at `pose` (camera from object).
Keypoints object_keypoints(const Keypoints& camera, const core::Pose& pose);

// Mean distance between corresponding keypoints after applying `motion` to `from`.
double keypoint_residual(const Keypoints& from, const Keypoints& to, const core::Pose& motion);

}  // namespace sixpack::eval
