#pragma once
// The NOCS / 6-PACK benchmark metrics: 5°5cm, IoU25, mean rotation / translation errors, lost
// frames and the stability curve (paper Fig. 5). Poses are camera from object (core::Pose),
// extents are the tight GT box sides in the object frame (box centred at the origin), metres.
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "core/se3.h"

namespace sixpack::eval {

// One evaluated GT frame. `predicted` is empty when the tracker lost the object or gave no pose:
// such a frame still counts, as a failure. A pose with non-finite entries counts as lost too.
struct FrameResult {
  std::optional<core::Pose> predicted;
  core::Pose gt;
  Eigen::Vector3d extents = Eigen::Vector3d::Ones();
  bool symmetric = false;  // symmetric about the object's y axis (bottle, bowl, can)
};

// Rotation error, degrees: geodesic angle; for symmetric objects the angle between the two
// y axes R * e_y (rotation about y is not observable).
double rotation_error_deg(const core::Pose& predicted, const core::Pose& gt, bool symmetric);
// ||t_pred - t_gt||, centimetres.
double translation_error_cm(const core::Pose& predicted, const core::Pose& gt);
// 3D IoU as the benchmark computes it: the 8 corners of the GT-size box under each pose, their
// axis-aligned bounding boxes in camera coordinates, IoU of the two AABBs.
double aabb_iou(const core::Pose& a, const core::Pose& b, const Eigen::Vector3d& extents);
// aabb_iou of predicted vs GT; for symmetric objects the maximum over the predicted pose turned
// about its own y axis by 2*pi*k/20, k = 0..19. Extents must be positive (else core::Error).
double box_iou(const core::Pose& predicted, const core::Pose& gt, const Eigen::Vector3d& extents,
               bool symmetric);

struct FrameMetrics {
  bool lost = false;
  double rotation_deg = 0.0;    // NaN when lost
  double translation_cm = 0.0;  // NaN when lost
  double iou = 0.0;             // 0 when lost

  bool within_5deg_5cm() const { return !lost && rotation_deg < 5.0 && translation_cm < 5.0; }
  bool iou25() const { return iou > 0.25; }
};

// Whether `predicted` is scored as a pose: given, with finite entries (else the frame is lost).
bool usable_pose(const std::optional<core::Pose>& predicted);

FrameMetrics evaluate_frame(const FrameResult& frame);

struct Summary {
  int64_t frames = 0;  // every GT frame, lost ones included
  int64_t lost = 0;
  int64_t frames_iou25 = 0;
  double percent_5deg_5cm = 0.0;  // percentages of `frames`
  double percent_iou25 = 0.0;
  // Means, NaN when no frame qualifies: over frames with IoU > 0.25 (the benchmark's R_err,
  // T_err) and over all frames with a prediction.
  double rotation_deg_iou25 = 0.0, translation_cm_iou25 = 0.0;
  double rotation_deg_all = 0.0, translation_cm_all = 0.0;
  // stability[x] = 5°5cm percentage over the frames of index >= x within their sequence, pooled
  // over sequences; its size is the longest sequence.
  std::vector<double> stability;

  nlohmann::json to_json() const;  // NaN becomes null
};

// Frames a track held the object: up to and including its last frame with IoU > 25 % (0 when
// none passes). A track that ran away and never came back holds fewer frames than it has.
int64_t held_frames(const std::vector<FrameMetrics>& track);

// Collects per-frame metrics, grouped into sequences (the stability curve indexes frames within a
// sequence). Merging keeps every frame, so a merged summary equals one computed over all frames.
class MetricAccumulator {
 public:
  void add(const FrameResult& frame) { add(evaluate_frame(frame)); }
  void add(const FrameMetrics& metrics);
  // Starts a new sequence: the next frame gets index 0.
  void next_sequence();
  // Appends other's sequences as sequences of their own.
  void merge(const MetricAccumulator& other);
  Summary summary() const;
  const std::vector<std::vector<FrameMetrics>>& sequences() const { return sequences_; }

 private:
  std::vector<std::vector<FrameMetrics>> sequences_;
};

}  // namespace sixpack::eval
