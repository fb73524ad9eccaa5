#include "core/tensor.h"

#include <gtest/gtest.h>

#include <cstdint>

#include "core/errors.h"

namespace sixpack::core {
namespace {

TEST(Tensor, FilledConstructionSetsEveryElement) {
  const Tensor<float> t({2, 3}, 1.5F);
  EXPECT_EQ(t.numel(), 6);
  for (int64_t k = 0; k < t.numel(); ++k) EXPECT_EQ(t[k], 1.5F);
}

TEST(Tensor, UninitializedHasTheShapeAndAlignedStorage) {
  Tensor<double> t = Tensor<double>::uninitialized({2, 3, 4});
  EXPECT_EQ(t.shape(), (Shape{2, 3, 4}));
  EXPECT_EQ(t.numel(), 24);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(t.data()) % 64, 0U);
  t.fill(2.0);
  EXPECT_EQ(t.at({1, 2, 3}), 2.0);
  EXPECT_EQ(Tensor<float>::uninitialized({0, 5}).numel(), 0);
  EXPECT_THROW(Tensor<float>::uninitialized({1, 1, 1, 1, 1}), Error);
}

}  // namespace
}  // namespace sixpack::core
