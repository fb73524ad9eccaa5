// Image ops: conv2d (im2col + GEMM) and bilinear upsampling sampled at given pixels.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <type_traits>
#include <utility>

#include "autograd/op_helpers.h"
#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {

namespace {

using core::shape_string;

template <typename T>
using MatrixMap = typename Tensor<T>::MatrixMap;
template <typename T>
using ConstMatrixMap = typename Tensor<T>::ConstMatrixMap;

struct ConvGeometry {
  int64_t batch, c_in, h, w, c_out, k, stride, pad, h_out, w_out;
  int64_t rows() const { return c_in * k * k; }   // im2col rows: (c, ky, kx)
  int64_t cols() const { return h_out * w_out; }  // im2col columns: (oy, ox)
  int64_t image() const { return c_in * h * w; }
  // A 1x1 kernel with stride 1 and no padding needs no im2col: the image is the column matrix.
  bool identity() const { return k == 1 && stride == 1 && pad == 0; }
};

// x: [B, C_in, H, W], w: [C_out, C_in, k, k] (checked by the caller).
ConvGeometry conv_geometry(const Shape& x, const Shape& w, int stride, int padding) {
  ConvGeometry g{x[0], x[1], x[2], x[3], w[0], w[2], stride, padding, 0, 0};
  core::check(g.h + 2 * g.pad >= g.k && g.w + 2 * g.pad >= g.k,
              "conv2d: kernel {} larger than padded input {} (padding {})", g.k, shape_string(x),
              padding);
  g.h_out = (g.h + 2 * g.pad - g.k) / g.stride + 1;
  g.w_out = (g.w + 2 * g.pad - g.k) / g.stride + 1;
  return g;
}

// cols[(c k + ky) k + kx, oy w_out + ox] = x[c, oy stride - pad + ky, ox stride - pad + kx]
// (0 outside the image), for one image. kAdjoint runs the transpose instead: x[...] += cols[...].
template <bool kAdjoint, typename T>
void im2col(const ConvGeometry& g, std::conditional_t<kAdjoint, T*, const T*> x,
            std::conditional_t<kAdjoint, const T*, T*> cols) {
  for (int64_t c = 0; c < g.c_in; ++c) {
    for (int64_t ky = 0; ky < g.k; ++ky) {
      for (int64_t kx = 0; kx < g.k; ++kx) {
        // Output columns whose tap lands inside the image: 0 <= ox stride - pad + kx < w.
        const int64_t ox_lo =
            std::clamp<int64_t>((g.pad - kx + g.stride - 1) / g.stride, 0, g.w_out);
        const int64_t last = g.w - 1 + g.pad - kx;  // ox stride <= last
        const int64_t ox_hi =
            std::clamp<int64_t>(last < 0 ? 0 : last / g.stride + 1, ox_lo, g.w_out);
        for (int64_t oy = 0; oy < g.h_out; ++oy) {
          auto* col = cols + (((c * g.k + ky) * g.k + kx) * g.h_out + oy) * g.w_out;
          const int64_t iy = oy * g.stride - g.pad + ky;
          if (iy < 0 || iy >= g.h) {
            if constexpr (!kAdjoint) std::fill_n(col, g.w_out, T(0));
            continue;
          }
          const int64_t row = (c * g.h + iy) * g.w - g.pad + kx;  // x index of ox = 0
          if constexpr (kAdjoint) {
            for (int64_t ox = ox_lo; ox < ox_hi; ++ox) x[row + ox * g.stride] += col[ox];
          } else {
            std::fill_n(col, ox_lo, T(0));
            if (g.stride == 1) {  // a contiguous run: copied as a block
              std::copy(x + row + ox_lo, x + row + ox_hi, col + ox_lo);
            } else {
              for (int64_t ox = ox_lo; ox < ox_hi; ++ox) col[ox] = x[row + ox * g.stride];
            }
            std::fill(col + ox_hi, col + g.w_out, T(0));
          }
        }
      }
    }
  }
}

}  // namespace

// x: [B, C_in, H, W], w: [C_out, C_in, k, k], b: [C_out] or undefined -> y: [B, C_out, H', W'].
// Per image, with X = im2col(x_b): [C_in k k, H' W'] and W: [C_out, C_in k k],
//   Y = W X + b;  dW += G X^T;  db += rowsum(G);  dx_b += im2col^T(W^T G).
template <typename T>
Var<T> conv2d(const Var<T>& x, const Var<T>& w, const Var<T>& b, int stride, int padding) {
  core::check(x.dim() == 4 && w.dim() == 4 && w.size(1) == x.size(1) && w.size(2) == w.size(3),
              "conv2d: input {} does not match weight {} (expected [B, C, H, W], [O, C, k, k])",
              shape_string(x.shape()), shape_string(w.shape()));
  const bool has_bias = b.defined();
  core::check(!has_bias || b.shape() == Shape{w.size(0)}, "conv2d: bias {} for weight {}",
              has_bias ? shape_string(b.shape()) : "", shape_string(w.shape()));
  core::check(stride >= 1 && padding >= 0, "conv2d: bad stride {} or padding {}", stride, padding);
  const ConvGeometry g = conv_geometry(x.shape(), w.shape(), stride, padding);

  // The column matrices of all images, kept for dW (empty when the image is its own column).
  auto cols = std::make_shared<Tensor<T>>(
      Tensor<T>::uninitialized(g.identity() ? Shape{} : Shape{g.batch, g.rows(), g.cols()}));
  const auto col_matrix = [g, cols](const Tensor<T>& xv, int64_t i) {
    const T* p = g.identity() ? xv.data() + i * g.image() : cols->data() + i * g.rows() * g.cols();
    return ConstMatrixMap<T>(p, g.rows(), g.cols());
  };
  const auto wm = w.value().matrix(g.c_out, g.rows());
  auto out = Tensor<T>::uninitialized({g.batch, g.c_out, g.h_out, g.w_out});
  for (int64_t i = 0; i < g.batch; ++i) {
    if (!g.identity()) {
      im2col<false, T>(g, x.value().data() + i * g.image(), cols->data() + i * g.rows() * g.cols());
    }
    MatrixMap<T> y(out.data() + i * g.c_out * g.cols(), g.c_out, g.cols());
    detail::assign_product(y, wm, col_matrix(x.value(), i));
    if (has_bias) y.colwise() += b.value().array().matrix();
  }

  std::vector<Var<T>> inputs{x, w};
  if (has_bias) inputs.push_back(b);
  return make_result<T>(
      "conv2d", std::move(out), std::move(inputs), [g, has_bias, col_matrix](Node<T>& node) {
        Node<T>& nx = *node.inputs[0];
        Node<T>& nw = *node.inputs[1];
        const auto wm = std::as_const(nw.value).matrix(g.c_out, g.rows());
        typename Tensor<T>::Matrix dcols;
        for (int64_t i = 0; i < g.batch; ++i) {
          const ConstMatrixMap<T> gy(node.grad.data() + i * g.c_out * g.cols(), g.c_out, g.cols());
          if (nw.requires_grad) {
            detail::add_product(nw.grad_buffer().matrix(g.c_out, g.rows()), gy,
                                col_matrix(nx.value, i).transpose());
          }
          if (has_bias && node.inputs[2]->requires_grad) {
            node.inputs[2]->grad_buffer().matrix().transpose() += gy.rowwise().sum();
          }
          if (!nx.requires_grad) continue;
          T* dx = nx.grad_buffer().data() + i * g.image();
          if (g.identity()) {
            detail::add_product(MatrixMap<T>(dx, g.rows(), g.cols()), wm.transpose(), gy);
          } else {
            dcols.resize(g.rows(), g.cols());
            detail::assign_product(dcols, wm.transpose(), gy);
            im2col<true, T>(g, dx, dcols.data());
          }
        }
      });
}

namespace {

// Source taps of one output index along an axis (PyTorch, align_corners=false):
// src = max((dst + 0.5) / f - 0.5, 0), i0 = floor(src), i1 = min(i0 + 1, n - 1), w1 = src - i0.
struct Tap {
  int64_t i0, i1;
  double w1;
};

std::vector<Tap> bilinear_taps(int64_t n, int factor) {
  std::vector<Tap> taps(static_cast<size_t>(n * factor));
  for (int64_t dst = 0; dst < n * factor; ++dst) {
    const double src = std::max((dst + 0.5) / factor - 0.5, 0.0);
    const auto i0 = static_cast<int64_t>(src);
    taps[static_cast<size_t>(dst)] = {i0, std::min(i0 + 1, n - 1), src - static_cast<double>(i0)};
  }
  return taps;
}

// The 4 source taps (in_index, weight) of the output pixel with taps y, x; w_in: input width.
std::array<std::pair<int64_t, double>, 4> pixel_taps(const Tap& y, const Tap& x, int64_t w_in) {
  return {{{y.i0 * w_in + x.i0, (1 - y.w1) * (1 - x.w1)},
           {y.i0 * w_in + x.i1, (1 - y.w1) * x.w1},
           {y.i1 * w_in + x.i0, y.w1 * (1 - x.w1)},
           {y.i1 * w_in + x.i1, y.w1 * x.w1}}};
}

}  // namespace

// x: [C, H, W], pixels: N indices into the upsampled [f H, f W] plane -> y: [N, C],
// y[n, c] = sum over pixel n's taps of w x[c, i]; dx[c, i] += w g[n, c].
template <typename T>
Var<T> upsample_bilinear_at(const Var<T>& x, int factor, const std::vector<int64_t>& pixels) {
  core::check(x.dim() == 3 && factor >= 1,
              "upsample_bilinear_at: expected [C, H, W] and factor >= 1, got {} and {}",
              shape_string(x.shape()), factor);
  const int64_t channels = x.size(0), h = x.size(1), w = x.size(2), wide = w * factor;
  const int64_t in_plane = h * w, out_plane = h * factor * wide;
  const auto n = static_cast<int64_t>(pixels.size());
  for (int64_t p : pixels) {
    core::check(p >= 0 && p < out_plane,
                "upsample_bilinear_at: pixel {} outside the {}x{} upsampled plane", p, h * factor,
                wide);
  }
  const auto ty = bilinear_taps(h, factor), tx = bilinear_taps(w, factor);
  const auto taps_of = [=](int64_t p) {
    return pixel_taps(ty[static_cast<size_t>(p / wide)], tx[static_cast<size_t>(p % wide)], w);
  };
  auto out = Tensor<T>::uninitialized({n, channels});
  for (int64_t i = 0; i < n; ++i) {
    const auto taps = taps_of(pixels[static_cast<size_t>(i)]);
    for (int64_t c = 0; c < channels; ++c) {
      const T* in = x.value().data() + c * in_plane;
      T sum = 0;
      for (const auto& [source, weight] : taps) sum += T(weight) * in[source];
      out.data()[i * channels + c] = sum;
    }
  }
  // Backward walks the points stably sorted by pixel: each pixel's gradient row sums its points in
  // point order, and pixels come in raster order. These are the same sums, in the same order, as
  // the backward of a dense upsampling followed by a gather, without the dense planes. The order
  // is found there, not here: tracking runs this forward on every frame without a gradient.
  return make_result<T>(
      "upsample_bilinear_at", std::move(out), {x}, [=, pixels = pixels](Node<T>& node) {
        std::vector<size_t> order(pixels.size());
        std::iota(order.begin(), order.end(), size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return pixels[a] < pixels[b]; });
        const T* g = std::as_const(node.grad).data();
        T* dx = node.inputs[0]->grad_buffer().data();
        std::vector<T> row(static_cast<size_t>(channels));  // one pixel's summed gradient
        for (size_t i = 0; i < order.size();) {
          const int64_t p = pixels[order[i]];
          std::fill(row.begin(), row.end(), T(0));
          for (; i < order.size() && pixels[order[i]] == p; ++i) {
            const T* gi = g + static_cast<int64_t>(order[i]) * channels;
            for (int64_t c = 0; c < channels; ++c) row[static_cast<size_t>(c)] += gi[c];
          }
          for (const auto& [source, weight] : taps_of(p)) {
            for (int64_t c = 0; c < channels; ++c) {
              dx[c * in_plane + source] += T(weight) * row[static_cast<size_t>(c)];
            }
          }
        }
      });
}

#define SIXPACK_INSTANTIATE(T)                                                   \
  template Var<T> conv2d(const Var<T>&, const Var<T>&, const Var<T>&, int, int); \
  template Var<T> upsample_bilinear_at(const Var<T>&, int, const std::vector<int64_t>&);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
