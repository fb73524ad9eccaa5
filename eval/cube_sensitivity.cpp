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

// Sums over one row's measurements; follow is the least-squares slope of the error on the
// perturbation (sum e.p / sum p.p), so perturbations the error cannot show (a turn about a
// symmetry axis) weigh nothing.
struct RowSums {
  double error_along = 0, perturbation_squared = 0, rotation = 0, translation = 0;
  int samples = 0;
};

SensitivityRow finish(const RowSums& s, bool shift, double size) {
  const double n = std::max(1, s.samples);
  return {.shift = shift,
          .size = size,
          .follow = s.perturbation_squared > 0 ? s.error_along / s.perturbation_squared : 0,
          .rotation_error_deg = s.rotation / n,
          .translation_error_cm = s.translation / n,
          .samples = s.samples};
}

}  // namespace

std::vector<SensitivityRow> cube_sensitivity(const KeypointDetector& detector,
                                             const std::vector<GtView>& views,
                                             const CubeProbe& probe) {
  const size_t turns = probe.turns_deg.size();
  std::vector<RowSums> sums(turns + probe.shifts_cm.size());
  std::mt19937_64 rng(probe.seed);
  for (const GtView& view : views) {
    const auto first = detector(view.rgb, view.depth, view.pose, view.extents, false);
    if (!first) continue;
    const Keypoints reference = object_keypoints(*first, view.pose);
    for (size_t row = 0; row < sums.size(); ++row) {
      const bool shift = row >= turns;
      const double size = shift ? probe.shifts_cm[row - turns] : probe.turns_deg[row];
      for (int d = 0; d < probe.directions; ++d) {
        const Eigen::Vector3d direction = random_unit(rng);
        core::Pose cube = view.pose;
        if (shift) {
          cube.t += direction * size / 100;
        } else {
          cube.R = Eigen::AngleAxisd(size * kDegree, direction).toRotationMatrix() * view.pose.R;
        }
        const auto keypoints = detector(view.rgb, view.depth, cube, view.extents, false);
        if (!keypoints) continue;
        const core::Pose measured = core::kabsch(reference, *keypoints);
        RowSums& s = sums[row];
        if (size > 0) {  // size 0 has nothing to follow: it measures the sampling noise
          const Eigen::Vector3d pushed = shift ? Eigen::Vector3d(cube.t - view.pose.t)
                                               : turn_vector(view.pose.R, cube.R, probe.symmetric);
          const Eigen::Vector3d error = shift
                                            ? Eigen::Vector3d(measured.t - view.pose.t)
                                            : turn_vector(view.pose.R, measured.R, probe.symmetric);
          s.error_along += error.dot(pushed);
          s.perturbation_squared += pushed.squaredNorm();
        }
        s.rotation += rotation_error_deg(measured, view.pose, probe.symmetric);
        s.translation += (measured.t - view.pose.t).norm() * 100;
        ++s.samples;
      }
    }
  }
  std::vector<SensitivityRow> rows;
  for (size_t row = 0; row < sums.size(); ++row) {
    const bool shift = row >= turns;
    rows.push_back(
        finish(sums[row], shift, shift ? probe.shifts_cm[row - turns] : probe.turns_deg[row]));
  }
  return rows;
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
