#pragma once
// Named trainable tensors of a model, in registration order, and their checkpoint I/O in the
// safetensors format (see core/safetensors.h).
#include <map>
#include <string>
#include <vector>

#include "autograd/variable.h"

namespace sixpack::autograd {

template <typename T>
class ParameterStore {
 public:
  // Registers a trainable leaf; a duplicate name is an error.
  Var<T> add(const std::string& name, Tensor<T> initial);
  const Var<T>& get(const std::string& name) const;  // unknown name: error naming it
  const std::vector<std::string>& names() const { return names_; }
  std::vector<Var<T>> all() const;
  size_t count() const { return names_.size(); }
  int64_t total_elements() const;
  void zero_grad();

  // Tensors by name (values only), e.g. to write a checkpoint with extra entries.
  std::map<std::string, Tensor<T>> values() const;
  // Copies values in; every registered name must be present with the same shape (error names
  // the file, the tensor and both shapes). Extra entries are ignored only if `allow_extra`.
  void assign(const std::map<std::string, Tensor<T>>& values, const std::string& source,
              bool allow_extra = true);

 private:
  std::vector<std::string> names_;
  std::map<std::string, Var<T>> vars_;
};

extern template class ParameterStore<float>;
extern template class ParameterStore<double>;

}  // namespace sixpack::autograd
