// Elementwise ops. Binary ops broadcast (numpy rules): the forward expands both operands to the
// result shape in `binary`, the backward computes full-shape gradients and lets accumulate_grad
// sum them back over the broadcast axes. Derivatives are written as d out / d input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {

namespace {

template <typename T>
using ConstArray = typename Tensor<T>::ConstArrayMap;

// x repeated to `shape` (x's shape broadcasts to it).
template <typename T>
Tensor<T> broadcast_to(const Tensor<T>& x, const Shape& shape) {
  const size_t n = shape.size();
  std::vector<int64_t> stride(n, 0);  // x's stride per result axis, 0 where broadcast
  int64_t s = 1;
  for (size_t i = n; i-- > n - x.shape().size();) {
    const int64_t d = x.shape()[i - (n - x.shape().size())];
    stride[i] = d == 1 ? 0 : s;
    s *= d;
  }
  Tensor<T> out(shape);
  const int64_t last = shape.empty() ? 1 : shape.back();
  const int64_t last_stride = shape.empty() ? 0 : stride.back();
  std::vector<int64_t> index(n, 0);
  for (int64_t row = 0; row * last < out.numel(); ++row) {
    int64_t off = 0;
    for (size_t i = 0; i + 1 < n; ++i) off += index[i] * stride[i];
    for (int64_t j = 0; j < last; ++j) out[row * last + j] = x[off + j * last_stride];
    for (size_t i = std::max<size_t>(n, 1) - 1; i-- > 0;) {  // odometer over all but the last axis
      if (++index[i] < shape[i]) break;
      index[i] = 0;
    }
  }
  return out;
}

// A tensor as seen at a broadcast shape: a view of the original when shapes agree, else a copy.
template <typename T>
class Expanded {
 public:
  Expanded(const Tensor<T>& x, const Shape& shape) : ptr_(&x) {
    if (x.shape() != shape) {
      copy_ = broadcast_to(x, shape);
      ptr_ = &copy_;
    }
  }
  Expanded(const Expanded&) = delete;
  Expanded& operator=(const Expanded&) = delete;
  ConstArray<T> array() const { return ptr_->array(); }

 private:
  Tensor<T> copy_;
  const Tensor<T>* ptr_;
};

// The derivative "identically 1": the gradient passes through unchanged (no product, no copy).
struct PassGradient {};

// Adds g * d(A, B, Y) into x's gradient (reduced over broadcast axes).
template <typename T, typename Derivative>
void chain_into(Node<T>& x, const Tensor<T>& g, const ConstArray<T>& a, const ConstArray<T>& b,
                const ConstArray<T>& y, const Derivative& d) {
  if (!x.requires_grad) return;
  Tensor<T> gx(g.shape());
  gx.array() = g.array() * d(a, b, y);
  accumulate_grad(x, gx);
}

// value repeated to x's size, as an expression.
template <typename T>
auto constant_like(const ConstArray<T>& x, T value) {
  return Eigen::Array<T, Eigen::Dynamic, 1>::Constant(x.size(), value);
}

// out = f(A, B) on operands broadcast to a common shape; backward da(A, B, Y), db(A, B, Y) are the
// elementwise partial derivatives (Y = out).
template <typename T, typename Forward, typename DerivA, typename DerivB>
Var<T> binary(const char* op, const Var<T>& a, const Var<T>& b, Forward f, DerivA da, DerivB db) {
  const Shape shape = broadcast_shapes(a.shape(), b.shape(), op);
  Tensor<T> out(shape);
  {
    const Expanded<T> ea(a.value(), shape), eb(b.value(), shape);
    out.array() = f(ea.array(), eb.array());
  }
  return make_result<T>(op, std::move(out), {a, b}, [da, db](Node<T>& n) {
    Node<T>& na = *n.inputs[0];
    Node<T>& nb = *n.inputs[1];
    if constexpr (std::is_same_v<DerivA, PassGradient> && std::is_same_v<DerivB, PassGradient>) {
      accumulate_grad(na, n.grad);
      accumulate_grad(nb, n.grad);
    } else {
      const Expanded<T> ea(na.value, n.value.shape()), eb(nb.value, n.value.shape());
      const ConstArray<T> y = std::as_const(n.value).array();
      chain_into(na, n.grad, ea.array(), eb.array(), y, da);
      chain_into(nb, n.grad, ea.array(), eb.array(), y, db);
    }
  });
}

// out = f(X); backward dx += g * d(X, Y).
template <typename T, typename Forward, typename Deriv>
Var<T> unary(const char* op, const Var<T>& x, Forward f, Deriv d) {
  auto out = Tensor<T>::uninitialized(x.shape());
  out.array() = f(x.value().array());
  return make_result<T>(op, std::move(out), {x}, [d](Node<T>& n) {
    Node<T>& nx = *n.inputs[0];
    const ConstArray<T> xv = std::as_const(nx.value).array(), y = std::as_const(n.value).array();
    nx.grad_buffer().array() += n.grad.array() * d(xv, y);
  });
}

// d asin(clamp(x, -1, 1)) / dx = 1 / sqrt(1 - x^2) inside [-1, 1], 0 outside; 1 - x^2 is floored
// at machine epsilon so the gradient stays finite at x = +-1.
template <typename T>
auto asin_derivative(const ConstArray<T>& x) {
  const T floor = std::numeric_limits<T>::epsilon();
  return (x.abs() <= T(1)).select((T(1) - x.square()).max(floor).rsqrt(), T(0));
}

}  // namespace

// d(a + b) = (1, 1)
template <typename T>
Var<T> add(const Var<T>& a, const Var<T>& b) {
  return binary(
      "add", a, b, [](const auto& x, const auto& y) { return x + y; }, PassGradient{},
      PassGradient{});
}

// d(a - b) = (1, -1)
template <typename T>
Var<T> sub(const Var<T>& a, const Var<T>& b) {
  return binary(
      "sub", a, b, [](const auto& x, const auto& y) { return x - y; },
      [](const auto& x, const auto&, const auto&) { return constant_like(x, T(1)); },
      [](const auto& x, const auto&, const auto&) { return constant_like(x, T(-1)); });
}

// d(a b) = (b, a)
template <typename T>
Var<T> mul(const Var<T>& a, const Var<T>& b) {
  return binary(
      "mul", a, b, [](const auto& x, const auto& y) { return x * y; },
      [](const auto&, const auto& y, const auto&) { return y; },
      [](const auto& x, const auto&, const auto&) { return x; });
}

// d(a / b) = (1 / b, -a / b^2 = -out / b)
template <typename T>
Var<T> div(const Var<T>& a, const Var<T>& b) {
  return binary(
      "div", a, b, [](const auto& x, const auto& y) { return x / y; },
      [](const auto&, const auto& y, const auto&) { return y.inverse(); },
      [](const auto&, const auto& y, const auto& out) { return -out / y; });
}

// d min(a, b) = (a <= b, a > b): ties send the gradient to a.
template <typename T>
Var<T> minimum(const Var<T>& a, const Var<T>& b) {
  return binary(
      "minimum", a, b, [](const auto& x, const auto& y) { return x.min(y); },
      [](const auto& x, const auto& y, const auto&) { return (x <= y).template cast<T>(); },
      [](const auto& x, const auto& y, const auto&) { return (x > y).template cast<T>(); });
}

// d max(a, b) = (a >= b, a < b): ties send the gradient to a.
template <typename T>
Var<T> maximum(const Var<T>& a, const Var<T>& b) {
  return binary(
      "maximum", a, b, [](const auto& x, const auto& y) { return x.max(y); },
      [](const auto& x, const auto& y, const auto&) { return (x >= y).template cast<T>(); },
      [](const auto& x, const auto& y, const auto&) { return (x < y).template cast<T>(); });
}

// atan2(y, x): d/dy = x / (x^2 + y^2), d/dx = -y / (x^2 + y^2); 0 at the origin.
template <typename T>
Var<T> atan2(const Var<T>& y, const Var<T>& x) {
  const auto inv_r2 = [](const auto& a, const auto& b) {
    const auto r2 = a.square() + b.square();
    return (r2 > T(0)).select(r2.inverse(), T(0));
  };
  return binary(
      "atan2", y, x,
      [](const auto& a, const auto& b) {
        return a.binaryExpr(b, [](T u, T v) { return std::atan2(u, v); });
      },
      [inv_r2](const auto& a, const auto& b, const auto&) { return b * inv_r2(a, b); },
      [inv_r2](const auto& a, const auto& b, const auto&) { return -a * inv_r2(a, b); });
}

// d(-x) = -1
template <typename T>
Var<T> neg(const Var<T>& x) {
  return scale(x, T(-1));
}

// d(x f) = f
template <typename T>
Var<T> scale(const Var<T>& x, T factor) {
  return unary(
      "scale", x, [factor](const auto& v) { return v * factor; },
      [factor](const auto& v, const auto&) { return constant_like(v, factor); });
}

// d(x + c) = 1
template <typename T>
Var<T> add_scalar(const Var<T>& x, T value) {
  return unary(
      "add_scalar", x, [value](const auto& v) { return v + value; },
      [](const auto& v, const auto&) { return constant_like(v, T(1)); });
}

// d relu(x) = x > 0
template <typename T>
Var<T> relu(const Var<T>& x) {
  return unary(
      "relu", x, [](const auto& v) { return v.max(T(0)); },
      [](const auto& v, const auto&) { return (v > T(0)).template cast<T>(); });
}

// d leaky_relu(x) = x > 0 ? 1 : slope. Written without select, which Eigen evaluates with a
// branch per element (unvectorised and mispredicted on signs that vary); both forms are exact:
// one of the two terms is always zero.
template <typename T>
Var<T> leaky_relu(const Var<T>& x, T slope) {
  return unary(
      "leaky_relu", x, [slope](const auto& v) { return v.max(T(0)) + slope * v.min(T(0)); },
      [slope](const auto& v, const auto&) {
        return (v > T(0)).template cast<T>() + slope * (v <= T(0)).template cast<T>();
      });
}

// d sigmoid(x) = y (1 - y)
template <typename T>
Var<T> sigmoid(const Var<T>& x) {
  return unary(
      "sigmoid", x, [](const auto& v) { return ((-v).exp() + T(1)).inverse(); },
      [](const auto&, const auto& y) { return y * (T(1) - y); });
}

// d tanh(x) = 1 - y^2
template <typename T>
Var<T> tanh(const Var<T>& x) {
  return unary(
      "tanh", x, [](const auto& v) { return v.tanh(); },
      [](const auto&, const auto& y) { return T(1) - y.square(); });
}

// d exp(x) = y
template <typename T>
Var<T> exp(const Var<T>& x) {
  return unary(
      "exp", x, [](const auto& v) { return v.exp(); },
      [](const auto&, const auto& y) { return y; });
}

// d log(x) = 1 / x
template <typename T>
Var<T> log(const Var<T>& x) {
  return unary(
      "log", x, [](const auto& v) { return v.log(); },
      [](const auto& v, const auto&) { return v.inverse(); });
}

// d sqrt(x) = 1 / (2 y); infinite at 0, as in PyTorch.
template <typename T>
Var<T> sqrt(const Var<T>& x) {
  return unary(
      "sqrt", x, [](const auto& v) { return v.sqrt(); },
      [](const auto&, const auto& y) { return T(0.5) * y.inverse(); });
}

// d x^e = e x^(e - 1)
template <typename T>
Var<T> pow(const Var<T>& x, T exponent) {
  return unary(
      "pow", x, [exponent](const auto& v) { return v.pow(exponent); },
      [exponent](const auto& v, const auto&) { return exponent * v.pow(exponent - T(1)); });
}

// d |x| = sign(x), 0 at 0
template <typename T>
Var<T> abs(const Var<T>& x) {
  return unary(
      "abs", x, [](const auto& v) { return v.abs(); },
      [](const auto& v, const auto&) { return v.sign(); });
}

// d clamp(x, lo, hi) = lo <= x <= hi
template <typename T>
Var<T> clamp(const Var<T>& x, T lo, T hi) {
  core::check(lo <= hi, "clamp: lower bound {} above upper bound {}", lo, hi);
  return unary(
      "clamp", x, [lo, hi](const auto& v) { return v.max(lo).min(hi); },
      [lo, hi](const auto& v, const auto&) { return (v >= lo && v <= hi).template cast<T>(); });
}

// asin(clamp(x, -1, 1)); derivative see asin_derivative.
template <typename T>
Var<T> asin(const Var<T>& x) {
  return unary(
      "asin", x, [](const auto& v) { return v.max(T(-1)).min(T(1)).asin(); },
      [](const auto& v, const auto&) { return asin_derivative<T>(v); });
}

// acos(clamp(x, -1, 1)); d acos = -d asin.
template <typename T>
Var<T> acos(const Var<T>& x) {
  return unary(
      "acos", x, [](const auto& v) { return v.max(T(-1)).min(T(1)).acos(); },
      [](const auto& v, const auto&) { return -asin_derivative<T>(v); });
}

#define SIXPACK_INSTANTIATE(T)                           \
  template Var<T> add(const Var<T>&, const Var<T>&);     \
  template Var<T> sub(const Var<T>&, const Var<T>&);     \
  template Var<T> mul(const Var<T>&, const Var<T>&);     \
  template Var<T> div(const Var<T>&, const Var<T>&);     \
  template Var<T> minimum(const Var<T>&, const Var<T>&); \
  template Var<T> maximum(const Var<T>&, const Var<T>&); \
  template Var<T> atan2(const Var<T>&, const Var<T>&);   \
  template Var<T> neg(const Var<T>&);                    \
  template Var<T> scale(const Var<T>&, T);               \
  template Var<T> add_scalar(const Var<T>&, T);          \
  template Var<T> relu(const Var<T>&);                   \
  template Var<T> leaky_relu(const Var<T>&, T);          \
  template Var<T> sigmoid(const Var<T>&);                \
  template Var<T> tanh(const Var<T>&);                   \
  template Var<T> exp(const Var<T>&);                    \
  template Var<T> log(const Var<T>&);                    \
  template Var<T> sqrt(const Var<T>&);                   \
  template Var<T> pow(const Var<T>&, T);                 \
  template Var<T> abs(const Var<T>&);                    \
  template Var<T> clamp(const Var<T>&, T, T);            \
  template Var<T> asin(const Var<T>&);                   \
  template Var<T> acos(const Var<T>&);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
