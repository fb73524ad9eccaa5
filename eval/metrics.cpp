#include "eval/metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace sixpack::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegrees = 180.0 / 3.14159265358979323846;
constexpr int kSymmetryRotations = 20;

struct Aabb {
  Eigen::Vector3d lo, hi;
};

Aabb camera_aabb(const core::Pose& pose, const Eigen::Vector3d& extents) {
  Aabb box{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
           Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    const Eigen::Vector3d p = pose.apply(0.5 * sign.cwiseProduct(extents));
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

double volume(const Aabb& b) { return (b.hi - b.lo).cwiseMax(0.0).prod(); }

// Mean of value(f) over the frames f with take(f); NaN if none.
template <typename Value, typename Take>
double mean_if(const std::vector<FrameMetrics>& frames, Value value, Take take) {
  double sum = 0.0;
  int64_t n = 0;
  for (const auto& f : frames) {
    if (take(f)) sum += value(f), ++n;
  }
  return n ? sum / n : kNaN;
}

double percent(int64_t count, int64_t total) { return total ? 100.0 * count / total : kNaN; }

}  // namespace

double rotation_error_deg(const core::Pose& predicted, const core::Pose& gt, bool symmetric) {
  if (!symmetric) return kDegrees * core::rotation_angle(predicted.R, gt.R);
  const Eigen::Vector3d a = predicted.R.col(1), b = gt.R.col(1);
  // atan2 of |cross| and dot keeps precision for small angles, unlike acos.
  return kDegrees * std::atan2(a.cross(b).norm(), a.dot(b));
}

double translation_error_cm(const core::Pose& predicted, const core::Pose& gt) {
  return 100.0 * (predicted.t - gt.t).norm();
}

double aabb_iou(const core::Pose& a, const core::Pose& b, const Eigen::Vector3d& extents) {
  const Aabb box_a = camera_aabb(a, extents), box_b = camera_aabb(b, extents);
  const double inter = volume({box_a.lo.cwiseMax(box_b.lo), box_a.hi.cwiseMin(box_b.hi)});
  const double uni = volume(box_a) + volume(box_b) - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double box_iou(const core::Pose& predicted, const core::Pose& gt, const Eigen::Vector3d& extents,
               bool symmetric) {
  core::check((extents.array() > 0.0).all(), "eval: box extents must be positive, got [{}, {}, {}]",
              extents.x(), extents.y(), extents.z());
  if (!symmetric) return aabb_iou(predicted, gt, extents);
  double best = 0.0;
  for (int k = 0; k < kSymmetryRotations; ++k) {
    const double angle = 2.0 * M_PI * k / kSymmetryRotations;
    core::Pose turned = predicted;
    turned.R = predicted.R * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
    best = std::max(best, aabb_iou(turned, gt, extents));
  }
  return best;
}

bool usable_pose(const std::optional<core::Pose>& predicted) {
  return predicted && predicted->R.allFinite() && predicted->t.allFinite();
}

FrameMetrics evaluate_frame(const FrameResult& frame) {
  if (!usable_pose(frame.predicted))
    return {.lost = true, .rotation_deg = kNaN, .translation_cm = kNaN};
  const core::Pose& p = *frame.predicted;
  return {.lost = false,
          .rotation_deg = rotation_error_deg(p, frame.gt, frame.symmetric),
          .translation_cm = translation_error_cm(p, frame.gt),
          .iou = box_iou(p, frame.gt, frame.extents, frame.symmetric)};
}

int64_t held_frames(const std::vector<FrameMetrics>& track) {
  const auto last =
      std::find_if(track.rbegin(), track.rend(), [](const FrameMetrics& f) { return f.iou25(); });
  return std::distance(last, track.rend());
}

void MetricAccumulator::add(const FrameMetrics& metrics) {
  if (sequences_.empty()) sequences_.emplace_back();
  sequences_.back().push_back(metrics);
}

void MetricAccumulator::next_sequence() {
  if (!sequences_.empty() && !sequences_.back().empty()) sequences_.emplace_back();
}

void MetricAccumulator::merge(const MetricAccumulator& other) {
  for (const auto& sequence : other.sequences_) {
    if (sequence.empty()) continue;
    if (!sequences_.empty() && sequences_.back().empty()) sequences_.pop_back();
    sequences_.push_back(sequence);
  }
}

Summary MetricAccumulator::summary() const {
  std::vector<FrameMetrics> all;
  size_t longest = 0;
  for (const auto& sequence : sequences_) {
    all.insert(all.end(), sequence.begin(), sequence.end());
    longest = std::max(longest, sequence.size());
  }
  Summary s;
  s.frames = static_cast<int64_t>(all.size());
  int64_t passed = 0;
  for (const auto& f : all) {
    s.lost += f.lost;
    s.frames_iou25 += f.iou25();
    passed += f.within_5deg_5cm();
  }
  s.percent_5deg_5cm = percent(passed, s.frames);
  s.percent_iou25 = percent(s.frames_iou25, s.frames);
  const auto rotation = [](const FrameMetrics& f) { return f.rotation_deg; };
  const auto translation = [](const FrameMetrics& f) { return f.translation_cm; };
  const auto iou25 = [](const FrameMetrics& f) { return f.iou25(); };
  const auto tracked = [](const FrameMetrics& f) { return !f.lost; };
  s.rotation_deg_iou25 = mean_if(all, rotation, iou25);
  s.translation_cm_iou25 = mean_if(all, translation, iou25);
  s.rotation_deg_all = mean_if(all, rotation, tracked);
  s.translation_cm_all = mean_if(all, translation, tracked);

  // Suffix counts per frame index, summed over sequences: frames at index >= x and their passes.
  std::vector<int64_t> count(longest + 1, 0), pass(longest + 1, 0);
  for (const auto& sequence : sequences_) {
    for (size_t i = 0; i < sequence.size(); ++i) {
      ++count[i];
      pass[i] += sequence[i].within_5deg_5cm();
    }
  }
  s.stability.resize(longest);
  for (size_t x = longest; x-- > 0;) {
    count[x] += count[x + 1];
    pass[x] += pass[x + 1];
    s.stability[x] = percent(pass[x], count[x]);
  }
  return s;
}

nlohmann::json Summary::to_json() const {
  // nlohmann writes NaN as null, which is what a reader should see for "no such frame".
  return {{"frames", frames},
          {"lost", lost},
          {"frames_iou25", frames_iou25},
          {"5deg5cm", percent_5deg_5cm},
          {"iou25", percent_iou25},
          {"rot_err_deg_iou25", rotation_deg_iou25},
          {"trans_err_cm_iou25", translation_cm_iou25},
          {"rot_err_deg_all", rotation_deg_all},
          {"trans_err_cm_all", translation_cm_all},
          {"stability_5deg5cm", stability}};
}

}  // namespace sixpack::eval
