#include "core/tensor.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/errors.h"

namespace sixpack::core {

std::string shape_string(const Shape& shape) { return fmt::format("[{}]", fmt::join(shape, ", ")); }

int64_t shape_numel(const Shape& shape) {
  int64_t n = 1;
  for (int64_t d : shape) {
    check(d >= 0, "tensor: negative dimension in shape {}", shape_string(shape));
    n *= d;
  }
  return n;
}

namespace {
void check_rank(const Shape& shape) {
  check(shape.size() <= 4, "tensor: at most 4 dimensions are supported, got shape {}",
        shape_string(shape));
}
}  // namespace

template <typename T>
Tensor<T>::Tensor(Shape shape, T fill) : shape_(std::move(shape)) {
  check_rank(shape_);
  data_.assign(static_cast<size_t>(shape_numel(shape_)), fill);
}

template <typename T>
Tensor<T> Tensor<T>::uninitialized(const Shape& shape) {
  check_rank(shape);
  Tensor<T> t;
  t.data_.resize(static_cast<size_t>(shape_numel(shape)));
  t.shape_ = shape;
  return t;
}

template <typename T>
Tensor<T>::Tensor(Shape shape, std::vector<T> values)
    : shape_(std::move(shape)), data_(values.begin(), values.end()) {
  check_rank(shape_);
  check(shape_numel(shape_) == numel(), "tensor: {} values do not fill shape {}", numel(),
        shape_string(shape_));
}

template <typename T>
int64_t Tensor<T>::size(int axis) const {
  const int d = dim();
  const int a = axis < 0 ? axis + d : axis;
  check(a >= 0 && a < d, "tensor: axis {} out of range for shape {}", axis, shape_string(shape_));
  return shape_[static_cast<size_t>(a)];
}

template <typename T>
int64_t Tensor<T>::offset(std::initializer_list<int64_t> index) const {
  check(index.size() == shape_.size(), "tensor: index of rank {} into shape {}", index.size(),
        shape_string(shape_));
  int64_t off = 0;
  size_t axis = 0;
  for (int64_t i : index) {
    check(i >= 0 && i < shape_[axis], "tensor: index {} out of range on axis {} of shape {}", i,
          axis, shape_string(shape_));
    off = off * shape_[axis] + i;
    ++axis;
  }
  return off;
}

template <typename T>
T& Tensor<T>::at(std::initializer_list<int64_t> index) {
  return data_[static_cast<size_t>(offset(index))];
}

template <typename T>
const T& Tensor<T>::at(std::initializer_list<int64_t> index) const {
  return data_[static_cast<size_t>(offset(index))];
}

template <typename T>
typename Tensor<T>::MatrixMap Tensor<T>::matrix() {
  const int64_t cols = shape_.empty() ? 1 : shape_.back();
  return matrix(cols == 0 ? 0 : numel() / cols, cols);
}

template <typename T>
typename Tensor<T>::ConstMatrixMap Tensor<T>::matrix() const {
  const int64_t cols = shape_.empty() ? 1 : shape_.back();
  return matrix(cols == 0 ? 0 : numel() / cols, cols);
}

template <typename T>
typename Tensor<T>::MatrixMap Tensor<T>::matrix(int64_t rows, int64_t cols) {
  check(rows * cols == numel(), "tensor: cannot view shape {} as [{}, {}]", shape_string(shape_),
        rows, cols);
  return MatrixMap(data_.data(), rows, cols);
}

template <typename T>
typename Tensor<T>::ConstMatrixMap Tensor<T>::matrix(int64_t rows, int64_t cols) const {
  check(rows * cols == numel(), "tensor: cannot view shape {} as [{}, {}]", shape_string(shape_),
        rows, cols);
  return ConstMatrixMap(data_.data(), rows, cols);
}

template <typename T>
Tensor<T> Tensor<T>::reshaped(const Shape& shape) const {
  check(shape_numel(shape) == numel(), "tensor: cannot reshape {} to {}", shape_string(shape_),
        shape_string(shape));
  Tensor<T> out;
  out.shape_ = shape;
  out.data_ = data_;
  return out;
}

template <typename T>
void Tensor<T>::fill(T value) {
  std::fill(data_.begin(), data_.end(), value);
}

template class Tensor<float>;
template class Tensor<double>;

}  // namespace sixpack::core
