#pragma once
// How much a keypoint detector's output follows its search cube instead of the object. The
// tracker places the cube at its last estimate, so keypoints that follow the cube turn an error
// of the estimate into an error of the next measurement: with `follow` near 1 a wrong pose holds
// itself. For each GT view: reference keypoints with the cube at the GT pose; then the cube
// turned (or shifted) by a known amount, keypoints again, and the pose measured from them by
// Kabsch against the reference, as the tracker measures it.
// A second probe asks the opposite question: do the keypoints turn with the object when the
// view changes? The cube at GT in two frames of a track; the later frame's pose measured
// against the earlier frame's keypoints. Keypoints that keep to the view measure no turn.
#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/se3.h"
#include "eval/tracker.h"

namespace sixpack::eval {

struct GtView {
  cv::Mat rgb, depth;  // CV_8UC3 RGB, CV_32F metres
  core::Pose pose;     // camera from object
  Eigen::Vector3d extents = Eigen::Vector3d::Ones();
  int track = 0;  // which instance of which sequence (for the view-change probe)
  int frame = 0;
};

struct CubeProbe {
  std::vector<double> turns_deg = {0, 5, 10, 18, 30, 60, 90};  // cube turned about its centre
  std::vector<double> shifts_cm = {1, 2, 4};                   // cube moved
  int directions = 4;      // random axes (turns) and directions (shifts) per view and size
  bool symmetric = false;  // rotation error as the angle between y axes (bottle, bowl, can)
  uint64_t seed = 7;
};

struct SensitivityRow {
  bool shift = false;  // false: a turn of `size` degrees; true: a shift of `size` cm
  double size = 0;
  // The measured pose's error along the cube's perturbation, as a fraction of it: 0 = the
  // keypoints ignore where the cube is, 1 = they move with it. 0 for size 0.
  double follow = 0;
  double rotation_error_deg = 0;    // mean, of the measured pose
  double translation_error_cm = 0;  // mean
  int samples = 0;                  // measurements (views where the cube held enough points)
};

// One row per entry of probe.turns_deg, then of probe.shifts_cm. The size-0 turn measures the
// detector's sampling noise alone (the same cube, new points).
std::vector<SensitivityRow> cube_sensitivity(const KeypointDetector& detector,
                                             const std::vector<GtView>& views,
                                             const CubeProbe& probe);

// A markdown table of the rows.
std::string format_sensitivity(const std::vector<SensitivityRow>& rows);

struct ViewChangeProbe {
  std::vector<int> frames_apart = {1, 5, 15, 30, 60};
  bool symmetric = false;  // turns as the swing of the y axis (bottle, bowl, can)
};

struct ViewChangeRow {
  int frames_apart = 0;
  double object_turn_deg = 0;  // mean true turn of the object between the two views
  // Least-squares slope of the measured turn on the true one: 1 = the keypoints turn with the
  // object, 0 = they keep to the view (the tracker then measures no motion).
  double measured_share = 0;
  double rotation_error_deg = 0;    // mean, of the later view's measured pose
  double translation_error_cm = 0;  // mean
  int samples = 0;                  // pairs where both cubes held enough points
};

// The view `frames_apart` frames after `start` in the same track; nullopt past its end.
using LaterView = std::function<std::optional<GtView>(const GtView& start, int frames_apart)>;

// One row per entry of probe.frames_apart, over pairs (start, later(start, apart)).
std::vector<ViewChangeRow> view_change(const KeypointDetector& detector,
                                       const std::vector<GtView>& starts, const LaterView& later,
                                       const ViewChangeProbe& probe);

// A markdown table of the rows.
std::string format_view_change(const std::vector<ViewChangeRow>& rows);

}  // namespace sixpack::eval
