#pragma once
// Rigid motions in SE(3), double precision, metres and radians. x_cam = R * x_obj + t.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace sixpack::core {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  static Pose identity() { return {}; }
  static Pose from_matrix(const Eigen::Matrix4d& m);
  // Rotation from XYZ Euler angles (R = Rz * Ry * Rx), radians.
  static Pose from_euler(const Eigen::Vector3d& euler_xyz, const Eigen::Vector3d& t);

  Eigen::Matrix4d matrix() const;
  Pose inverse() const;
  Pose operator*(const Pose& other) const;  // this ∘ other
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return R * p + t; }
};

// Geodesic angle between two rotations, radians in [0, pi].
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);
// The pose a fraction w of the way from a to b: rotation along the geodesic (slerp),
// translation linearly; w = 0 gives a, w = 1 gives b.
Pose interpolate(const Pose& a, const Pose& b, double w);
// The rotation r without its turn about the unit `axis` (the swing of r's swing-twist
// decomposition, r = swing * twist): what is left of a motion of a body symmetric about `axis`
// once the turn that cannot be seen is dropped.
Eigen::Matrix3d without_twist(const Eigen::Matrix3d& r, const Eigen::Vector3d& axis);
// Projects any 3x3 matrix onto SO(3) (nearest rotation in the Frobenius norm).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// An Error "WHAT: not a rotation (...)" unless m is one up to the rounding of written numbers:
// |m^T m - I| (Frobenius) below 1e-3 and det(m) > 0.
void check_rotation(const Eigen::Matrix3d& m, const std::string& what);

// Parses a pose written as 16 numbers (row-major 4x4) or 12 numbers "r00 r01 r02 r10 ... r22 | tx
// ty tz" (the '|' is optional). `what` names the source in errors.
Pose parse_pose(const std::string& text, const std::string& what);
// Formats as 12 numbers "R (row-major) | t", the inverse of parse_pose: each number in the shortest
// form that reads back as the same double (parse_pose then projects R onto SO(3)).
std::string format_pose(const Pose& pose);

}  // namespace sixpack::core
