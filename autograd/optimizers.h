#pragma once
// First-order optimisers over trainable leaves, with PyTorch's update rules, and gradient
// clipping. State (moments, step count) can be saved and restored by parameter name for
// checkpoints.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "autograd/variable.h"

namespace sixpack::autograd {

template <typename T>
struct SgdOptions {
  T lr = T(0.01);
  T momentum = T(0);
  T weight_decay = T(0);  // L2: weight_decay * p added to the gradient
};

// torch.optim.SGD (no dampening, no Nesterov): g = grad + wd p; b = g on the first step, else
// b = momentum b + g; p -= lr b (b = g without momentum).
template <typename T>
class Sgd {
 public:
  Sgd(std::vector<Var<T>> params, SgdOptions<T> options);
  void step();
  void zero_grad();
  int64_t step_count() const { return steps_; }
  T lr() const { return options_.lr; }
  void set_lr(T lr) { options_.lr = lr; }

  // Keys "sgd.step" ([1]) and "sgd.momentum.<name>"; names[i] names params[i].
  std::map<std::string, Tensor<T>> state(const std::vector<std::string>& names) const;
  // Restores what state() wrote; a missing key or a wrong shape is an error naming the key.
  void load_state(const std::map<std::string, Tensor<T>>& state,
                  const std::vector<std::string>& names);

 private:
  std::vector<Var<T>> params_;
  SgdOptions<T> options_;
  std::vector<Tensor<T>> momentum_;
  int64_t steps_ = 0;
};

template <typename T>
struct AdamOptions {
  T lr = T(1e-3);
  T beta1 = T(0.9);
  T beta2 = T(0.999);
  T eps = T(1e-8);
  T weight_decay = T(0);  // L2 added to the gradient, as torch.optim.Adam (not AdamW)
};

// torch.optim.Adam: g = grad + wd p; m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2;
// p -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
template <typename T>
class Adam {
 public:
  Adam(std::vector<Var<T>> params, AdamOptions<T> options);
  void step();
  void zero_grad();
  int64_t step_count() const { return steps_; }
  T lr() const { return options_.lr; }
  void set_lr(T lr) { options_.lr = lr; }

  // Keys "adam.step" ([1]), "adam.m.<name>", "adam.v.<name>"; names[i] names params[i].
  std::map<std::string, Tensor<T>> state(const std::vector<std::string>& names) const;
  void load_state(const std::map<std::string, Tensor<T>>& state,
                  const std::vector<std::string>& names);

 private:
  std::vector<Var<T>> params_;
  AdamOptions<T> options_;
  std::vector<Tensor<T>> m_, v_;
  int64_t steps_ = 0;
};

// Scales all gradients by max_norm / (norm + 1e-6) when their joint 2-norm exceeds max_norm
// (torch.nn.utils.clip_grad_norm_); returns the norm before clipping. A non-finite norm leaves
// the gradients untouched, so the caller can skip the step.
template <typename T>
T clip_grad_norm(const std::vector<Var<T>>& params, T max_norm);

extern template class Sgd<float>;
extern template class Sgd<double>;
extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace sixpack::autograd
