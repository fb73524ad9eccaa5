#pragma once
// Tensor<T>: a contiguous, row-major, owning array of up to 4 dimensions with cheap Eigen views.
// float trains the network; double runs the gradient checks.
#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <new>
#include <string>
#include <utility>
#include <vector>

namespace sixpack::core {

using Shape = std::vector<int64_t>;

std::string shape_string(const Shape& shape);  // "[2, 3]"
int64_t shape_numel(const Shape& shape);

// Every tensor starts on a 64-byte boundary. Eigen's vectorised kernels peel a misaligned head
// off scalar-wise, so with malloc's 16-byte alignment the summation order (and the last bits of
// every reduction) would depend on where the allocator happened to put the data: runs with the
// same seed would differ. Aligned storage makes them bit-identical.
template <typename T>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  AlignedAllocator() = default;
  template <typename U>
  explicit AlignedAllocator(const AlignedAllocator<U>& /*other*/) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, size_t /*n*/) { ::operator delete(p, kAlignment); }
  // Default-initialises (leaves scalars unset) where std::vector would zero them, so that
  // Tensor::uninitialized skips a pass over memory that is about to be overwritten. Construction
  // with arguments (fills, copies) falls back to std::allocator_traits' own placement new.
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  bool operator==(const AlignedAllocator& /*other*/) const { return true; }
};

template <typename T>
class Tensor {
 public:
  using Scalar = T;
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using ArrayMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
  using ConstArrayMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

  Tensor() = default;
  explicit Tensor(Shape shape, T fill = T(0));
  Tensor(Shape shape, std::vector<T> values);  // values.size() must equal the shape's numel
  // Storage left unset: only for results that are written in full before anything reads them.
  static Tensor uninitialized(const Shape& shape);

  const Shape& shape() const { return shape_; }
  int dim() const { return static_cast<int>(shape_.size()); }
  int64_t size(int axis) const;  // negative axes count from the end
  int64_t numel() const { return static_cast<int64_t>(data_.size()); }
  bool empty() const { return data_.empty(); }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T> values() const { return {data_.begin(), data_.end()}; }  // a copy
  T& operator[](int64_t i) { return data_[static_cast<size_t>(i)]; }
  const T& operator[](int64_t i) const { return data_[static_cast<size_t>(i)]; }

  // Element access by full index, e.g. t.at({i, j}).
  T& at(std::initializer_list<int64_t> index);
  const T& at(std::initializer_list<int64_t> index) const;

  // 2-D view [rows, cols]: rows = product of all but the last dimension (1-D: [1, n]).
  MatrixMap matrix();
  ConstMatrixMap matrix() const;
  // View with an explicit row count; rows * cols must equal numel.
  MatrixMap matrix(int64_t rows, int64_t cols);
  ConstMatrixMap matrix(int64_t rows, int64_t cols) const;
  ArrayMap array() { return ArrayMap(data_.data(), numel()); }
  ConstArrayMap array() const { return ConstArrayMap(data_.data(), numel()); }

  Tensor reshaped(const Shape& shape) const;  // same data, new shape (numel must agree)
  void fill(T value);
  template <typename U>
  Tensor<U> cast() const {
    std::vector<U> out(data_.begin(), data_.end());
    return Tensor<U>(shape_, std::move(out));
  }

 private:
  int64_t offset(std::initializer_list<int64_t> index) const;
  Shape shape_;
  std::vector<T, AlignedAllocator<T>> data_;
};

extern template class Tensor<float>;
extern template class Tensor<double>;

}  // namespace sixpack::core
