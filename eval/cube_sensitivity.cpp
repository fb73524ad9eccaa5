#include "eval/cube_sensitivity.h"

#include <fmt/core.h>

#include <Eigen/Geometry>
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

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = {normal(rng), normal(rng), normal(rng)};
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// One row's measurements. Follow is the least-squares slope of the error on the perturbation
// (sum e.p / sum p.p), so perturbations the error cannot show (a turn about a symmetry axis)
// weigh nothing.
struct Row {
  bool shift = false;
  double size = 0;  // degrees or cm
  double error_along = 0, perturbation_squared = 0, rotation = 0, translation = 0;
  int samples = 0;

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
      const Eigen::Vector3d pushed =
          shift ? Eigen::Vector3d(cube.t - gt.t) : turn_vector(gt.R, cube.R, symmetric);
      const Eigen::Vector3d error =
          shift ? Eigen::Vector3d(measured.t - gt.t) : turn_vector(gt.R, measured.R, symmetric);
      error_along += error.dot(pushed);
      perturbation_squared += pushed.squaredNorm();
    }
    rotation += rotation_error_deg(measured, gt, symmetric);
    translation += (measured.t - gt.t).norm() * 100;
    ++samples;
  }

  SensitivityRow finish() const {
    const double n = std::max(1, samples);
    return {.shift = shift,
            .size = size,
            .follow = perturbation_squared > 0 ? error_along / perturbation_squared : 0,
            .rotation_error_deg = rotation / n,
            .translation_error_cm = translation / n,
            .samples = samples};
  }
};

}  // namespace

std::vector<SensitivityRow> cube_sensitivity(const KeypointDetector& detector,
                                             const std::vector<GtView>& views,
                                             const CubeProbe& probe) {
  std::vector<Row> rows;
  for (const double degrees : probe.turns_deg) rows.push_back({.shift = false, .size = degrees});
  for (const double cm : probe.shifts_cm) rows.push_back({.shift = true, .size = cm});
  std::mt19937_64 rng(probe.seed);
  for (const GtView& view : views) {
    const auto first = detector(view.rgb, view.depth, view.pose, view.extents, false);
    if (!first) continue;
    const Keypoints reference = object_keypoints(*first, view.pose);
    for (Row& row : rows) {
      for (int d = 0; d < probe.directions; ++d) {
        const core::Pose cube = row.cube(view.pose, random_unit(rng));
        const auto keypoints = detector(view.rgb, view.depth, cube, view.extents, false);
        if (keypoints)
          row.add(view.pose, cube, core::kabsch(reference, *keypoints), probe.symmetric);
      }
    }
  }
  std::vector<SensitivityRow> out;
  out.reserve(rows.size());
  for (const Row& row : rows) out.push_back(row.finish());
  return out;
}

std::string format_sensitivity(const std::vector<SensitivityRow>& rows) {
  std::string out =
      "| cube | follow | rotation error (°) | translation error (cm) | samples |\n"
      "|---|---|---|---|---|\n";
  for (const SensitivityRow& r : rows) {
    out += fmt::format("| {} {:g} {} | {:.2f} | {:.2f} | {:.2f} | {} |\n",
                       r.shift ? "shifted" : "turned", r.size, r.shift ? "cm" : "°", r.follow,
                       r.rotation_error_deg, r.translation_error_cm, r.samples);
  }
  return out;
}

}  // namespace sixpack::eval
