#pragma once
// Internal helpers shared by the ops_*.cpp files; not part of the public API.
#include <Eigen/Core>

#include "autograd/product_threads.h"
#include "autograd/variable.h"
#include "core/errors.h"

namespace sixpack::autograd::detail {

// Products below this many multiply-adds stay on one thread: handing half to the other costs
// about as much.
inline constexpr double kSplitMultiplyAdds = 1 << 17;

// Runs part(begin, count) over the rows of a [rows, cols] product of depth `depth`: once over all
// rows, or, when product_threads() is 2 and the product is large, over two halves (run_halves).
// Eigen computes a row-major product as its column-major transpose, whose micro-kernel takes 4
// columns (8 with AVX-512) at a time and sums each over depth blocks that depend on the depth
// only; a split at a multiple of 8 rows therefore sums every element in the same order as one
// thread does, and the bits are the same.
template <typename Part>
void split_rows(Eigen::Index rows, Eigen::Index cols, Eigen::Index depth, const Part& part) {
  const Eigen::Index half = rows / 16 * 8;
  const double work =
      static_cast<double>(rows) * static_cast<double>(cols) * static_cast<double>(depth);
  if (product_threads() < 2 || half == 0 || work < kSplitMultiplyAdds) {
    part(Eigen::Index{0}, rows);
    return;
  }
  run_halves([&](int h) { part(h == 0 ? 0 : half, h == 0 ? half : rows - half); });
}

// dst = a * b, dst row-major and sized, aliasing neither.
template <typename Dst, typename A, typename B>
void assign_product(Dst&& dst, const A& a, const B& b) {
  split_rows(dst.rows(), dst.cols(), a.cols(), [&](Eigen::Index begin, Eigen::Index count) {
    dst.middleRows(begin, count).noalias() = a.middleRows(begin, count) * b;
  });
}

// dst += a * b, the same way.
template <typename Dst, typename A, typename B>
void add_product(Dst&& dst, const A& a, const B& b) {
  split_rows(dst.rows(), dst.cols(), a.cols(), [&](Eigen::Index begin, Eigen::Index count) {
    dst.middleRows(begin, count).noalias() += a.middleRows(begin, count) * b;
  });
}

// `axis` (negative counts from the end) as an index into `shape`; throws naming the op.
inline int normalize_axis(const char* op, int axis, const Shape& shape) {
  const int d = static_cast<int>(shape.size());
  const int a = axis < 0 ? axis + d : axis;
  core::check(a >= 0 && a < d, "{}: axis {} out of range for shape {}", op, axis,
              core::shape_string(shape));
  return a;
}

// A row-major tensor seen as [outer, n, inner] around one axis of length n. Its "lanes" (the
// n-vectors along the axis) are handed out as the columns of [n, cols] matrices, `blocks` of
// them: one matrix over all lanes when inner == 1 (the contiguous case), else one per outer index.
struct AxisView {
  int64_t outer = 1, n = 1, inner = 1;
  AxisView(const Shape& shape, int axis) {
    for (int i = 0; i < axis; ++i) outer *= shape[i];
    n = shape[axis];
    for (size_t i = axis + 1; i < shape.size(); ++i) inner *= shape[i];
  }
  int64_t blocks() const { return inner == 1 ? 1 : outer; }
  int64_t cols() const { return inner == 1 ? outer : inner; }
};

using LaneStride = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Lanes = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>, 0, LaneStride>;
template <typename T>
using ConstLanes =
    Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>, 0, LaneStride>;

// Block b of the lanes of `data` (laid out as `v`) as an [n, cols] matrix, one lane per column.
template <typename T>
Lanes<T> lanes(T* data, const AxisView& v, int64_t b) {
  return Lanes<T>(data + b * v.n * v.inner, v.n, v.cols(),
                  LaneStride(v.inner == 1 ? v.n : 1, v.inner));
}
template <typename T>
ConstLanes<T> lanes(const T* data, const AxisView& v, int64_t b) {
  return ConstLanes<T>(data + b * v.n * v.inner, v.n, v.cols(),
                       LaneStride(v.inner == 1 ? v.n : 1, v.inner));
}

}  // namespace sixpack::autograd::detail
