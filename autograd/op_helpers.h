#pragma once
// Internal helpers shared by the ops_*.cpp files; not part of the public API.
#include <Eigen/Core>

#include "autograd/variable.h"
#include "core/errors.h"

namespace sixpack::autograd::detail {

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
