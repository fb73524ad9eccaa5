#include "autograd/variable.h"

#include "core/errors.h"

namespace sixpack::autograd {

namespace {
thread_local bool t_grad_enabled = true;

template <typename T>
std::vector<std::shared_ptr<Node<T>>>& tape() {
  thread_local std::vector<std::shared_ptr<Node<T>>> nodes;
  return nodes;
}
}  // namespace

template <typename T>
Tensor<T>& Node<T>::grad_buffer() {
  if (grad.shape() != value.shape()) grad = Tensor<T>(value.shape());
  return grad;
}

template <typename T>
Var<T>::Var(Tensor<T> value, bool requires_grad) : node_(std::make_shared<Node<T>>()) {
  node_->value = std::move(value);
  node_->requires_grad = requires_grad;
}

template <typename T>
void Var<T>::zero_grad() {
  if (!node_->grad.empty()) node_->grad.fill(T(0));
}

bool grad_enabled() { return t_grad_enabled; }

NoGradGuard::NoGradGuard() : previous_(t_grad_enabled) { t_grad_enabled = false; }
NoGradGuard::~NoGradGuard() { t_grad_enabled = previous_; }

template <typename T>
Var<T> make_result(const char* op, Tensor<T> value, std::vector<Var<T>> inputs,
                   std::function<void(Node<T>&)> backward) {
  auto node = std::make_shared<Node<T>>();
  node->value = std::move(value);
  node->op = op;
  bool needs = false;
  if (t_grad_enabled) {
    for (const auto& in : inputs) needs = needs || in.requires_grad();
  }
  if (needs) {
    node->requires_grad = true;
    node->inputs.reserve(inputs.size());
    for (const auto& in : inputs) node->inputs.push_back(in.node());
    node->backward = std::move(backward);
    tape<T>().push_back(node);
  }
  return Var<T>(node);
}

template <typename T>
void backward(const Var<T>& root, const Tensor<T>& seed) {
  core::check(seed.shape() == root.shape(), "backward: seed shape {} does not match root shape {}",
              core::shape_string(seed.shape()), core::shape_string(root.shape()));
  Node<T>& r = *root.node();
  core::check(r.requires_grad, "backward: the root does not require a gradient");
  r.grad_buffer().array() += seed.array();
  auto& nodes = tape<T>();
  // Walk in reverse creation order; a node whose gradient was never touched contributes nothing.
  for (auto it = nodes.rbegin(); it != nodes.rend(); ++it) {
    Node<T>& n = **it;
    if (n.backward && !n.grad.empty()) n.backward(n);
  }
  // Release the step: closures, saved tensors and intermediate gradients go with the nodes.
  for (auto& n : nodes) {
    n->backward = nullptr;
    n->inputs.clear();
  }
  nodes.clear();
}

template <typename T>
void backward(const Var<T>& root) {
  core::check(root.numel() == 1, "backward: root of shape {} is not a scalar; pass a seed",
              core::shape_string(root.shape()));
  backward(root, Tensor<T>(root.shape(), T(1)));
}

template <typename T>
size_t tape_size() {
  return tape<T>().size();
}

template <typename T>
void clear_tape() {
  auto& nodes = tape<T>();
  for (auto& n : nodes) {
    n->backward = nullptr;
    n->inputs.clear();
  }
  nodes.clear();
}

Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op) {
  const size_t n = std::max(a.size(), b.size());
  Shape out(n, 1);
  for (size_t i = 0; i < n; ++i) {
    const int64_t da = i < n - a.size() ? 1 : a[i - (n - a.size())];
    const int64_t db = i < n - b.size() ? 1 : b[i - (n - b.size())];
    core::check(da == db || da == 1 || db == 1, "{}: shapes {} and {} do not broadcast", op,
                core::shape_string(a), core::shape_string(b));
    out[i] = da == 1 ? db : da;
  }
  return out;
}

template <typename T>
void accumulate_grad(Node<T>& x, const Tensor<T>& g) {
  if (!x.requires_grad) return;
  Tensor<T>& dst = x.grad_buffer();
  if (g.shape() == x.value.shape()) {
    dst.array() += g.array();
    return;
  }
  // Sum g over broadcast axes: walk every element of g and add it at its index in x.
  const Shape& gs = g.shape();
  const Shape& xs = x.value.shape();
  const size_t n = gs.size();
  core::check(xs.size() <= n, "accumulate_grad: gradient {} cannot reduce to {}",
              core::shape_string(gs), core::shape_string(xs));
  std::vector<int64_t> x_stride(n, 0);
  int64_t stride = 1;
  for (size_t i = n; i-- > 0;) {
    const size_t xi = i + xs.size() - n;  // valid when i >= n - xs.size()
    const bool present = i >= n - xs.size();
    const int64_t xd = present ? xs[xi] : 1;
    core::check(xd == gs[i] || xd == 1, "accumulate_grad: gradient {} cannot reduce to {}",
                core::shape_string(gs), core::shape_string(xs));
    x_stride[i] = (xd == 1) ? 0 : stride;
    stride *= xd;
  }
  std::vector<int64_t> index(n, 0);
  const int64_t total = g.numel();
  for (int64_t k = 0; k < total; ++k) {
    int64_t off = 0;
    for (size_t i = 0; i < n; ++i) off += index[i] * x_stride[i];
    dst[off] += g[k];
    for (size_t i = n; i-- > 0;) {
      if (++index[i] < gs[i]) break;
      index[i] = 0;
    }
  }
}

#define SIXPACK_INSTANTIATE(T)                                             \
  template struct Node<T>;                                                 \
  template class Var<T>;                                                   \
  template Var<T> make_result(const char*, Tensor<T>, std::vector<Var<T>>, \
                              std::function<void(Node<T>&)>);              \
  template void backward(const Var<T>&);                                   \
  template void backward(const Var<T>&, const Tensor<T>&);                 \
  template size_t tape_size<T>();                                          \
  template void clear_tape<T>();                                           \
  template void accumulate_grad(Node<T>&, const Tensor<T>&);

SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::autograd
