// Products split over two threads give the same bits as on one (autograd/product_threads.h), for
// shapes whose rows are not a multiple of the split and for each op that splits.
#include "autograd/product_threads.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <thread>

#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {
namespace {

using F = Var<float>;

F random_input(Shape shape, uint64_t seed) {
  Tensor<float> t(std::move(shape));
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = normal(rng);
  return constant(std::move(t));
}

// The op's output on one thread and on two.
std::pair<Tensor<float>, Tensor<float>> on_one_and_two(const std::function<F()>& op) {
  NoGradGuard guard;
  set_product_threads(1);
  Tensor<float> one = op().value();
  set_product_threads(2);
  Tensor<float> two = op().value();
  set_product_threads(1);
  return {std::move(one), std::move(two)};
}

void expect_same_bits(const std::function<F()>& op) {
  const auto [one, two] = on_one_and_two(op);
  ASSERT_EQ(one.shape(), two.shape());
  EXPECT_EQ(one.values(), two.values());  // float ==: every bit (no NaN here)
}

TEST(ProductThreads, LinearGivesTheSameBits) {
  for (const int64_t points : {500, 509, 1000}) {
    const F x = random_input({points, 64}, 1), w = random_input({130, 64}, 2),
            b = random_input({130}, 3);
    expect_same_bits([&] { return linear(x, w, b); });
  }
}

TEST(ProductThreads, MatmulGivesTheSameBits) {
  const F a = random_input({125, 500}, 4), b = random_input({500, 160}, 5);
  expect_same_bits([&] { return matmul(a, b); });
  const F batched_a = random_input({2, 77, 300}, 6), batched_b = random_input({2, 300, 90}, 7);
  expect_same_bits([&] { return matmul(batched_a, batched_b); });
}

TEST(ProductThreads, Conv2dGivesTheSameBits) {
  const F x = random_input({1, 32, 33, 31}, 8), w = random_input({45, 32, 3, 3}, 9),
          b = random_input({45}, 10);
  expect_same_bits([&] { return conv2d(x, w, b, 1, 1); });
  expect_same_bits([&] { return conv2d(x, w, b, 2, 1); });
}

TEST(ProductThreads, SettingIsPerThreadAndChecked) {
  set_product_threads(5);
  EXPECT_EQ(product_threads(), 2);
  int other = 0;
  std::thread([&] { other = product_threads(); }).join();
  EXPECT_EQ(other, 1);
  set_product_threads(1);
  EXPECT_THROW(set_product_threads(0), core::Error);
}

}  // namespace
}  // namespace sixpack::autograd
