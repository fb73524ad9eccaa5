#pragma once
// Reverse-mode autodiff over whole tensors.
//
// A Var is a handle to a Node: its value, its gradient buffer, and (for op results) the inputs and
// a backward closure that adds this node's gradient into the inputs' gradients. Every op result
// that needs a gradient is recorded on the thread's tape in creation order, which is a
// topological order; backward() walks the tape in reverse and then clears it, which drops the
// closures and the intermediate values of the step (parameters, being leaves, keep theirs).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/tensor.h"

namespace sixpack::autograd {

using core::Shape;
using core::Tensor;

template <typename T>
struct Node {
  Tensor<T> value;
  Tensor<T> grad;  // allocated (zeros, value's shape) on first accumulation
  bool requires_grad = false;
  const char* op = "leaf";
  std::vector<std::shared_ptr<Node>> inputs;
  // Reads this node's grad, accumulates (+=) into inputs[i]->grad where inputs[i]->requires_grad.
  std::function<void(Node&)> backward;

  // The gradient buffer, zero-initialised on first use.
  Tensor<T>& grad_buffer();
  bool has_grad() const { return !grad.empty() || value.numel() == 0; }
};

template <typename T>
class Var {
 public:
  Var() = default;
  explicit Var(Tensor<T> value, bool requires_grad = false);
  explicit Var(std::shared_ptr<Node<T>> node) : node_(std::move(node)) {}

  const Tensor<T>& value() const { return node_->value; }
  Tensor<T>& mutable_value() { return node_->value; }  // for optimisers and loading weights
  const Shape& shape() const { return node_->value.shape(); }
  int dim() const { return node_->value.dim(); }
  int64_t size(int axis) const { return node_->value.size(axis); }
  int64_t numel() const { return node_->value.numel(); }
  bool requires_grad() const { return node_->requires_grad; }
  bool defined() const { return node_ != nullptr; }

  // The accumulated gradient; zeros of the value's shape if nothing has been accumulated.
  const Tensor<T>& grad() const { return node_->grad_buffer(); }
  Tensor<T>& mutable_grad() { return node_->grad_buffer(); }
  void zero_grad();

  const std::shared_ptr<Node<T>>& node() const { return node_; }

 private:
  std::shared_ptr<Node<T>> node_;
};

// A constant (no gradient) and a trainable leaf.
template <typename T>
Var<T> constant(Tensor<T> value) {
  return Var<T>(std::move(value), false);
}
template <typename T>
Var<T> parameter(Tensor<T> value) {
  return Var<T>(std::move(value), true);
}

// Is gradient recording on for this thread? Off inside a NoGradGuard.
bool grad_enabled();

class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

// Builds an op's result. It records a gradient (and joins the tape) only when grad mode is on
// and some input requires a gradient; otherwise the inputs and closure are dropped at once.
template <typename T>
Var<T> make_result(const char* op, Tensor<T> value, std::vector<Var<T>> inputs,
                   std::function<void(Node<T>&)> backward);

// Runs the tape backward from `root`, seeding its gradient with `seed` (default: ones; a
// non-scalar root without a seed is an error), then clears the tape.
template <typename T>
void backward(const Var<T>& root);
template <typename T>
void backward(const Var<T>& root, const Tensor<T>& seed);

// Number of nodes currently on this thread's tape (for tests of memory release).
template <typename T>
size_t tape_size();
// Drops the tape without running it (e.g. after a forward pass whose loss is not used).
template <typename T>
void clear_tape();

// Adds g into x's gradient, first summing g over the axes on which x was broadcast
// (numpy rules: trailing alignment, size-1 or missing axes). The one place broadcasting is undone.
template <typename T>
void accumulate_grad(Node<T>& x, const Tensor<T>& g);

// Broadcast result shape of a and b (numpy rules); throws naming `op` and both shapes.
Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op);

}  // namespace sixpack::autograd
