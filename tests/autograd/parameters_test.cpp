#include "autograd/parameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "tests/testing/error_of.h"

namespace sixpack::autograd {
namespace {

using ::testing::HasSubstr;

using sixpack::testing::error_of;

ParameterStore<float> two_parameters() {
  ParameterStore<float> store;
  store.add("conv.w", Tensor<float>({2, 3}, 1.0f));
  store.add("conv.b", Tensor<float>({2}, 2.0f));
  return store;
}

TEST(ParameterStore, KeepsRegistrationOrderAndCounts) {
  ParameterStore<float> store = two_parameters();
  EXPECT_EQ(store.names(), (std::vector<std::string>{"conv.w", "conv.b"}));
  EXPECT_EQ(store.count(), 2u);
  EXPECT_EQ(store.total_elements(), 8);
  const auto all = store.all();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].shape(), (Shape{2, 3}));
  EXPECT_TRUE(all[1].requires_grad());
  // get() returns the same node as add(): a gradient written through one is seen by the other.
  store.get("conv.b").node()->grad_buffer().fill(3.0f);
  EXPECT_EQ(all[1].grad()[0], 3.0f);
  store.zero_grad();
  EXPECT_EQ(all[1].grad()[0], 0.0f);
}

TEST(ParameterStore, DuplicateNameIsAnError) {
  ParameterStore<double> store;
  store.add("w", Tensor<double>({1}));
  EXPECT_THAT(error_of([&] { store.add("w", Tensor<double>({2})); }),
              HasSubstr("duplicate parameter name 'w'"));
}

TEST(ParameterStore, UnknownNameIsAnError) {
  const ParameterStore<float> store = two_parameters();
  EXPECT_THAT(error_of([&] { store.get("conv.bias"); }),
              HasSubstr("unknown parameter 'conv.bias'"));
}

TEST(ParameterStore, AssignCopiesValuesAndChecksShapes) {
  ParameterStore<float> store = two_parameters();
  auto values = store.values();
  values.at("conv.b") = Tensor<float>({2}, {5.0f, 6.0f});
  values.emplace("optimizer.step", Tensor<float>({1}));
  store.assign(values, "ckpt.safetensors");
  EXPECT_EQ(store.get("conv.b").value()[1], 6.0f);

  auto wrong = store.values();
  wrong.at("conv.w") = Tensor<float>({3, 2}, 7.0f);
  const std::string message = error_of([&] { store.assign(wrong, "ckpt.safetensors"); });
  EXPECT_THAT(message, HasSubstr("ckpt.safetensors"));
  EXPECT_THAT(message, HasSubstr("'conv.w'"));
  EXPECT_THAT(message, HasSubstr("[3, 2]"));
  EXPECT_THAT(message, HasSubstr("[2, 3]"));
  // A failed assign leaves every parameter as it was.
  EXPECT_EQ(store.get("conv.w").value()[0], 1.0f);
  EXPECT_EQ(store.get("conv.b").value()[1], 6.0f);
}

TEST(ParameterStore, AssignMissingOrExtraTensor) {
  ParameterStore<float> store = two_parameters();
  auto missing = store.values();
  missing.erase("conv.b");
  EXPECT_THAT(error_of([&] { store.assign(missing, "a.safetensors"); }),
              HasSubstr("a.safetensors: missing parameter 'conv.b'"));
  auto extra = store.values();
  extra.emplace("head.w", Tensor<float>({1}));
  EXPECT_THAT(error_of([&] { store.assign(extra, "b.safetensors", false); }),
              HasSubstr("b.safetensors: unexpected tensor 'head.w'"));
}

}  // namespace
}  // namespace sixpack::autograd
