// Linear algebra and geometry ops: matmul, linear, cdist, det3, svd3, kabsch_rotation.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <utility>

#include "autograd/op_helpers.h"
#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {

namespace {

using core::shape_string;

// Row-major [rows, cols] view of t starting at element `offset` (one matrix of a batch).
template <typename T>
typename Tensor<T>::MatrixMap block(Tensor<T>& t, int64_t offset, int64_t rows, int64_t cols) {
  return typename Tensor<T>::MatrixMap(t.data() + offset, rows, cols);
}
template <typename T>
typename Tensor<T>::ConstMatrixMap block(const Tensor<T>& t, int64_t offset, int64_t rows,
                                         int64_t cols) {
  return typename Tensor<T>::ConstMatrixMap(t.data() + offset, rows, cols);
}

using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

template <typename T>
Mat3 load3(const T* p) {
  return Eigen::Map<const Eigen::Matrix<T, 3, 3, Eigen::RowMajor>>(p).template cast<double>();
}
template <typename T>
void store3(const Mat3& m, T* p) {
  Eigen::Map<Eigen::Matrix<T, 3, 3, Eigen::RowMajor>> out(p);
  out = m.cast<T>();
}

// Clamps |d| from below to `tol`, keeping (or, for d == 0, choosing) the sign `sign_if_zero`.
double clamp_away_from_zero(double d, double tol, double sign_if_zero) {
  if (std::abs(d) >= tol) return d;
  return (d == 0 ? sign_if_zero : (d > 0 ? 1.0 : -1.0)) * tol;
}

struct Svd3Parts {
  Mat3 u, v;
  Eigen::Vector3d s;  // descending
};

Svd3Parts svd3_of(const Mat3& x) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Eigen::Matrix3d(x),
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  return {svd.matrixU(), svd.matrixV(), svd.singularValues()};
}

// Layout of svd3's packed node: U (9, row-major), S (3), V (9).
constexpr int64_t kSvdU = 0, kSvdS = 9, kSvdV = 12, kSvdSize = 21;

// Elements [offset, offset + numel(shape)) of a 1-D node as a node of their own.
template <typename T>
Var<T> unpack(const Var<T>& packed, int64_t offset, Shape shape) {
  Tensor<T> part(std::move(shape));
  std::copy_n(packed.value().data() + offset, part.numel(), part.data());
  return make_result<T>("svd3", std::move(part), {packed}, [offset](Node<T>& n) {
    n.inputs[0]->grad_buffer().array().segment(offset, n.grad.numel()) += n.grad.array();
  });
}

}  // namespace

// a: [M, K], b: [K, N] -> [M, N]; batched a: [B, M, K], b: [B, K, N] -> [B, M, N].
// Per matrix: dA += G B^T, dB += A^T G.
template <typename T>
Var<T> matmul(const Var<T>& a, const Var<T>& b) {
  const int d = a.dim();
  core::check((d == 2 || d == 3) && b.dim() == d && a.size(-1) == b.size(-2) &&
                  (d == 2 || a.size(0) == b.size(0)),
              "matmul: cannot multiply {} by {}", shape_string(a.shape()), shape_string(b.shape()));
  const int64_t batch = d == 3 ? a.size(0) : 1, m = a.size(-2), k = a.size(-1), n = b.size(-1);
  auto out = Tensor<T>::uninitialized(d == 3 ? Shape{batch, m, n} : Shape{m, n});
  for (int64_t i = 0; i < batch; ++i) {
    detail::assign_product(block(out, i * m * n, m, n), block(a.value(), i * m * k, m, k),
                           block(b.value(), i * k * n, k, n));
  }
  return make_result<T>("matmul", std::move(out), {a, b}, [batch, m, k, n](Node<T>& node) {
    Node<T>& na = *node.inputs[0];
    Node<T>& nb = *node.inputs[1];
    for (int64_t i = 0; i < batch; ++i) {
      const auto g = block(std::as_const(node.grad), i * m * n, m, n);
      if (na.requires_grad) {
        detail::add_product(block(na.grad_buffer(), i * m * k, m, k), g,
                            block(std::as_const(nb.value), i * k * n, k, n).transpose());
      }
      if (nb.requires_grad) {
        detail::add_product(block(nb.grad_buffer(), i * k * n, k, n),
                            block(std::as_const(na.value), i * m * k, m, k).transpose(), g);
      }
    }
  });
}

// x: [M, C_in], w: [C_out, C_in], b: [C_out] or undefined -> y = x w^T + b: [M, C_out].
// dx += g w, dw += g^T x, db += colsum(g).
template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& w, const Var<T>& b) {
  core::check(x.dim() == 2 && w.dim() == 2 && x.size(1) == w.size(1),
              "linear: input {} does not match weight {}", shape_string(x.shape()),
              shape_string(w.shape()));
  const bool has_bias = b.defined();
  core::check(!has_bias || b.shape() == Shape{w.size(0)}, "linear: bias {} for weight {}",
              has_bias ? shape_string(b.shape()) : "", shape_string(w.shape()));
  auto out = Tensor<T>::uninitialized({x.size(0), w.size(0)});
  auto y = out.matrix();
  detail::assign_product(y, x.value().matrix(), w.value().matrix().transpose());
  if (has_bias) y.rowwise() += b.value().array().matrix().transpose();
  std::vector<Var<T>> inputs{x, w};
  if (has_bias) inputs.push_back(b);
  return make_result<T>("linear", std::move(out), std::move(inputs), [has_bias](Node<T>& node) {
    Node<T>& nx = *node.inputs[0];
    Node<T>& nw = *node.inputs[1];
    const auto g = std::as_const(node.grad).matrix();
    if (nx.requires_grad) {
      detail::add_product(nx.grad_buffer().matrix(), g, std::as_const(nw.value).matrix());
    }
    if (nw.requires_grad) {
      detail::add_product(nw.grad_buffer().matrix(), g.transpose(),
                          std::as_const(nx.value).matrix());
    }
    if (has_bias && node.inputs[2]->requires_grad) {
      node.inputs[2]->grad_buffer().matrix() += g.colwise().sum();
    }
  });
}

// a: [N, D], b: [M, D] -> d_ij = |a_i - b_j|: [N, M].
// With w_ij = g_ij / d_ij (0 where d_ij = 0): da_i += sum_j w_ij (a_i - b_j),
// db_j += sum_i w_ij (b_j - a_i); as matrices dA += diag(rowsum w) A - w B, dB likewise.
template <typename T>
Var<T> cdist(const Var<T>& a, const Var<T>& b) {
  core::check(a.dim() == 2 && b.dim() == 2 && a.size(1) == b.size(1),
              "cdist: point sets {} and {} do not match", shape_string(a.shape()),
              shape_string(b.shape()));
  const auto pa = a.value().matrix();
  const auto pb = b.value().matrix();
  auto out = Tensor<T>::uninitialized({a.size(0), b.size(0)});
  auto dist = out.matrix();
  for (int64_t i = 0; i < pa.rows(); ++i) {
    dist.row(i) = (pb.rowwise() - pa.row(i)).rowwise().norm().transpose();
  }
  return make_result<T>("cdist", std::move(out), {a, b}, [](Node<T>& node) {
    Node<T>& na = *node.inputs[0];
    Node<T>& nb = *node.inputs[1];
    const auto dist = std::as_const(node.value).matrix().array();
    const typename Tensor<T>::Matrix wm =
        (dist > T(0)).select(std::as_const(node.grad).matrix().array() / dist, T(0)).matrix();
    const auto pa = std::as_const(na.value).matrix();
    const auto pb = std::as_const(nb.value).matrix();
    if (na.requires_grad) {
      auto ga = na.grad_buffer().matrix();
      ga += wm.rowwise().sum().asDiagonal() * pa;
      ga.noalias() -= wm * pb;
    }
    if (nb.requires_grad) {
      auto gb = nb.grad_buffer().matrix();
      gb += wm.colwise().sum().transpose().asDiagonal() * pb;
      gb.noalias() -= wm.transpose() * pa;
    }
  });
}

// x: [3, 3] -> [1] or [B, 3, 3] -> [B]. d det / dX = cof(X): row i of the cofactor matrix is
// the cross product of the other two rows (in cyclic order); finite also for singular X.
template <typename T>
Var<T> det3(const Var<T>& x) {
  const bool batched = x.dim() == 3;
  core::check((x.dim() == 2 || batched) && x.size(-1) == 3 && x.size(-2) == 3,
              "det3: expected [3, 3] or [B, 3, 3], got {}", shape_string(x.shape()));
  const int64_t batch = batched ? x.size(0) : 1;
  Tensor<T> out({batch});
  for (int64_t i = 0; i < batch; ++i)
    out[i] = static_cast<T>(load3(x.value().data() + 9 * i).determinant());
  return make_result<T>("det3", std::move(out), {x}, [batch](Node<T>& node) {
    Node<T>& nx = *node.inputs[0];
    Tensor<T>& gx = nx.grad_buffer();
    for (int64_t i = 0; i < batch; ++i) {
      const Mat3 m = load3(nx.value.data() + 9 * i);
      Mat3 cof;
      for (int r = 0; r < 3; ++r) {
        cof.row(r) = m.row((r + 1) % 3).cross(m.row((r + 2) % 3));
      }
      block(gx, 9 * i, 3, 3) += (double(node.grad[i]) * cof).cast<T>();
    }
  });
}

// x = U diag(S) V^T, [3, 3] -> U [3, 3], S [3] (descending), V [3, 3], via one packed node.
// Backward (Townsend 2016, square case):
//   dX += U [ (F o (U^T gU - gU^T U)) S + diag(gS) + S (F o (V^T gV - gV^T V)) ] V^T,
//   F_ij = 1 / (s_j^2 - s_i^2) (i != j), with |s_j^2 - s_i^2| clamped to >= 1e-10 s_0^2 so
//   repeated singular values give finite (gauge-limited) gradients.
template <typename T>
Svd3<T> svd3(const Var<T>& x) {
  core::check(x.shape() == Shape{3, 3}, "svd3: expected [3, 3], got {}", shape_string(x.shape()));
  const Svd3Parts p = svd3_of(load3(x.value().data()));
  Tensor<T> packed({kSvdSize});
  store3(p.u, packed.data() + kSvdU);
  for (int i = 0; i < 3; ++i) packed[kSvdS + i] = static_cast<T>(p.s[i]);
  store3(p.v, packed.data() + kSvdV);
  const Var<T> all = make_result<T>("svd3", std::move(packed), {x}, [](Node<T>& node) {
    const Svd3Parts q{
        load3(node.value.data() + kSvdU), load3(node.value.data() + kSvdV),
        Eigen::Vector3d(node.value[kSvdS], node.value[kSvdS + 1], node.value[kSvdS + 2])};
    const Mat3 gu = load3(node.grad.data() + kSvdU), gv = load3(node.grad.data() + kSvdV);
    const Eigen::Vector3d gs(node.grad[kSvdS], node.grad[kSvdS + 1], node.grad[kSvdS + 2]);
    const double tol = 1e-10 * std::max(q.s[0] * q.s[0], 1e-300);
    Mat3 f = Mat3::Zero();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == j) continue;
        f(i, j) = 1 / clamp_away_from_zero(q.s[j] * q.s[j] - q.s[i] * q.s[i], tol, i < j ? -1 : 1);
      }
    }
    const Mat3 ju = f.cwiseProduct(q.u.transpose() * gu - gu.transpose() * q.u);
    const Mat3 jv = f.cwiseProduct(q.v.transpose() * gv - gv.transpose() * q.v);
    const auto s = q.s.asDiagonal();
    const Mat3 inner = ju * s + Mat3(gs.asDiagonal()) + s * jv;
    Node<T>& nx = *node.inputs[0];
    nx.grad_buffer().matrix() += (q.u * inner * q.v.transpose()).cast<T>();
  });
  return {unpack(all, kSvdU, {3, 3}), unpack(all, kSvdS, {3}), unpack(all, kSvdV, {3, 3})};
}

// h: [3, 3] -> R = V D U^T: [3, 3], with h = U S V^T and D = diag(1, 1, det(V U^T)).
// Fold D in: U' = U D, s' = D s, so h = U' diag(s') V^T and R^T = U' V^T is the orthogonal
// factor of h = R^T P (P = V diag(s') V^T symmetric). Differentiating h = R^T P, the skew
// Omega = R dR^T satisfies V^T Omega V = (V^T A V) / (s'_i + s'_j) with A = R dh - dh^T R^T;
// pulling the upstream g back through that linear map gives
//   dh += U' (B - B^T) V^T,  B_ij = (U'^T g^T V)_ij / (s'_i + s'_j),
// independent of the choice of U, V within repeated singular values. s'_i + s'_j is clamped
// to >= 1e-10 s_0 (it reaches 0 only for a reflection with s_2 = s_3, a true singularity).
template <typename T>
Var<T> kabsch_rotation(const Var<T>& h) {
  core::check(h.shape() == Shape{3, 3}, "kabsch_rotation: expected [3, 3], got {}",
              shape_string(h.shape()));
  Svd3Parts p = svd3_of(load3(h.value().data()));
  if ((p.v * p.u.transpose()).determinant() < 0) {
    p.u.col(2) *= -1;
    p.s[2] *= -1;
  }
  Tensor<T> out({3, 3});
  store3(p.v * p.u.transpose(), out.data());
  return make_result<T>("kabsch_rotation", std::move(out), {h}, [p](Node<T>& node) {
    const double tol = 1e-10 * std::max(p.s[0], 1e-300);
    const Mat3 k = p.u.transpose() * load3(node.grad.data()).transpose() * p.v;
    Mat3 b;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) b(i, j) = k(i, j) / clamp_away_from_zero(p.s[i] + p.s[j], tol, 1);
    }
    node.inputs[0]->grad_buffer().matrix() +=
        (p.u * (b - b.transpose()) * p.v.transpose()).cast<T>();
  });
}

#define SIXPACK_INSTANTIATE(T)                                         \
  template Var<T> matmul(const Var<T>&, const Var<T>&);                \
  template Var<T> linear(const Var<T>&, const Var<T>&, const Var<T>&); \
  template Var<T> cdist(const Var<T>&, const Var<T>&);                 \
  template Var<T> det3(const Var<T>&);                                 \
  template Svd3<T> svd3(const Var<T>&);                                \
  template Var<T> kabsch_rotation(const Var<T>&);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
