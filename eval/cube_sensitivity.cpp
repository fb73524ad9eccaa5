#include "eval/cube_sensitivity.h"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/kabsch.h"
#include "eval/metrics.h"

namespace sixpack::eval {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The turn from `from` to `to` as a rotation vector (camera axes, radians). For a body symmetric
// about y only the swing of its y axis can be seen, so that is all the vector holds.
Eigen::Vector3d turn_vector(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to,
                            bool symmetric) {
  if (symmetric) {
    const Eigen::Vector3d a = from.col(1), b = to.col(1);
    const Eigen::Vector3d axis = a.cross(b);
    const double n = axis.norm();
    return n < 1e-12 ? Eigen::Vector3d::Zero()
                     : Eigen::Vector3d(axis / n * std::atan2(n, a.dot(b)));
  }
  const Eigen::AngleAxisd turn(to * from.transpose());
  return turn.axis() * turn.angle();
}

// A slope as the tables print it: tiny negative values would show as "-0.00".
double printed_slope(double slope) { return std::abs(slope) < 0.005 ? 0.0 : slope; }

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = {normal(rng), normal(rng), normal(rng)};
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// Least-squares slope of a response on a push (sum r.p / sum p.p), so pushes the response
// cannot show (a turn about a symmetry axis) weigh nothing.
struct Slope {
  double along = 0, squared = 0;
  void add(const Eigen::Vector3d& push, const Eigen::Vector3d& response) {
    along += response.dot(push);
    squared += push.squaredNorm();
  }
  double value() const { return squared > 0 ? along / squared : 0; }
};

// Mean errors of measured poses.
struct Errors {
  double rotation = 0, translation = 0;
  int samples = 0;
  void add(const core::Pose& measured, const core::Pose& gt, bool symmetric) {
    rotation += rotation_error_deg(measured, gt, symmetric);
    translation += (measured.t - gt.t).norm() * 100;
    ++samples;
  }
  double mean_rotation() const { return rotation / std::max(1, samples); }
  double mean_translation() const { return translation / std::max(1, samples); }
};

// One row of the cube probe. Follow is the slope of the measured pose's error on the cube's
// perturbation.
struct Row {
  bool shift = false;
  double size = 0;  // degrees or cm
  Slope follow{};
  Errors errors{};

  // The GT pose's cube turned about `direction` by `size` degrees, or moved along it `size` cm.
  core::Pose cube(const core::Pose& gt, const Eigen::Vector3d& direction) const {
    core::Pose c = gt;
    if (shift) {
      c.t += direction * size / 100;
    } else {
      c.R = Eigen::AngleAxisd(size * kDegree, direction).toRotationMatrix() * gt.R;
    }
    return c;
  }

  void add(const core::Pose& gt, const core::Pose& cube, const core::Pose& measured,
           bool symmetric) {
    if (size > 0) {  // size 0 has nothing to follow: it measures the sampling noise
      follow.add(
          shift ? Eigen::Vector3d(cube.t - gt.t) : turn_vector(gt.R, cube.R, symmetric),
          shift ? Eigen::Vector3d(measured.t - gt.t) : turn_vector(gt.R, measured.R, symmetric));
    }
    errors.add(measured, gt, symmetric);
  }

  SensitivityRow finish() const {
    return {.shift = shift,
            .size = size,
            .follow = follow.value(),
            .rotation_error_deg = errors.mean_rotation(),
            .translation_error_cm = errors.mean_translation(),
            .samples = errors.samples};
  }
};

// One row of the view-change probe.
struct ViewRow {
  int apart = 0;
  Slope share{};
  Errors errors{};
  double turn = 0;  // sum of true turns, degrees

  void add(const core::Pose& start, const core::Pose& gt, const core::Pose& measured,
           bool symmetric) {
    const Eigen::Vector3d truth = turn_vector(start.R, gt.R, symmetric);
    share.add(truth, turn_vector(start.R, measured.R, symmetric));
    turn += truth.norm() / kDegree;
    errors.add(measured, gt, symmetric);
  }

  ViewChangeRow finish() const {
    return {.frames_apart = apart,
            .object_turn_deg = turn / std::max(1, errors.samples),
            .measured_share = share.value(),
            .rotation_error_deg = errors.mean_rotation(),
            .translation_error_cm = errors.mean_translation(),
            .samples = errors.samples};
  }
};

// Reference keypoints (object frame) of a view, seen with the cube at its GT pose.
std::optional<Keypoints> reference_at_gt(const KeypointDetector& detector, const GtView& view) {
  const auto keypoints = detector(view.rgb, view.depth, view.pose, view.extents, false);
  if (!keypoints) return std::nullopt;
  return object_keypoints(*keypoints, view.pose);
}

// Each accumulator's finished row.
template <typename Accumulator>
auto finished(const std::vector<Accumulator>& rows) {
  std::vector<decltype(rows.front().finish())> out;
  out.reserve(rows.size());
  for (const Accumulator& row : rows) out.push_back(row.finish());
  return out;
}

}  // namespace

std::vector<SensitivityRow> cube_sensitivity(const KeypointDetector& detector,
                                             const std::vector<GtView>& views,
                                             const CubeProbe& probe) {
  std::vector<Row> rows;
  for (const double degrees : probe.turns_deg) rows.push_back({.shift = false, .size = degrees});
  for (const double cm : probe.shifts_cm) rows.push_back({.shift = true, .size = cm});
  std::mt19937_64 rng(probe.seed);
  for (const GtView& view : views) {
    const std::optional<Keypoints> reference = reference_at_gt(detector, view);
    if (!reference) continue;
    for (Row& row : rows) {
      for (int d = 0; d < probe.directions; ++d) {
        const core::Pose cube = row.cube(view.pose, random_unit(rng));
        const auto keypoints = detector(view.rgb, view.depth, cube, view.extents, false);
        if (keypoints)
          row.add(view.pose, cube, core::kabsch(*reference, *keypoints), probe.symmetric);
      }
    }
  }
  return finished(rows);
}

std::string format_sensitivity(const std::vector<SensitivityRow>& rows) {
  std::string out =
      "| cube | follow | rotation error (°) | translation error (cm) | samples |\n"
      "|---|---|---|---|---|\n";
  for (const SensitivityRow& r : rows) {
    out += fmt::format("| {} {:g} {} | {:.2f} | {:.2f} | {:.2f} | {} |\n",
                       r.shift ? "shifted" : "turned", r.size, r.shift ? "cm" : "°",
                       printed_slope(r.follow), r.rotation_error_deg, r.translation_error_cm,
                       r.samples);
  }
  return out;
}

std::vector<ViewChangeRow> view_change(const KeypointDetector& detector,
                                       const std::vector<GtView>& starts, const LaterView& later,
                                       const ViewChangeProbe& probe) {
  std::vector<ViewRow> rows;
  for (const int apart : probe.frames_apart) rows.push_back({.apart = apart});
  for (const GtView& start : starts) {
    const std::optional<Keypoints> reference = reference_at_gt(detector, start);
    if (!reference) continue;
    for (ViewRow& row : rows) {
      const std::optional<GtView> view = later(start, row.apart);
      if (!view) continue;
      const auto keypoints = detector(view->rgb, view->depth, view->pose, view->extents, false);
      if (keypoints) {
        row.add(start.pose, view->pose, core::kabsch(*reference, *keypoints), probe.symmetric);
      }
    }
  }
  return finished(rows);
}

std::string format_view_change(const std::vector<ViewChangeRow>& rows) {
  std::string out =
      "| views apart | object turned (°) | turn measured | rotation error (°) | translation error "
      "(cm) | samples |\n"
      "|---|---|---|---|---|---|\n";
  for (const ViewChangeRow& r : rows) {
    out += fmt::format("| {} frame{} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} |\n", r.frames_apart,
                       r.frames_apart == 1 ? "" : "s", r.object_turn_deg,
                       printed_slope(r.measured_share), r.rotation_error_deg,
                       r.translation_error_cm, r.samples);
  }
  return out;
}

}  // namespace sixpack::eval
