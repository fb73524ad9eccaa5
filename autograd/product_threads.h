#pragma once
// One object tracked on both cores: the large matrix products of a forward pass (linear, matmul,
// conv2d) can be split over two threads. Off by default, so evaluation, which runs one track per
// core, keeps each product on its own thread. The split cannot change a result (see
// detail::assign_product in autograd/op_helpers.h): one or two threads give the same bits.
#include <functional>

namespace sixpack::autograd {

// Threads (1 or 2) the calling thread's products are split over; values above 2 mean 2.
void set_product_threads(int threads);
int product_threads();

// Sets the calling thread's product threads for a scope, then restores what was set before.
class ProductThreadsScope {
 public:
  explicit ProductThreadsScope(int threads) : saved_(product_threads()) {
    set_product_threads(threads);
  }
  ~ProductThreadsScope() { set_product_threads(saved_); }
  ProductThreadsScope(const ProductThreadsScope&) = delete;
  ProductThreadsScope& operator=(const ProductThreadsScope&) = delete;

 private:
  int saved_;
};

namespace detail {

// Runs half(0) on the calling thread and half(1) on its helper thread, or on the calling thread
// too when the helper has not taken it by the time half(0) is done: on a machine whose cores are
// busy with other work a fixed split would wait for the helper to be scheduled at every product,
// while this one degrades to one thread's speed. Returns when both halves are done; each runs
// exactly once.
void run_halves(const std::function<void(int half)>& half);

}  // namespace detail
}  // namespace sixpack::autograd
