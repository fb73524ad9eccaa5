#include "autograd/product_threads.h"

#include <algorithm>

#include "core/errors.h"

namespace sixpack::autograd {

namespace {
// Per calling thread: evaluation's track threads never see another thread's setting.
thread_local int tl_product_threads = 1;
}  // namespace

void set_product_threads(int threads) {
  core::check(threads >= 1, "product threads must be at least 1, got {}", threads);
  tl_product_threads = std::min(threads, 2);
}

int product_threads() { return tl_product_threads; }

}  // namespace sixpack::autograd
