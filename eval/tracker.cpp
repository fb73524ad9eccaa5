#include "eval/tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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

Keypoints object_keypoints(const Keypoints& camera, const core::Pose& pose) {
  // x_o = R^T (x_c - t), row-wise: [K, 3] * R.
  return (camera.rowwise() - pose.t.transpose()) * pose.R;
}

void MotionFilter::reset(const core::Pose& pose) {
  pose_ = pose;
  velocity_ = core::Pose::identity();
}

core::Pose MotionFilter::predict() const {
  return core::Pose{velocity_.R * pose_.R, pose_.t + velocity_.t};
}

const core::Pose& MotionFilter::update(const core::Pose& measured) {
  // x = x_pred + alpha r, v = v + beta r, with the residual r = measured - x_pred taken on SE(3).
  const core::Pose change{measured.R * pose_.R.transpose(), measured.t - pose_.t};
  pose_ = core::interpolate(predict(), measured, alpha_);
  velocity_ = core::interpolate(velocity_, change, beta_);
  if (symmetric_) velocity_.R = core::without_twist(velocity_.R, pose_.R.col(1));
  return pose_;
}

std::string describe(const TrackerOptions& o) {
  return fmt::format(
      "velocity gain {} (the paper's constant velocity: 1), measurement gain {}, reference "
      "keypoints renewed after {}° of view change (0: every frame), {} points per frame ({} "
      "sampling), T = {} refinement rounds{}, inter-frame steps beyond {:g} cm or {:g} rad "
      "rejected (0: no gate){}",
      o.velocity_gain, o.measurement_gain, o.keyframe_degrees,
      o.num_points > 0 ? std::to_string(o.num_points) : "the model's",
      o.stratified ? "systematic" : "random", o.init_rounds,
      o.init_centre_every_round ? " (centre anchor in each)" : "", o.max_step_translation * 100,
      o.max_step_rotation, o.candidate_search ? ", 27-candidate search" : "");
}

double view_change_degrees(const core::Pose& a, const core::Pose& b) {
  const double cosine = a.t.normalized().dot(b.t.normalized());
  const double ray = std::acos(std::clamp(cosine, -1.0, 1.0));
  return (core::rotation_angle(a.R, b.R) + ray) * 180.0 / std::numbers::pi;
}

KeypointDetector network_detector(const models::SixPackNet<float>& net,
                                  const data::FrameSettings& settings,
                                  const core::Intrinsics& intrinsics, uint64_t seed) {
  return [&net, settings, intrinsics, rng = std::mt19937_64(seed)](
             const cv::Mat& rgb, const cv::Mat& depth, const core::Pose& prior,
             const Eigen::Vector3d& extents,
             bool centre_anchor) mutable -> std::optional<Keypoints> {
    const auto frame = data::prepare_frame(rgb, depth, intrinsics, prior, extents, settings, rng);
    if (!frame) return std::nullopt;
    autograd::NoGradGuard no_grad;
    const auto output = net.forward(*frame);
    const int64_t anchor = centre_anchor ? output.confidence.value().numel() / 2  // grid middle
                                         : models::most_confident_anchor<float>(output);
    return models::anchor_keypoints_camera<float>(output, *frame, anchor);
  };
}

data::FrameSettings tracking_settings(data::FrameSettings settings, const TrackerOptions& options) {
  if (options.num_points > 0) settings.num_points = options.num_points;
  settings.stratified = options.stratified;
  return settings;
}

KeypointTracker::KeypointTracker(const models::SixPackNet<float>& net,
                                 const data::FrameSettings& settings,
                                 const core::Intrinsics& intrinsics, const TrackerOptions& options,
                                 uint64_t seed)
    : KeypointTracker(network_detector(net, tracking_settings(settings, options), intrinsics, seed),
                      options) {}

KeypointTracker::KeypointTracker(KeypointDetector detector, const TrackerOptions& options)
    : detector_(std::move(detector)),
      options_(options),
      filter_(options.temporal ? options.measurement_gain : 1.0,
              options.temporal ? options.velocity_gain : 0.0, options.symmetric) {}

std::optional<Keypoints> KeypointTracker::detect(const cv::Mat& rgb, const cv::Mat& depth,
                                                 const core::Pose& prior, bool centre_anchor) {
  return detector_(rgb, depth, prior, extents_, centre_anchor || options_.centre_anchor);
}

std::optional<Keypoints> KeypointTracker::detect_with_search(const cv::Mat& rgb,
                                                             const cv::Mat& depth,
                                                             const core::Pose& prior) {
  std::optional<Keypoints> best;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        core::Pose candidate = prior;
        candidate.t += search_step_ * Eigen::Vector3d(dx, dy, dz);
        auto detection = detect(rgb, depth, candidate, false);
        if (!detection) continue;
        const core::Pose pose = core::kabsch(reference_, *detection);
        const double residual = keypoint_residual(reference_, *detection, pose);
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
  filter_.reset(initial);
  return acquire(rgb, depth, initial, true);
}

Refinement refine_to_centroid(const core::Pose& start, int rounds,
                              const KeypointSource& keypoints_at) {
  // Keep the round whose pose lay closest to the centroid it produced (the most self-consistent
  // one).
  core::Pose prior = start;
  Refinement best{start, Keypoints()};
  double best_gap = std::numeric_limits<double>::infinity();
  for (int round = 0; round < rounds; ++round) {
    auto keypoints = keypoints_at(prior, round);
    if (!keypoints) break;
    const Eigen::Vector3d centroid = keypoints->colwise().mean().transpose();
    const double gap = (centroid - prior.t).norm();
    if (gap < best_gap) {
      best_gap = gap;
      best = Refinement{prior, std::move(*keypoints)};
    }
    prior.t = centroid;
  }
  return best;
}

TrackResult KeypointTracker::acquire(const cv::Mat& rgb, const cv::Mat& depth,
                                     const core::Pose& start, bool first_frame) {
  const Refinement refined = refine_to_centroid(
      start, options_.init_rounds,
      [&](const core::Pose& prior, int round) -> std::optional<Keypoints> {
        const bool centre = first_frame && (round == 0 || options_.init_centre_every_round);
        return detect(rgb, depth, prior, centre);
      });
  need_reference_ = refined.keypoints.rows() == 0;
  if (need_reference_) return TrackResult{filter_.pose(), true, Keypoints()};
  filter_.reset(refined.pose);
  renew_reference(refined.keypoints, refined.pose);
  return TrackResult{refined.pose, false, refined.keypoints};
}

void KeypointTracker::renew_reference(const Keypoints& keypoints, const core::Pose& pose) {
  reference_ = object_keypoints(keypoints, pose);
  reference_pose_ = pose;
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
  filter_.reset(predicted);
  need_reference_ = true;
  return TrackResult{predicted, true, Keypoints()};
}

TrackResult KeypointTracker::track(const cv::Mat& rgb, const cv::Mat& depth) {
  const core::Pose predicted = filter_.predict();
  // The cube's axes turn only part of the way from the reference's pose; at 1 they are the
  // prediction's exactly (interpolating would round them).
  core::Pose cube = predicted;
  if (options_.cube_turn < 1 && !need_reference_) {
    cube.R = core::interpolate(reference_pose_, predicted, options_.cube_turn).R;
  }
  std::optional<Keypoints> detection = options_.candidate_search && !need_reference_
                                           ? detect_with_search(rgb, depth, cube)
                                           : detect(rgb, depth, cube, false);
  if (!detection) return extrapolate(predicted);
  // Seen again after a lost stretch: re-centre on the object as at the first frame.
  if (need_reference_) return acquire(rgb, depth, predicted, false);
  // Keypoints move with the object: current = pose * reference (object frame).
  const core::Pose measured = core::kabsch(reference_, *detection);
  if (!measured.R.allFinite() || !measured.t.allFinite()) return extrapolate(predicted);
  if (implausible(filter_.pose(), measured)) {
    filter_.reset(predicted);
    renew_reference(*detection, predicted);
    return TrackResult{predicted, false, *detection};
  }
  const core::Pose& pose = filter_.update(measured);
  // The next pose is measured against keypoints that show the object at `measured`: the chain
  // of measurements stays whole, the filter only smooths what is reported and predicted.
  if (view_change_degrees(reference_pose_, measured) >= options_.keyframe_degrees) {
    renew_reference(*detection, measured);
  }
  return TrackResult{pose, false, *detection};
}

}  // namespace sixpack::eval
