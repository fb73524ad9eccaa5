#pragma once
// One object tracked on both cores: the large matrix products of a forward pass (linear, matmul,
// conv2d) can be split over two threads. Off by default, so evaluation, which runs one track per
// core, keeps each product on its own thread. The split cannot change a result (see
// detail::assign_product in autograd/op_helpers.h): one or two threads give the same bits.

namespace sixpack::autograd {

// Threads (1 or 2) the calling thread's products are split over; values above 2 mean 2.
void set_product_threads(int threads);
int product_threads();

}  // namespace sixpack::autograd
