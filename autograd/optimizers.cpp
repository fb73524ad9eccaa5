#include "autograd/optimizers.h"

#include <cmath>

#include "core/errors.h"

namespace sixpack::autograd {

namespace {

template <typename T>
std::vector<Tensor<T>> zeros_like(const std::vector<Var<T>>& params) {
  std::vector<Tensor<T>> out;
  out.reserve(params.size());
  for (const auto& p : params) out.emplace_back(p.shape());
  return out;
}

// The gradient with L2 weight decay folded in: grad + wd p.
template <typename T>
Tensor<T> decayed_grad(const Var<T>& p, T weight_decay) {
  Tensor<T> g = p.grad();
  if (weight_decay != T(0)) g.array() += weight_decay * p.value().array();
  return g;
}

void check_names(const char* optimizer, size_t params, size_t names) {
  core::check(params == names, "{}: {} names for {} parameters", optimizer, names, params);
}

// Writes buffers[i] under prefix + names[i].
template <typename T>
void save(const std::string& prefix, const std::vector<std::string>& names,
          const std::vector<Tensor<T>>& buffers, std::map<std::string, Tensor<T>>& out) {
  for (size_t i = 0; i < names.size(); ++i) out[prefix + names[i]] = buffers[i];
}

template <typename T>
const Tensor<T>& entry(const std::map<std::string, Tensor<T>>& state, const std::string& key,
                       const Shape& shape) {
  const auto it = state.find(key);
  core::check(it != state.end(), "optimizer state: missing key '{}'", key);
  core::check(it->second.shape() == shape, "optimizer state: '{}' has shape {}, expected {}", key,
              core::shape_string(it->second.shape()), core::shape_string(shape));
  return it->second;
}

// Reads buffers[i] from prefix + names[i], shapes as the buffers already have.
template <typename T>
void load(const std::string& prefix, const std::vector<std::string>& names,
          const std::map<std::string, Tensor<T>>& state, std::vector<Tensor<T>>& buffers) {
  for (size_t i = 0; i < names.size(); ++i) {
    buffers[i] = entry(state, prefix + names[i], buffers[i].shape());
  }
}

template <typename T>
int64_t load_step(const std::map<std::string, Tensor<T>>& state, const std::string& key) {
  const T s = entry(state, key, {1})[0];
  core::check(s >= 0 && s == std::floor(s), "optimizer state: '{}' = {} is not a step count", key,
              s);
  return static_cast<int64_t>(s);
}

}  // namespace

template <typename T>
Sgd<T>::Sgd(std::vector<Var<T>> params, SgdOptions<T> options)
    : params_(std::move(params)), options_(options), momentum_(zeros_like(params_)) {}

template <typename T>
void Sgd<T>::step() {
  for (size_t i = 0; i < params_.size(); ++i) {
    Tensor<T> g = decayed_grad(params_[i], options_.weight_decay);
    if (options_.momentum != T(0)) {
      auto b = momentum_[i].array();
      if (steps_ == 0) {
        b = g.array();
      } else {
        b = options_.momentum * b + g.array();
      }
      params_[i].mutable_value().array() -= options_.lr * b;
    } else {
      params_[i].mutable_value().array() -= options_.lr * g.array();
    }
  }
  ++steps_;
}

template <typename T>
void Sgd<T>::zero_grad() {
  for (auto& p : params_) p.zero_grad();
}

template <typename T>
std::map<std::string, Tensor<T>> Sgd<T>::state(const std::vector<std::string>& names) const {
  check_names("sgd", params_.size(), names.size());
  std::map<std::string, Tensor<T>> out{{"sgd.step", Tensor<T>({1}, static_cast<T>(steps_))}};
  save("sgd.momentum.", names, momentum_, out);
  return out;
}

template <typename T>
void Sgd<T>::load_state(const std::map<std::string, Tensor<T>>& state,
                        const std::vector<std::string>& names) {
  check_names("sgd", params_.size(), names.size());
  load("sgd.momentum.", names, state, momentum_);
  steps_ = load_step(state, "sgd.step");
}

template <typename T>
Adam<T>::Adam(std::vector<Var<T>> params, AdamOptions<T> options)
    : params_(std::move(params)),
      options_(options),
      m_(zeros_like(params_)),
      v_(zeros_like(params_)) {}

template <typename T>
void Adam<T>::step() {
  ++steps_;
  const T c1 = T(1) - std::pow(options_.beta1, static_cast<T>(steps_));
  const T c2 = T(1) - std::pow(options_.beta2, static_cast<T>(steps_));
  for (size_t i = 0; i < params_.size(); ++i) {
    const Tensor<T> g = decayed_grad(params_[i], options_.weight_decay);
    auto m = m_[i].array();
    auto v = v_[i].array();
    m = options_.beta1 * m + (T(1) - options_.beta1) * g.array();
    v = options_.beta2 * v + (T(1) - options_.beta2) * g.array().square();
    params_[i].mutable_value().array() -= options_.lr * (m / c1) / ((v / c2).sqrt() + options_.eps);
  }
}

template <typename T>
void Adam<T>::zero_grad() {
  for (auto& p : params_) p.zero_grad();
}

template <typename T>
std::map<std::string, Tensor<T>> Adam<T>::state(const std::vector<std::string>& names) const {
  check_names("adam", params_.size(), names.size());
  std::map<std::string, Tensor<T>> out{{"adam.step", Tensor<T>({1}, static_cast<T>(steps_))}};
  save("adam.m.", names, m_, out);
  save("adam.v.", names, v_, out);
  return out;
}

template <typename T>
void Adam<T>::load_state(const std::map<std::string, Tensor<T>>& state,
                         const std::vector<std::string>& names) {
  check_names("adam", params_.size(), names.size());
  load("adam.m.", names, state, m_);
  load("adam.v.", names, state, v_);
  steps_ = load_step(state, "adam.step");
}

template <typename T>
T clip_grad_norm(const std::vector<Var<T>>& params, T max_norm) {
  T squared = 0;
  for (const auto& p : params) squared += p.grad().array().square().sum();
  const T total = std::sqrt(squared);
  if (std::isfinite(total) && total > max_norm) {
    const T factor = max_norm / (total + T(1e-6));
    for (auto p : params) p.mutable_grad().array() *= factor;
  }
  return total;
}

template class Sgd<float>;
template class Sgd<double>;
template class Adam<float>;
template class Adam<double>;
template float clip_grad_norm(const std::vector<Var<float>>&, float);
template double clip_grad_norm(const std::vector<Var<double>>&, double);

}  // namespace sixpack::autograd
