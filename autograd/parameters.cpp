#include "autograd/parameters.h"

#include "core/errors.h"

namespace sixpack::autograd {

template <typename T>
Var<T> ParameterStore<T>::add(const std::string& name, Tensor<T> initial) {
  core::check(!vars_.contains(name), "parameters: duplicate parameter name '{}'", name);
  Var<T> var = parameter(std::move(initial));
  names_.push_back(name);
  vars_.emplace(name, var);
  return var;
}

template <typename T>
const Var<T>& ParameterStore<T>::get(const std::string& name) const {
  const auto it = vars_.find(name);
  core::check(it != vars_.end(), "parameters: unknown parameter '{}'", name);
  return it->second;
}

template <typename T>
std::vector<Var<T>> ParameterStore<T>::all() const {
  std::vector<Var<T>> out;
  out.reserve(names_.size());
  for (const auto& name : names_) out.push_back(vars_.at(name));
  return out;
}

template <typename T>
int64_t ParameterStore<T>::total_elements() const {
  int64_t n = 0;
  for (const auto& [name, var] : vars_) n += var.numel();
  return n;
}

template <typename T>
void ParameterStore<T>::zero_grad() {
  for (auto& [name, var] : vars_) var.zero_grad();
}

template <typename T>
std::map<std::string, Tensor<T>> ParameterStore<T>::values() const {
  std::map<std::string, Tensor<T>> out;
  for (const auto& [name, var] : vars_) out.emplace(name, var.value());
  return out;
}

template <typename T>
void ParameterStore<T>::assign(const std::map<std::string, Tensor<T>>& values,
                               const std::string& source, bool allow_extra) {
  // Validate everything first so a bad checkpoint leaves the parameters untouched.
  for (const auto& name : names_) {
    const auto it = values.find(name);
    core::check(it != values.end(), "{}: missing parameter '{}'", source, name);
    const Shape& expected = vars_.at(name).shape();
    core::check(it->second.shape() == expected, "{}: parameter '{}' has shape {}, expected {}",
                source, name, core::shape_string(it->second.shape()), core::shape_string(expected));
  }
  if (!allow_extra) {
    for (const auto& [name, value] : values) {
      core::check(vars_.contains(name), "{}: unexpected tensor '{}' (not a parameter)", source,
                  name);
    }
  }
  for (auto& [name, var] : vars_) var.mutable_value() = values.at(name);
}

template class ParameterStore<float>;
template class ParameterStore<double>;

}  // namespace sixpack::autograd
