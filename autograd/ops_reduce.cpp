// Reductions and lane-wise normalisations along one axis. Each works on the lanes of the axis as
// columns of [n, cols] matrices (detail::lanes), so the contiguous last-axis case is one Eigen
// expression over the whole tensor.
#include <utility>

#include "autograd/op_helpers.h"
#include "autograd/ops.h"

namespace sixpack::autograd {

namespace {

using detail::AxisView;
using detail::lanes;

template <typename T>
using Row = Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>;
template <typename T>
using ConstRow = Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>;

// The result shape of reducing `axis`: the axis dropped (or kept as 1); never rank 0, so a 1-D
// input reduces to [1] like the full reductions.
Shape reduced_shape(Shape shape, int axis, bool keepdim) {
  if (keepdim) {
    shape[axis] = 1;
  } else {
    shape.erase(shape.begin() + axis);
  }
  return shape.empty() ? Shape{1} : shape;
}

// y = f(lanes of x), one value per lane. forward(X, y) fills the row y from the lanes X;
// backward(g, X, y, GX) adds the lanes' gradients into GX.
template <typename T, typename Forward, typename Backward>
Var<T> reduce(const char* op, const Var<T>& x, int axis, bool keepdim, Forward forward,
              Backward backward) {
  const int a = detail::normalize_axis(op, axis, x.shape());
  const AxisView v(x.shape(), a);
  Tensor<T> out(reduced_shape(x.shape(), a, keepdim));
  for (int64_t b = 0; b < v.blocks(); ++b) {
    forward(lanes(x.value().data(), v, b), Row<T>(out.data() + b * v.cols(), v.cols()));
  }
  return make_result<T>(op, std::move(out), {x}, [v, backward](Node<T>& n) {
    Node<T>& nx = *n.inputs[0];
    T* gx = nx.grad_buffer().data();
    const T* xv = std::as_const(nx.value).data();
    for (int64_t b = 0; b < v.blocks(); ++b) {
      const int64_t off = b * v.cols();
      backward(ConstRow<T>(std::as_const(n.grad).data() + off, v.cols()), lanes(xv, v, b),
               ConstRow<T>(std::as_const(n.value).data() + off, v.cols()), lanes(gx, v, b));
    }
  });
}

// y = f(x) lane by lane, same shape. forward(X, Y) fills the lanes Y; backward(G, Y, GX) adds
// into GX.
template <typename T, typename Forward, typename Backward>
Var<T> per_lane(const char* op, const Var<T>& x, int axis, Forward forward, Backward backward) {
  const AxisView v(x.shape(), detail::normalize_axis(op, axis, x.shape()));
  auto out = Tensor<T>::uninitialized(x.shape());
  for (int64_t b = 0; b < v.blocks(); ++b) {
    forward(lanes(x.value().data(), v, b), lanes(out.data(), v, b));
  }
  return make_result<T>(op, std::move(out), {x}, [v, backward](Node<T>& n) {
    T* gx = n.inputs[0]->grad_buffer().data();
    for (int64_t b = 0; b < v.blocks(); ++b) {
      backward(lanes(std::as_const(n.grad).data(), v, b),
               lanes(std::as_const(n.value).data(), v, b), lanes(gx, v, b));
    }
  });
}

// The gradient of amin/amax goes to the first extreme entry of each lane, found again from x.
template <typename T>
Var<T> extreme(const char* op, const Var<T>& x, int axis, bool keepdim, bool is_max) {
  core::check(x.size(detail::normalize_axis(op, axis, x.shape())) > 0,
              "{}: empty axis {} of shape {}", op, axis, core::shape_string(x.shape()));
  const auto arg = [is_max](const auto& lane) {
    Eigen::Index i;
    if (is_max) {
      lane.maxCoeff(&i);
    } else {
      lane.minCoeff(&i);
    }
    return i;
  };
  return reduce(
      op, x, axis, keepdim,
      [arg](const auto& X, auto y) {
        for (Eigen::Index j = 0; j < X.cols(); ++j) y(j) = X(arg(X.col(j)), j);
      },
      [arg](const auto& g, const auto& X, const auto&, auto GX) {
        for (Eigen::Index j = 0; j < X.cols(); ++j) GX(arg(X.col(j)), j) += g(j);
      });
}

}  // namespace

// d sum(x) / dx_i = 1; x: any shape -> [1]
template <typename T>
Var<T> sum(const Var<T>& x) {
  Tensor<T> out({1}, x.value().array().sum());
  return make_result<T>("sum", std::move(out), {x},
                        [](Node<T>& n) { n.inputs[0]->grad_buffer().array() += n.grad[0]; });
}

// y_j = sum_i x_ij (i along the axis); dx_ij = g_j
template <typename T>
Var<T> sum(const Var<T>& x, int axis, bool keepdim) {
  return reduce(
      "sum", x, axis, keepdim, [](const auto& X, auto y) { y = X.colwise().sum(); },
      [](const auto& g, const auto&, const auto&, auto GX) { GX.rowwise() += g; });
}

template <typename T>
Var<T> mean(const Var<T>& x) {
  core::check(x.numel() > 0, "mean: empty input of shape {}", core::shape_string(x.shape()));
  return scale(sum(x), T(1) / static_cast<T>(x.numel()));
}

template <typename T>
Var<T> mean(const Var<T>& x, int axis, bool keepdim) {
  const int64_t n = x.size(detail::normalize_axis("mean", axis, x.shape()));
  core::check(n > 0, "mean: empty axis {} of shape {}", axis, core::shape_string(x.shape()));
  return scale(sum(x, axis, keepdim), T(1) / static_cast<T>(n));
}

template <typename T>
Var<T> amin(const Var<T>& x, int axis, bool keepdim) {
  return extreme("amin", x, axis, keepdim, false);
}

template <typename T>
Var<T> amax(const Var<T>& x, int axis, bool keepdim) {
  return extreme("amax", x, axis, keepdim, true);
}

// y = exp(x - max) / sum exp(x - max); dx = y * (g - sum(g * y)) per lane
template <typename T>
Var<T> softmax(const Var<T>& x, int axis) {
  return per_lane(
      "softmax", x, axis,
      [](const auto& X, auto Y) {
        Y = (X.rowwise() - X.colwise().maxCoeff()).array().exp().matrix();
        Y.array().rowwise() /= Y.colwise().sum().array();
      },
      [](const auto& G, const auto& Y, auto GX) {
        const Eigen::Matrix<T, 1, Eigen::Dynamic> gy = G.cwiseProduct(Y).colwise().sum();
        GX += Y.cwiseProduct(G.rowwise() - gy);
      });
}

// y = x - max - log sum exp(x - max); dx = g - exp(y) * sum(g) per lane
template <typename T>
Var<T> log_softmax(const Var<T>& x, int axis) {
  return per_lane(
      "log_softmax", x, axis,
      [](const auto& X, auto Y) {
        const Eigen::Matrix<T, 1, Eigen::Dynamic> m = X.colwise().maxCoeff();
        Y = X.rowwise() - m;
        const Eigen::Matrix<T, 1, Eigen::Dynamic> lse = Y.array().exp().colwise().sum().log();
        Y.rowwise() -= lse;
      },
      [](const auto& G, const auto& Y, auto GX) {
        const Eigen::Array<T, 1, Eigen::Dynamic> gs = G.colwise().sum().array();
        GX.array() += G.array() - Y.array().exp().rowwise() * gs;
      });
}

// y_j = |x_j| (2-norm of lane j); dx = g_j x_j / y_j, 0 for a zero lane
template <typename T>
Var<T> norm(const Var<T>& x, int axis, bool keepdim) {
  return reduce(
      "norm", x, axis, keepdim, [](const auto& X, auto y) { y = X.colwise().norm(); },
      [](const auto& g, const auto& X, const auto& y, auto GX) {
        const Eigen::Array<T, 1, Eigen::Dynamic> s =
            (y.array() > T(0)).select(g.array() / y.array(), T(0));
        GX.array() += X.array().rowwise() * s;
      });
}

#define SIXPACK_INSTANTIATE(T)                     \
  template Var<T> sum(const Var<T>&);              \
  template Var<T> sum(const Var<T>&, int, bool);   \
  template Var<T> mean(const Var<T>&);             \
  template Var<T> mean(const Var<T>&, int, bool);  \
  template Var<T> amin(const Var<T>&, int, bool);  \
  template Var<T> amax(const Var<T>&, int, bool);  \
  template Var<T> softmax(const Var<T>&, int);     \
  template Var<T> log_softmax(const Var<T>&, int); \
  template Var<T> norm(const Var<T>&, int, bool);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
