#include "core/se3.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/errors.h"
#include "core/finite.h"
#include "core/io.h"

namespace sixpack::core {

Pose Pose::from_matrix(const Eigen::Matrix4d& m) {
  Pose p;
  p.R = m.topLeftCorner<3, 3>();
  p.t = m.topRightCorner<3, 1>();
  return p;
}

Pose Pose::from_euler(const Eigen::Vector3d& euler_xyz, const Eigen::Vector3d& t) {
  Pose p;
  p.R = (Eigen::AngleAxisd(euler_xyz.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(euler_xyz.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(euler_xyz.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  p.t = t;
  return p;
}

Eigen::Matrix4d Pose::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

Pose Pose::inverse() const {
  Pose p;
  p.R = R.transpose();
  p.t = -(p.R * t);
  return p;
}

Pose Pose::operator*(const Pose& other) const {
  Pose p;
  p.R = R * other.R;
  p.t = R * other.t + t;
  return p;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

Pose interpolate(const Pose& a, const Pose& b, double w) {
  const Eigen::AngleAxisd turn(b.R * a.R.transpose());  // a to b, in the outer frame
  Pose out;
  out.R = Eigen::AngleAxisd(w * turn.angle(), turn.axis()).toRotationMatrix() * a.R;
  out.t = (1.0 - w) * a.t + w * b.t;
  return out;
}

Eigen::Matrix3d without_twist(const Eigen::Matrix3d& r, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q(r);
  const Eigen::Vector3d along = q.vec().dot(axis) * axis;
  Eigen::Quaterniond twist(q.w(), along.x(), along.y(), along.z());
  if (twist.norm() < 1e-12) return r;  // a half turn about an axis normal to `axis`
  twist.normalize();
  return (q * twist.conjugate()).toRotationMatrix();
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

void check_rotation(const Eigen::Matrix3d& m, const std::string& what) {
  const double defect = (m.transpose() * m - Eigen::Matrix3d::Identity()).norm();
  check(defect < 1e-3 && m.determinant() > 0,
        "{}: not a rotation (|R^T R - I| = {:.3g}, det R = {:.3g})", what, defect, m.determinant());
}

Pose parse_pose(const std::string& text, const std::string& what) {
  std::string cleaned = text;
  std::replace_if(
      cleaned.begin(), cleaned.end(), [](char c) { return c == '|' || c == ','; }, ' ');
  const std::vector<double> v = parse_numbers(cleaned, fmt::format("{} \"{}\"", what, text));
  check(v.size() == 12 || v.size() == 16,
        "{}: a pose needs 12 numbers (R row-major | t) or 16 (4x4), got {}", what, v.size());
  check_all_finite(std::span<const double>(v), fmt::format("{}: pose", what));
  Pose p;
  const size_t row = v.size() == 16 ? 4 : 3;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = v[v.size() == 16 ? r * row + c : r * 3 + c];
    p.t(r) = v.size() == 16 ? v[r * row + 3] : v[9 + r];
  }
  check(v.size() == 12 || (v[12] == 0 && v[13] == 0 && v[14] == 0 && v[15] == 1),
        "{}: the bottom row of a 4x4 pose must be 0 0 0 1, got {} {} {} {}", what, v[v.size() - 4],
        v[v.size() - 3], v[v.size() - 2], v[v.size() - 1]);
  check_in_scene(p.t, fmt::format("{}: the translation", what));
  check_rotation(p.R, fmt::format("{}: pose rotation", what));
  p.R = nearest_rotation(p.R);
  return p;
}

std::string format_pose(const Pose& pose) {
  return fmt::format("{} {} {} {} {} {} {} {} {} | {} {} {}", pose.R(0, 0), pose.R(0, 1),
                     pose.R(0, 2), pose.R(1, 0), pose.R(1, 1), pose.R(1, 2), pose.R(2, 0),
                     pose.R(2, 1), pose.R(2, 2), pose.t(0), pose.t(1), pose.t(2));
}

}  // namespace sixpack::core
