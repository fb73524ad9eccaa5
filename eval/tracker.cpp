#include "eval/tracker.h"

#include <limits>

#include "autograd/variable.h"
#include "core/kabsch.h"

namespace sixpack::eval {

double keypoint_residual(const Keypoints& from, const Keypoints& to, const core::Pose& motion) {
  double total = 0;
  for (int i = 0; i < from.rows(); ++i) {
    total += (motion.apply(from.row(i).transpose()) - to.row(i).transpose()).norm();
  }
  return from.rows() > 0 ? total / static_cast<double>(from.rows()) : 0.0;
}

KeypointTracker::KeypointTracker(const models::SixPackNet<float>& net,
                                 const data::FrameSettings& settings,
                                 const core::Intrinsics& intrinsics, const TrackerOptions& options,
                                 uint64_t seed)
    : net_(net), settings_(settings), intrinsics_(intrinsics), options_(options), rng_(seed) {}

std::optional<KeypointTracker::Detection> KeypointTracker::detect(const cv::Mat& rgb,
                                                                  const cv::Mat& depth,
                                                                  const core::Pose& prior,
                                                                  bool centre_anchor) {
  const auto frame = data::prepare_frame(rgb, depth, intrinsics_, prior, extents_, settings_, rng_);
  if (!frame) return std::nullopt;
  autograd::NoGradGuard no_grad;
  const auto output = net_.forward(*frame);
  const int64_t anchor = centre_anchor || options_.centre_anchor
                             ? output.confidence.value().numel() / 2  // the middle of the G^3 grid
                             : models::most_confident_anchor<float>(output);
  return Detection{models::anchor_keypoints_camera<float>(output, *frame, anchor), prior};
}

std::optional<KeypointTracker::Detection> KeypointTracker::detect_with_search(
    const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& prior) {
  std::optional<Detection> best;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        core::Pose candidate = prior;
        candidate.t += search_step_ * Eigen::Vector3d(dx, dy, dz);
        auto detection = detect(rgb, depth, candidate, false);
        if (!detection) continue;
        const core::Pose motion = core::kabsch(reference_, detection->keypoints);
        const double residual = keypoint_residual(reference_, detection->keypoints, motion);
        if (residual < best_residual) {
          best_residual = residual;
          best = std::move(detection);
        }
      }
    }
  }
  if (best) search_step_ = std::max(10.0 * best_residual, 0.002);
  return best;
}

TrackResult KeypointTracker::init(const cv::Mat& rgb, const cv::Mat& depth,
                                  const core::Pose& initial, const Eigen::Vector3d& extents) {
  extents_ = extents;
  velocity_ = core::Pose::identity();
  pose_ = initial;
  return acquire(rgb, depth, initial, true);
}

TrackResult KeypointTracker::acquire(const cv::Mat& rgb, const cv::Mat& depth,
                                     const core::Pose& start, bool first_frame) {
  // Refinement: move the pose to the keypoint centroid T times; keep the round whose pose lay
  // closest to the centroid it produced (the most self-consistent one).
  core::Pose prior = start;
  double best_gap = std::numeric_limits<double>::infinity();
  need_reference_ = true;
  for (int round = 0; round < options_.init_rounds; ++round) {
    const auto detection = detect(rgb, depth, prior, first_frame && round == 0);
    if (!detection) break;
    const Eigen::Vector3d centroid = detection->keypoints.colwise().mean().transpose();
    const double gap = (centroid - prior.t).norm();
    if (gap < best_gap) {
      best_gap = gap;
      pose_ = prior;
      reference_ = detection->keypoints;
      need_reference_ = false;
    }
    prior.t = centroid;
  }
  if (need_reference_) return TrackResult{pose_, true, Keypoints()};
  reference_pose_ = pose_;
  return TrackResult{pose_, false, reference_};
}

bool KeypointTracker::implausible(const core::Pose& from, const core::Pose& to) const {
  const double angle = core::rotation_angle(from.R, to.R);
  const double shift = (to.t - from.t).norm();  // of the object's centre
  return (options_.max_step_translation > 0 && shift > options_.max_step_translation) ||
         (options_.max_step_rotation > 0 && angle > options_.max_step_rotation);
}

TrackResult KeypointTracker::extrapolate(const core::Pose& predicted) {
  // One lost frame continues the motion; after that the pose holds, so an object that stays
  // hidden is searched for where it was last seen instead of drifting away.
  pose_ = predicted;
  velocity_ = core::Pose::identity();
  need_reference_ = true;
  return TrackResult{pose_, true, Keypoints()};
}

TrackResult KeypointTracker::track(const cv::Mat& rgb, const cv::Mat& depth) {
  const core::Pose predicted = options_.temporal ? velocity_ * pose_ : pose_;
  std::optional<Detection> detection = options_.candidate_search && !need_reference_
                                           ? detect_with_search(rgb, depth, predicted)
                                           : detect(rgb, depth, predicted, false);
  if (!detection) return extrapolate(predicted);
  // Seen again after a lost stretch: re-centre on the object as at the first frame.
  if (need_reference_) return acquire(rgb, depth, predicted, false);
  // Keypoints move with the object: current = motion * reference (camera frame).
  const core::Pose motion = core::kabsch(reference_, detection->keypoints);
  const core::Pose previous = pose_;
  pose_ = motion * reference_pose_;
  if (!pose_.R.allFinite() || !pose_.t.allFinite()) return extrapolate(predicted);
  velocity_ = pose_ * previous.inverse();
  if (implausible(previous, pose_)) {
    pose_ = predicted;
    velocity_ = core::Pose::identity();
    reference_ = detection->keypoints;
    reference_pose_ = pose_;
    return TrackResult{pose_, false, detection->keypoints};
  }
  if (!options_.fixed_reference) {
    reference_ = detection->keypoints;
    reference_pose_ = pose_;
  }
  return TrackResult{pose_, false, detection->keypoints};
}

}  // namespace sixpack::eval
