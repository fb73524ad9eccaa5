// Products split over two threads give the same bits as on one (autograd/product_threads.h),
// forward and backward, for shapes whose rows are not a multiple of the split and for each op
// that splits; the helper thread takes its half when it can, and every half runs once.
#include "autograd/product_threads.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>
#include <vector>

#include "autograd/gradcheck.h"
#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {
namespace {

using F = Var<float>;

// The op's output, and the gradients of sum(output * r) for a fixed random r, of `inputs`.
struct Run {
  std::vector<float> output;
  std::vector<std::vector<float>> grads;
};

Run run(const std::function<F(const std::vector<F>&)>& op, const std::vector<Shape>& shapes,
        int threads) {
  set_product_threads(threads);
  std::vector<F> inputs;
  for (size_t i = 0; i < shapes.size(); ++i)
    inputs.push_back(parameter(random_tensor(shapes[i], i).cast<float>()));
  const F y = op(inputs);
  backward(sum(mul(y, constant(random_tensor(y.shape(), 99).cast<float>()))));
  set_product_threads(1);
  Run r{y.value().values(), {}};
  for (const F& x : inputs) r.grads.push_back(x.grad().values());
  return r;
}

// One thread and two give the same bits (float ==: every bit, no NaN here), forward and backward.
void expect_same_bits(const std::function<F(const std::vector<F>&)>& op,
                      const std::vector<Shape>& shapes) {
  const Run one = run(op, shapes, 1), two = run(op, shapes, 2);
  EXPECT_EQ(one.output, two.output);
  ASSERT_EQ(one.grads.size(), two.grads.size());
  for (size_t i = 0; i < one.grads.size(); ++i) EXPECT_EQ(one.grads[i], two.grads[i]) << i;
}

TEST(ProductThreads, LinearGivesTheSameBits) {
  for (const int64_t points : {500, 509, 1000}) {
    expect_same_bits([](const std::vector<F>& in) { return linear(in[0], in[1], in[2]); },
                     {{points, 64}, {130, 64}, {130}});
  }
}

TEST(ProductThreads, MatmulGivesTheSameBits) {
  const auto product = [](const std::vector<F>& in) { return matmul(in[0], in[1]); };
  expect_same_bits(product, {{125, 500}, {500, 160}});
  expect_same_bits(product, {{2, 77, 300}, {2, 300, 90}});
}

TEST(ProductThreads, Conv2dGivesTheSameBits) {
  // Output channels no multiple of the split, and the RGB encoder's first and widest layers.
  for (const int stride : {1, 2}) {
    for (const std::vector<Shape>& shapes :
         {std::vector<Shape>{{1, 32, 33, 31}, {45, 32, 3, 3}, {45}},
          std::vector<Shape>{{1, 3, 64, 64}, {32, 3, 3, 3}, {32}},
          std::vector<Shape>{{1, 64, 32, 32}, {64, 64, 3, 3}, {64}}}) {
      expect_same_bits(
          [stride](const std::vector<F>& in) { return conv2d(in[0], in[1], in[2], stride, 1); },
          shapes);
    }
  }
  // A 1x1 kernel: the image is its own column matrix.
  expect_same_bits([](const std::vector<F>& in) { return conv2d(in[0], in[1], in[2], 1, 0); },
                   {{2, 72, 20, 20}, {40, 72, 1, 1}, {40}});
}

TEST(ProductThreads, SettingIsPerThreadCheckedAndScoped) {
  set_product_threads(5);
  EXPECT_EQ(product_threads(), 2);
  int other = 0;
  std::thread([&] { other = product_threads(); }).join();
  EXPECT_EQ(other, 1);
  set_product_threads(1);
  EXPECT_THROW(set_product_threads(0), core::Error);
  {
    const ProductThreadsScope scope(2);
    EXPECT_EQ(product_threads(), 2);
  }
  EXPECT_EQ(product_threads(), 1);  // restored when the scope ends
}

TEST(ProductThreads, HelperRunsTheSecondHalfAlongside) {
  // half(0) waits (up to 10 s) for half(1) to start, which only another thread can do then.
  std::atomic<bool> second_started{false};
  std::thread::id second_thread;
  detail::run_halves([&](int h) {
    if (h == 1) {
      second_thread = std::this_thread::get_id();
      second_started = true;
      return;
    }
    for (int i = 0; i < 10000 && !second_started; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  ASSERT_TRUE(second_started);
  EXPECT_NE(second_thread, std::this_thread::get_id());
}

TEST(ProductThreads, EveryHalfRunsOnceWhicheverThreadTakesIt) {
  // Tiny halves, so the calling thread often finishes first and takes the second half itself.
  constexpr size_t kTasks = 20000;
  std::vector<int> runs(2 * kTasks, 0);
  for (size_t task = 0; task < kTasks; ++task)
    detail::run_halves([&](int h) { ++runs[2 * task + static_cast<size_t>(h)]; });
  EXPECT_EQ(std::count(runs.begin(), runs.end(), 1), static_cast<long>(runs.size()));
}

TEST(ProductThreads, WhatEitherHalfThrowsReachesTheCaller) {
  for (const int throwing : {0, 1}) {
    EXPECT_THROW(detail::run_halves([&](int h) {
                   if (h == throwing) throw core::Error("half failed");
                 }),
                 core::Error)
        << throwing;
  }
  int runs = 0;  // and the helper still works afterwards
  detail::run_halves([&](int h) {
    if (h == 0) ++runs;
  });
  EXPECT_EQ(runs, 1);
}

}  // namespace
}  // namespace sixpack::autograd
