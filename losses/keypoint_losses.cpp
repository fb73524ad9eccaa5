#include "losses/keypoint_losses.h"

#include <cmath>
#include <numbers>

#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::losses {

namespace ag = autograd;

namespace {

template <typename T>
Var<T> constant_matrix(const Eigen::MatrixXd& m) {
  core::Tensor<T> t({m.rows(), m.cols()});
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) t[i * m.cols() + j] = static_cast<T>(m(i, j));
  }
  return ag::constant(std::move(t));
}

template <typename T>
Var<T> constant_vector(const Eigen::VectorXd& v) {
  return ag::reshape(constant_matrix<T>(v), {v.size()});
}

// Every loss is a [1] tensor, whatever shape its last reduction leaves.
template <typename T>
Var<T> as_scalar(const Var<T>& x) {
  return ag::reshape(x, {1});
}

template <typename T>
void check_points(const Var<T>& k, const char* what) {
  core::check(k.dim() == 2 && k.size(1) == 3 && k.size(0) > 0,
              "{}: keypoints of shape {}, expected [K, 3]", what, core::shape_string(k.shape()));
}

}  // namespace

template <typename T>
Var<T> rigid_map(const Var<T>& x, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  check_points(x, "rigid_map");
  return ag::add(ag::matmul(x, constant_matrix<T>(r.transpose())), constant_vector<T>(t));
}

template <typename T>
Var<T> anchor_loss(const Var<T>& confidence, const core::Tensor<T>& anchors,
                   const Eigen::Vector3d& centroid) {
  const int64_t n = anchors.dim() == 2 ? anchors.size(0) : 0;
  core::check(n > 0 && anchors.size(1) == 3 && confidence.shape() == core::Shape{n},
              "anchor_loss: confidence {} and anchors {} do not match",
              core::shape_string(confidence.shape()), core::shape_string(anchors.shape()));
  Eigen::VectorXd excess(n);
  for (int64_t i = 0; i < n; ++i) {
    excess[i] = (anchors.matrix().row(i).transpose().template cast<double>() - centroid).norm();
  }
  excess.array() -= excess.minCoeff();
  return as_scalar(ag::mean(ag::mul(confidence, constant_vector<T>(excess))));
}

template <typename T>
Var<T> mvc_loss(const Var<T>& a, const Var<T>& b) {
  check_points(a, "mvc_loss");
  return as_scalar(ag::mean(ag::norm(ag::sub(a, b), 1)));
}

template <typename T>
Var<T> rho(const Var<T>& k, double theta_scale) {
  check_points(k, "rho");
  const int64_t n = k.size(0);
  core::check(n >= 2, "rho: needs at least 2 keypoints, got {}", n);
  const Var<T> x = ag::slice(k, 1, 0, 1), y = ag::slice(k, 1, 1, 2), z = ag::slice(k, 1, 2, 3);
  const Var<T> d = ag::norm(ag::concat<T>({x, z}, 1), 1, true);  // [K, 1]
  const Var<T> phi = ag::atan2(z, x);                            // [K, 1]
  // The next keypoint j of i: the smallest step phi_j - phi_i taken modulo 2 pi.
  constexpr double kTwoPi = 2 * std::numbers::pi;
  std::vector<int64_t> next(static_cast<size_t>(n));
  core::Tensor<T> wrap({n, 1});
  for (int64_t i = 0; i < n; ++i) {
    double best = INFINITY;
    for (int64_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double step = static_cast<double>(phi.value()[j]) - phi.value()[i];
      const double wrapped = step < 0 ? step + kTwoPi : step;
      if (wrapped < best) {
        best = wrapped;
        next[static_cast<size_t>(i)] = j;
        wrap[i] = static_cast<T>(step < 0 ? kTwoPi : 0.0);
      }
    }
  }
  const Var<T> theta = ag::add(ag::sub(ag::index_select(phi, 0, next), phi), ag::constant(wrap));
  return ag::concat<T>({d, y, ag::scale(theta, static_cast<T>(theta_scale))}, 1);
}

template <typename T>
Var<T> symmetric_mvc_loss(const Var<T>& a, const Var<T>& b, double theta_scale) {
  return mvc_loss(rho(a, theta_scale), rho(b, theta_scale));
}

template <typename T>
Var<T> translation_loss(const Var<T>& k0, const Var<T>& k1, const Eigen::Vector3d& dt) {
  check_points(k0, "translation_loss");
  const Var<T> moved = ag::sub(ag::mean(k1, 0), ag::mean(k0, 0));  // [3]
  return as_scalar(ag::norm(ag::sub(moved, constant_vector<T>(dt)), 0));
}

template <typename T>
Var<T> keypoint_rotation(const Var<T>& k0, const Var<T>& k1) {
  check_points(k0, "keypoint_rotation");
  core::check(k0.shape() == k1.shape(), "keypoint_rotation: keypoint sets {} and {} differ",
              core::shape_string(k0.shape()), core::shape_string(k1.shape()));
  const Var<T> p = ag::sub(k0, ag::mean(k0, 0, true));
  const Var<T> q = ag::sub(k1, ag::mean(k1, 0, true));
  return ag::kabsch_rotation(ag::matmul(ag::transpose(p), q));  // H = P^T Q = sum p_i q_i^T
}

template <typename T>
Var<T> rotation_loss(const Var<T>& dr, const Eigen::Matrix3d& dr_gt) {
  const Var<T> frobenius = ag::norm(ag::reshape(ag::sub(dr, constant_matrix<T>(dr_gt)), {9}), 0);
  const Var<T> half_sine = ag::scale(frobenius, static_cast<T>(1 / (2 * std::sqrt(2.0))));
  return as_scalar(ag::scale(ag::asin(ag::clamp(half_sine, T(0), T(1))), T(2)));
}

template <typename T>
Var<T> symmetric_rotation_loss(const Var<T>& dr, const Eigen::Matrix3d& dr_gt,
                               const Eigen::Vector3d& axis) {
  const Eigen::Vector3d gt = dr_gt * axis;
  const Var<T> predicted = ag::reshape(ag::matmul(dr, constant_matrix<T>(axis)), {3});
  const Var<T> cosine = ag::div(ag::sum(ag::mul(predicted, constant_vector<T>(gt))),
                                ag::scale(ag::norm(predicted, 0, true), static_cast<T>(gt.norm())));
  return as_scalar(ag::acos(ag::clamp(cosine, T(-1), T(1))));
}

template <typename T>
Var<T> separation_loss(const Var<T>& k, double margin) {
  check_points(k, "separation_loss");
  const int64_t n = k.size(0);
  core::check(n >= 2, "separation_loss: needs at least 2 keypoints, got {}", n);
  std::vector<int64_t> first, second;
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = i + 1; j < n; ++j) {
      first.push_back(i);
      second.push_back(j);
    }
  }
  const Var<T> dist =
      ag::norm(ag::sub(ag::index_select(k, 0, first), ag::index_select(k, 0, second)), 1);
  return as_scalar(ag::mean(ag::relu(ag::add_scalar(ag::neg(dist), static_cast<T>(margin)))));
}

template <typename T>
Var<T> silhouette_loss(const Var<T>& k, const core::Tensor<T>& surface) {
  check_points(k, "silhouette_loss");
  core::check(surface.dim() == 2 && surface.size(1) == 3 && surface.size(0) > 0,
              "silhouette_loss: surface samples of shape {}, expected [P, 3] with P > 0",
              core::shape_string(surface.shape()));
  return as_scalar(ag::mean(ag::amin(ag::cdist(k, ag::constant(surface)), 1)));
}

template <typename T>
Var<T> centroid_loss(const Var<T>& k) {
  check_points(k, "centroid_loss");
  return as_scalar(ag::norm(ag::mean(k, 0), 0));
}

#define SIXPACK_INSTANTIATE(T)                                                                \
  template Var<T> rigid_map(const Var<T>&, const Eigen::Matrix3d&, const Eigen::Vector3d&);   \
  template Var<T> anchor_loss(const Var<T>&, const core::Tensor<T>&, const Eigen::Vector3d&); \
  template Var<T> mvc_loss(const Var<T>&, const Var<T>&);                                     \
  template Var<T> rho(const Var<T>&, double);                                                 \
  template Var<T> symmetric_mvc_loss(const Var<T>&, const Var<T>&, double);                   \
  template Var<T> translation_loss(const Var<T>&, const Var<T>&, const Eigen::Vector3d&);     \
  template Var<T> keypoint_rotation(const Var<T>&, const Var<T>&);                            \
  template Var<T> rotation_loss(const Var<T>&, const Eigen::Matrix3d&);                       \
  template Var<T> symmetric_rotation_loss(const Var<T>&, const Eigen::Matrix3d&,              \
                                          const Eigen::Vector3d&);                            \
  template Var<T> separation_loss(const Var<T>&, double);                                     \
  template Var<T> silhouette_loss(const Var<T>&, const core::Tensor<T>&);                     \
  template Var<T> centroid_loss(const Var<T>&);
SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::losses
