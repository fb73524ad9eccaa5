// Shape ops: they move entries around, so each backward moves the gradient back the same way.
#include <numeric>
#include <utility>

#include "autograd/op_helpers.h"
#include "autograd/ops.h"

namespace sixpack::autograd {

namespace {

using detail::AxisView;

template <typename T>
using ConstVector = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;
template <typename T>
using Vector = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;

// out[i_0, .., i_k] = x[i at positions axes]: out axis i is x axis axes[i].
template <typename T>
Tensor<T> permuted(const Tensor<T>& x, const std::vector<int>& axes) {
  const size_t n = axes.size();
  Shape shape(n);
  std::vector<int64_t> x_stride(x.dim(), 1), stride(n);
  for (int i = x.dim() - 1; i > 0; --i) x_stride[i - 1] = x_stride[i] * x.shape()[i];
  for (size_t i = 0; i < n; ++i) {
    shape[i] = x.shape()[axes[i]];
    stride[i] = x_stride[axes[i]];
  }
  auto out = Tensor<T>::uninitialized(shape);
  std::vector<int64_t> index(n, 0);
  int64_t off = 0;  // offset in x of out's current index, updated incrementally
  for (int64_t k = 0; k < out.numel(); ++k) {
    out[k] = x[off];
    for (size_t i = n; i-- > 0;) {
      off += stride[i];
      if (++index[i] < shape[i]) break;
      off -= stride[i] * shape[i];
      index[i] = 0;
    }
  }
  return out;
}

// permute under the name `op`; backward permutes g by the inverse permutation.
template <typename T>
Var<T> permute_as(const char* op, const Var<T>& x, std::vector<int> axes) {
  core::check(static_cast<int>(axes.size()) == x.dim(), "{}: {} axes for shape {}", op, axes.size(),
              core::shape_string(x.shape()));
  std::vector<int> inverse(axes.size(), -1);
  for (size_t i = 0; i < axes.size(); ++i) {
    const int a = detail::normalize_axis(op, axes[i], x.shape());
    core::check(inverse[a] < 0, "{}: axis {} repeated for shape {}", op, axes[i],
                core::shape_string(x.shape()));
    inverse[a] = static_cast<int>(i);
    axes[i] = a;
  }
  return make_result<T>(op, permuted(x.value(), axes), {x}, [inverse](Node<T>& n) {
    n.inputs[0]->grad_buffer().array() += permuted(n.grad, inverse).array();
  });
}

// out[.., j, ..] = x[.., index[j], ..] along `axis` (any index list, repeats allowed);
// backward scatters: dx[.., index[j], ..] += g[.., j, ..].
template <typename T>
Var<T> gather(const char* op, const Var<T>& x, int axis, std::vector<int64_t> index) {
  const int a = detail::normalize_axis(op, axis, x.shape());
  const AxisView v(x.shape(), a);
  for (int64_t i : index) {
    core::check(i >= 0 && i < v.n, "{}: index {} out of range for axis {} of shape {}", op, i, axis,
                core::shape_string(x.shape()));
  }
  const int64_t k = static_cast<int64_t>(index.size());
  Shape shape = x.shape();
  shape[a] = k;
  auto out = Tensor<T>::uninitialized(shape);
  const T* src = x.value().data();
  for (int64_t o = 0; o < v.outer; ++o) {
    for (int64_t j = 0; j < k; ++j) {
      std::copy_n(src + (o * v.n + index[j]) * v.inner, v.inner,
                  out.data() + (o * k + j) * v.inner);
    }
  }
  return make_result<T>(op, std::move(out), {x}, [v, k, index = std::move(index)](Node<T>& n) {
    T* gx = n.inputs[0]->grad_buffer().data();
    const T* g = std::as_const(n.grad).data();
    for (int64_t o = 0; o < v.outer; ++o) {
      for (int64_t j = 0; j < k; ++j) {
        Vector<T>(gx + (o * v.n + index[j]) * v.inner, v.inner) +=
            ConstVector<T>(g + (o * k + j) * v.inner, v.inner);
      }
    }
  });
}

}  // namespace

// Same data, new shape; one entry may be -1 (inferred). dx = g reshaped back.
template <typename T>
Var<T> reshape(const Var<T>& x, Shape shape) {
  int64_t known = 1;
  int inferred = -1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      core::check(inferred < 0, "reshape: more than one -1 in {}", core::shape_string(shape));
      inferred = static_cast<int>(i);
    } else {
      core::check(shape[i] >= 0, "reshape: negative size in {}", core::shape_string(shape));
      known *= shape[i];
    }
  }
  if (inferred >= 0 && known > 0 && x.numel() % known == 0) shape[inferred] = x.numel() / known;
  core::check(inferred < 0 || shape[inferred] >= 0, "reshape: cannot reshape {} to {}",
              core::shape_string(x.shape()), core::shape_string(shape));
  core::check(core::shape_numel(shape) == x.numel(), "reshape: cannot reshape {} to {}",
              core::shape_string(x.shape()), core::shape_string(shape));
  return make_result<T>("reshape", x.value().reshaped(shape), {x},
                        [](Node<T>& n) { n.inputs[0]->grad_buffer().array() += n.grad.array(); });
}

// Swaps the last two axes.
template <typename T>
Var<T> transpose(const Var<T>& x) {
  core::check(x.dim() >= 2, "transpose: needs at least 2 axes, got shape {}",
              core::shape_string(x.shape()));
  std::vector<int> axes(x.dim());
  std::iota(axes.begin(), axes.end(), 0);
  std::swap(axes[x.dim() - 2], axes[x.dim() - 1]);
  return permute_as("transpose", x, std::move(axes));
}

template <typename T>
Var<T> permute(const Var<T>& x, std::vector<int> axes) {
  return permute_as("permute", x, std::move(axes));
}

// Joins along `axis`; the other sizes must agree. Each input's gradient is its slab of g.
template <typename T>
Var<T> concat(const std::vector<Var<T>>& xs, int axis) {
  core::check(!xs.empty(), "concat: no inputs");
  const Shape& first = xs[0].shape();
  const int a = detail::normalize_axis("concat", axis, first);
  Shape shape = first;
  shape[a] = 0;
  std::vector<int64_t> sizes;  // each input's slab per outer index: size along axis * inner
  for (const auto& x : xs) {
    Shape s = x.shape();
    const bool same_rank = s.size() == first.size();
    if (same_rank) s[a] = first[a];
    core::check(same_rank && s == first, "concat: shapes {} and {} differ off axis {}",
                core::shape_string(first), core::shape_string(x.shape()), axis);
    shape[a] += x.shape()[a];
    const AxisView v(x.shape(), a);
    sizes.push_back(v.n * v.inner);
  }
  const int64_t outer = AxisView(shape, a).outer;
  auto out = Tensor<T>::uninitialized(shape);
  T* dst = out.data();
  for (int64_t o = 0; o < outer; ++o) {
    for (size_t i = 0; i < xs.size(); dst += sizes[i], ++i) {
      std::copy_n(xs[i].value().data() + o * sizes[i], sizes[i], dst);
    }
  }
  return make_result<T>("concat", std::move(out), xs, [outer, sizes](Node<T>& n) {
    const T* g = std::as_const(n.grad).data();
    for (int64_t o = 0; o < outer; ++o) {
      for (size_t i = 0; i < sizes.size(); g += sizes[i], ++i) {
        Node<T>& x = *n.inputs[i];
        if (x.requires_grad) {
          Vector<T>(x.grad_buffer().data() + o * sizes[i], sizes[i]) += ConstVector<T>(g, sizes[i]);
        }
      }
    }
  });
}

// Entries [start, end) along `axis`; negative bounds count from the end.
template <typename T>
Var<T> slice(const Var<T>& x, int axis, int64_t start, int64_t end) {
  const int64_t n = x.size(detail::normalize_axis("slice", axis, x.shape()));
  const int64_t s = start < 0 ? start + n : start;
  const int64_t e = end < 0 ? end + n : end;
  core::check(0 <= s && s <= e && e <= n,
              "slice: range [{}, {}) out of bounds for axis {} of shape {}", start, end, axis,
              core::shape_string(x.shape()));
  std::vector<int64_t> index(e - s);
  std::iota(index.begin(), index.end(), s);
  return gather("slice", x, axis, std::move(index));
}

template <typename T>
Var<T> index_select(const Var<T>& x, int axis, const std::vector<int64_t>& index) {
  return gather("index_select", x, axis, index);
}

#define SIXPACK_INSTANTIATE(T)                                 \
  template Var<T> reshape(const Var<T>&, Shape);               \
  template Var<T> transpose(const Var<T>&);                    \
  template Var<T> permute(const Var<T>&, std::vector<int>);    \
  template Var<T> concat(const std::vector<Var<T>>&, int);     \
  template Var<T> slice(const Var<T>&, int, int64_t, int64_t); \
  template Var<T> index_select(const Var<T>&, int, const std::vector<int64_t>&);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
