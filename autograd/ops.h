#pragma once
// The op library. Every op takes and returns Var<T> (T = float or double), computes its forward
// on whole tensors and records one backward closure. Shapes are checked; a mismatch throws
// core::Error naming the op and the shapes. Axes may be negative (from the end).
//
// Implementations live beside their backward in ops_*.cpp; each op has a gradient check in
// tests/autograd (tests/autograd/op_coverage_test.cpp fails if one is missing).
#include <array>
#include <vector>

#include "autograd/variable.h"

namespace sixpack::autograd {

// ---- elementwise, binary ops broadcast (numpy rules) -------------------------------------------
template <typename T>
Var<T> add(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> sub(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> mul(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> div(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> minimum(const Var<T>& a, const Var<T>& b);  // ties: grad to a
template <typename T>
Var<T> maximum(const Var<T>& a, const Var<T>& b);  // ties: grad to a
template <typename T>
Var<T> neg(const Var<T>& x);
template <typename T>
Var<T> scale(const Var<T>& x, T factor);  // x * factor
template <typename T>
Var<T> add_scalar(const Var<T>& x, T value);  // x + value
template <typename T>
Var<T> relu(const Var<T>& x);
template <typename T>
Var<T> leaky_relu(const Var<T>& x, T slope = T(0.01));
template <typename T>
Var<T> sigmoid(const Var<T>& x);
template <typename T>
Var<T> tanh(const Var<T>& x);
template <typename T>
Var<T> exp(const Var<T>& x);
template <typename T>
Var<T> log(const Var<T>& x);
template <typename T>
Var<T> sqrt(const Var<T>& x);
template <typename T>
Var<T> pow(const Var<T>& x, T exponent);
template <typename T>
Var<T> abs(const Var<T>& x);  // d/dx at 0 is 0
template <typename T>
Var<T> clamp(const Var<T>& x, T lo, T hi);  // grad 0 outside [lo, hi]
template <typename T>
Var<T> asin(const Var<T>& x);  // input clamped to [-1, 1]; grad finite
template <typename T>
Var<T> acos(const Var<T>& x);  // input clamped to [-1, 1]; grad finite
template <typename T>
Var<T> atan2(const Var<T>& y, const Var<T>& x);  // broadcasting

// ---- reductions -------------------------------------------------------------------------------
template <typename T>
Var<T> sum(const Var<T>& x);  // -> [1]
template <typename T>
Var<T> sum(const Var<T>& x, int axis, bool keepdim = false);
template <typename T>
Var<T> mean(const Var<T>& x);  // -> [1]
template <typename T>
Var<T> mean(const Var<T>& x, int axis, bool keepdim = false);
template <typename T>
Var<T> amin(const Var<T>& x, int axis, bool keepdim = false);  // grad to argmin
template <typename T>
Var<T> amax(const Var<T>& x, int axis, bool keepdim = false);  // grad to argmax
template <typename T>
Var<T> softmax(const Var<T>& x, int axis);
template <typename T>
Var<T> log_softmax(const Var<T>& x, int axis);
// Euclidean norm over an axis; the gradient at a zero vector is 0 (finite).
template <typename T>
Var<T> norm(const Var<T>& x, int axis, bool keepdim = false);

// ---- shape ------------------------------------------------------------------------------------
template <typename T>
Var<T> reshape(const Var<T>& x, Shape shape);  // one -1 allowed
template <typename T>
Var<T> transpose(const Var<T>& x);  // swaps the last two axes
template <typename T>
Var<T> permute(const Var<T>& x, std::vector<int> axes);
template <typename T>
Var<T> concat(const std::vector<Var<T>>& xs, int axis);
template <typename T>
Var<T> slice(const Var<T>& x, int axis, int64_t start, int64_t end);
// Picks entries along `axis` by index (repeats allowed; grads of repeats add up).
template <typename T>
Var<T> index_select(const Var<T>& x, int axis, const std::vector<int64_t>& index);

// ---- linear algebra and geometry --------------------------------------------------------------
// [M, K] x [K, N] -> [M, N]; batched [B, M, K] x [B, K, N] -> [B, M, N].
template <typename T>
Var<T> matmul(const Var<T>& a, const Var<T>& b);
// x: [M, C_in], w: [C_out, C_in], b: [C_out] (optional: pass an undefined Var) -> x w^T + b.
template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& w, const Var<T>& b);
// Pairwise Euclidean distances a: [N, D], b: [M, D] -> [N, M]; gradient 0 where a point coincides.
template <typename T>
Var<T> cdist(const Var<T>& a, const Var<T>& b);
// Determinant of [3, 3] -> [1], or [B, 3, 3] -> [B].
template <typename T>
Var<T> det3(const Var<T>& x);

// SVD of a 3x3 matrix X = U diag(S) V^T, S descending. The backward clamps 1/(s_i^2 - s_j^2)
// so repeated singular values give finite (gauge-limited) gradients.
template <typename T>
struct Svd3 {
  Var<T> U, S, V;  // [3, 3], [3], [3, 3]
};
template <typename T>
Svd3<T> svd3(const Var<T>& x);

// The rotation of Kabsch/Arun: for a cross-covariance H = sum_i p_i q_i^T ([3, 3]) returns the
// proper rotation R ([3, 3]) minimising sum ||R p_i - q_i||^2, i.e. R = V diag(1, 1, det(V U^T))
// U^T. Its backward is the gauge-invariant one of the polar factor: finite for repeated singular
// values (it needs only s_i + s_j > 0 after the reflection fix).
template <typename T>
Var<T> kabsch_rotation(const Var<T>& h);

// ---- images -----------------------------------------------------------------------------------
// x: [B, C_in, H, W], w: [C_out, C_in, k, k], b: [C_out] (optional) -> [B, C_out, H', W'],
// H' = (H + 2 padding - k) / stride + 1.
template <typename T>
Var<T> conv2d(const Var<T>& x, const Var<T>& w, const Var<T>& b, int stride, int padding);
// Bilinear upsampling by an integer factor (PyTorch's align_corners=false), evaluated only at
// the given pixels of the upsampled plane, points first: x: [C, H, W], pixels: N indices into
// [fH, fW] -> [N, C]. A dense upsampling would compute all C fH fW values to use N C of them.
template <typename T>
Var<T> upsample_bilinear_at(const Var<T>& x, int factor, const std::vector<int64_t>& pixels);

// ---- operators ------------------------------------------------------------------------------
template <typename T>
Var<T> operator+(const Var<T>& a, const Var<T>& b) {
  return add(a, b);
}
template <typename T>
Var<T> operator-(const Var<T>& a, const Var<T>& b) {
  return sub(a, b);
}
template <typename T>
Var<T> operator*(const Var<T>& a, const Var<T>& b) {
  return mul(a, b);
}
template <typename T>
Var<T> operator/(const Var<T>& a, const Var<T>& b) {
  return div(a, b);
}
template <typename T>
Var<T> operator-(const Var<T>& x) {
  return neg(x);
}

// The op of every graph node the functions above create (neg and mean are made of scale and
// sum), for the coverage test of the gradient-check suite.
const std::vector<const char*>& op_names();

}  // namespace sixpack::autograd
