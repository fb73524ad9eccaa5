#pragma once
// The terms of the 6-PACK training loss, each a differentiable function of keypoints [K, 3]
// (rows are points). Geometry that is not predicted (anchors, poses, surface samples) enters as
// constants in double and is cast to T.
#include <Eigen/Core>
#include <vector>

#include "autograd/variable.h"
#include "core/tensor.h"

namespace sixpack::losses {

using autograd::Var;

// Rows x_i -> R x_i + t, x: [K, 3].
template <typename T>
Var<T> rigid_map(const Var<T>& x, const Eigen::Matrix3d& r, const Eigen::Vector3d& t);

// L_anc = (1/N) sum_i c_i (||a_i - o|| - min_j ||a_j - o||); confidence: [N], anchors: [N, 3].
template <typename T>
Var<T> anchor_loss(const Var<T>& confidence, const core::Tensor<T>& anchors,
                   const Eigen::Vector3d& centroid);

// mean_i ||a_i - b_i||: the multi-view consistency once both sets are in one frame.
template <typename T>
Var<T> mvc_loss(const Var<T>& a, const Var<T>& b);

// rho(k) = (d, h, theta) per keypoint for the symmetry axis y through the origin: distance to
// the axis, height along it, and theta_scale times the angle (in [0, 2 pi)) to the next
// keypoint around the axis in the direction of increasing atan2(z, x) (clockwise seen from +y).
// The order is chosen without gradient; the angle differences carry it. Needs K >= 2.
template <typename T>
Var<T> rho(const Var<T>& k, double theta_scale);
// mean_i ||rho(a)_i - rho(b)_i||, a and b in the object frame.
template <typename T>
Var<T> symmetric_mvc_loss(const Var<T>& a, const Var<T>& b, double theta_scale);

// ||(mean k1 - mean k0) - dt||.
template <typename T>
Var<T> translation_loss(const Var<T>& k0, const Var<T>& k1, const Eigen::Vector3d& dt);

// The rotation R ([3, 3], det +1) best mapping the centred k0 onto the centred k1 (Arun):
// H = sum_i p_i q_i^T, R = autograd::kabsch_rotation(H).
template <typename T>
Var<T> keypoint_rotation(const Var<T>& k0, const Var<T>& k1);

// 2 asin(min(1, ||dr - dr_gt||_F / (2 sqrt 2))): the angle between two rotations.
template <typename T>
Var<T> rotation_loss(const Var<T>& dr, const Eigen::Matrix3d& dr_gt);
// acos of the cosine between dr axis and dr_gt axis: the error in the change of a symmetry axis.
template <typename T>
Var<T> symmetric_rotation_loss(const Var<T>& dr, const Eigen::Matrix3d& dr_gt,
                               const Eigen::Vector3d& axis);

// Mean over pairs i < j of max(0, margin - ||k_i - k_j||).
template <typename T>
Var<T> separation_loss(const Var<T>& k, double margin);
// Mean over keypoints of the distance to the nearest surface sample; surface: [P, 3].
template <typename T>
Var<T> silhouette_loss(const Var<T>& k, const core::Tensor<T>& surface);
// ||mean k||: keypoints in the object frame should be centred on its origin.
template <typename T>
Var<T> centroid_loss(const Var<T>& k);

}  // namespace sixpack::losses
