#include "core/kabsch.h"

#include <Eigen/SVD>

#include "core/errors.h"

namespace sixpack::core {

Pose kabsch(const Eigen::Matrix<double, Eigen::Dynamic, 3>& p,
            const Eigen::Matrix<double, Eigen::Dynamic, 3>& q) {
  check(p.rows() == q.rows() && p.rows() > 0, "kabsch: {} and {} points, need equal and > 0",
        p.rows(), q.rows());
  check(p.allFinite() && q.allFinite(), "kabsch: non-finite point coordinates");
  const Eigen::RowVector3d p_mean = p.colwise().mean(), q_mean = q.colwise().mean();
  // H = sum_i (p_i - p_mean)(q_i - q_mean)^T = U S V^T; R = V diag(1, 1, det(V U^T)) U^T.
  const Eigen::Matrix3d h = (p.rowwise() - p_mean).transpose() * (q.rowwise() - q_mean);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d(1, 1, (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1);
  Pose pose;
  pose.R = svd.matrixV() * d.asDiagonal() * svd.matrixU().transpose();
  pose.t = q_mean.transpose() - pose.R * p_mean.transpose();
  return pose;
}

}  // namespace sixpack::core
