#pragma once
// Least-squares rigid motion between corresponding point sets (Kabsch / Arun 1987), in double,
// for the tracker. The differentiable version for training is losses::keypoint_rotation.
#include <Eigen/Core>

#include "core/se3.h"

namespace sixpack::core {

// The pose (R proper, det +1) minimising sum_i ||R p_i + t - q_i||^2; rows are points, at least
// one pair. A reflection-like best fit is resolved to the nearest proper rotation.
Pose kabsch(const Eigen::Matrix<double, Eigen::Dynamic, 3>& p,
            const Eigen::Matrix<double, Eigen::Dynamic, 3>& q);

}  // namespace sixpack::core
