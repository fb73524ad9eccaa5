// The tape, grad mode, accumulation and error messages of the autograd engine, and forward
// values of the elementwise/reduction/shape ops against hand-computed results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "autograd/ops.h"
#include "core/errors.h"
#include "tests/testing/error_of.h"

namespace sixpack::autograd {
namespace {

using ::testing::HasSubstr;
using V = Var<double>;

Tensor<double> t(Shape shape, std::vector<double> values) {
  return Tensor<double>(std::move(shape), std::move(values));
}

using sixpack::testing::error_of;

TEST(Graph, TapeIsClearedAfterBackward) {
  clear_tape<double>();
  V x = parameter(t({3}, {1, 2, 3}));
  V y = sum(mul(x, x));
  EXPECT_EQ(tape_size<double>(), 2u);
  backward(y);
  EXPECT_EQ(tape_size<double>(), 0u);
  EXPECT_EQ(x.grad().values(), (std::vector<double>{2, 4, 6}));
  // The intermediate's closure and inputs are gone, the leaf keeps its value.
  EXPECT_TRUE(y.node()->inputs.empty());
  EXPECT_EQ(x.value().values(), (std::vector<double>{1, 2, 3}));
}

TEST(Graph, NoGradGuardRecordsNothing) {
  clear_tape<double>();
  V x = parameter(t({2}, {1, 2}));
  {
    NoGradGuard guard;
    V y = exp(mul(x, x));
    EXPECT_FALSE(y.requires_grad());
    EXPECT_EQ(tape_size<double>(), 0u);
  }
  EXPECT_TRUE(grad_enabled());
  EXPECT_TRUE(mul(x, x).requires_grad());
  clear_tape<double>();
}

TEST(Graph, ConstantsAloneRecordNothing) {
  clear_tape<double>();
  V y = add(constant(t({2}, {1, 2})), constant(t({2}, {3, 4})));
  EXPECT_FALSE(y.requires_grad());
  EXPECT_EQ(tape_size<double>(), 0u);
}

TEST(Graph, GradientsAccumulateUntilZeroGrad) {
  V x = parameter(t({2}, {1, -2}));
  backward(sum(scale(x, 3.0)));
  backward(sum(mul(x, x)));
  EXPECT_EQ(x.grad().values(), (std::vector<double>{3 + 2, 3 - 4}));
  x.zero_grad();
  EXPECT_EQ(x.grad().values(), (std::vector<double>{0, 0}));
  backward(sum(x));
  EXPECT_EQ(x.grad().values(), (std::vector<double>{1, 1}));
}

TEST(Graph, SharedInputGetsBothContributions) {
  V x = parameter(t({1}, {3}));
  backward(mul(x, exp(x)));  // d/dx x e^x = (1 + x) e^x
  EXPECT_NEAR(x.grad()[0], 4 * std::exp(3.0), 1e-9);
}

TEST(Graph, NonScalarBackwardNeedsSeed) {
  V x = parameter(t({2}, {1, 2}));
  V y = mul(x, x);
  EXPECT_THAT(error_of([&] { backward(y); }), HasSubstr("not a scalar"));
  backward(y, t({2}, {1, 10}));
  EXPECT_EQ(x.grad().values(), (std::vector<double>{2, 40}));
}

TEST(Graph, ShapeErrorsNameOpAndShapes) {
  const V a = parameter(Tensor<double>({2, 3})), b = parameter(Tensor<double>({4}));
  EXPECT_EQ(error_of([&] { mul(a, b); }), "mul: shapes [2, 3] and [4] do not broadcast");
  EXPECT_THAT(error_of([&] { atan2(a, b); }), HasSubstr("atan2: shapes [2, 3] and [4]"));
  EXPECT_THAT(error_of([&] { sum(a, 2); }), HasSubstr("sum: axis 2 out of range for shape [2, 3]"));
  EXPECT_THAT(error_of([&] { softmax(a, -3); }), HasSubstr("softmax: axis -3"));
  EXPECT_THAT(error_of([&] { reshape(a, {4, -1}); }), HasSubstr("reshape: cannot reshape [2, 3]"));
  EXPECT_THAT(error_of([&] { reshape(a, {-1, -1}); }), HasSubstr("reshape: more than one -1"));
  EXPECT_THAT(error_of([&] { transpose(b); }), HasSubstr("transpose: needs at least 2 axes"));
  EXPECT_THAT(error_of([&] { permute(a, {1, 1}); }), HasSubstr("permute: axis 1 repeated"));
  EXPECT_THAT(error_of([&] { permute(a, {0}); }), HasSubstr("permute: 1 axes for shape [2, 3]"));
  EXPECT_THAT(error_of([&] {
                concat<double>({a, b}, 0);
              }),
              HasSubstr("concat: shapes [2, 3] and [4] differ"));
  EXPECT_THAT(error_of([&] { slice(a, 1, 2, 5); }), HasSubstr("slice: range [2, 5)"));
  EXPECT_THAT(error_of([&] {
                index_select(a, 0, {0, 2});
              }),
              HasSubstr("index_select: index 2 out of range for axis 0 of shape [2, 3]"));
  EXPECT_THAT(error_of([&] { clamp(a, 1.0, 0.0); }), HasSubstr("clamp: lower bound"));
}

TEST(Graph, TiesOfMinimumMaximumGoToFirstInput) {
  V a = parameter(t({2}, {1, 2})), b = parameter(t({2}, {1, 3}));
  backward(sum(add(minimum(a, b), maximum(a, b))));
  EXPECT_EQ(a.grad().values(), (std::vector<double>{2, 1}));
  EXPECT_EQ(b.grad().values(), (std::vector<double>{0, 1}));
}

TEST(Graph, EdgeGradientsAreFinite) {
  V x = parameter(t({4}, {1, -1, 0, 1.5}));
  backward(sum(add(asin(x), acos(x))), t({1}, {1}));
  for (double g : x.grad().values()) EXPECT_TRUE(std::isfinite(g));
  // asin + acos = pi/2 for |x| <= 1 after clamping, so its gradient cancels exactly.
  for (double g : x.grad().values()) EXPECT_EQ(g, 0);
  V y = parameter(t({4}, {1, -1, 0.5, 2}));
  backward(sum(asin(y)));
  EXPECT_GT(y.grad()[0], 1e6);  // large but finite at the edge
  EXPECT_TRUE(std::isfinite(y.grad()[0]) && std::isfinite(y.grad()[1]));
  EXPECT_NEAR(y.grad()[2], 1 / std::sqrt(0.75), 1e-12);
  EXPECT_EQ(y.grad()[3], 0);  // outside the domain the clamp has no slope
  V z = parameter(Tensor<double>({2, 3}));
  backward(sum(norm(z, 1)));
  EXPECT_EQ(z.grad().values(), std::vector<double>(6, 0.0));
  V w = parameter(t({3}, {0, -2, 3}));
  backward(sum(abs(w)));
  EXPECT_EQ(w.grad().values(), (std::vector<double>{0, -1, 1}));
}

TEST(Ops, ForwardValues) {
  const V x = constant(t({2, 3}, {1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(sum(x, 0).value().values(), (std::vector<double>{5, 7, 9}));
  EXPECT_EQ(sum(x, -1, true).value().shape(), (Shape{2, 1}));
  EXPECT_EQ(mean(x).value()[0], 3.5);
  EXPECT_EQ(amax(x, 0).value().values(), (std::vector<double>{4, 5, 6}));
  EXPECT_EQ(amin(x, 1).value().values(), (std::vector<double>{1, 4}));
  EXPECT_EQ(transpose(x).value().values(), (std::vector<double>{1, 4, 2, 5, 3, 6}));
  EXPECT_EQ(slice(x, 1, 1, 3).value().values(), (std::vector<double>{2, 3, 5, 6}));
  EXPECT_EQ(index_select(x, 1, {2, 2, 0}).value().values(),
            (std::vector<double>{3, 3, 1, 6, 6, 4}));
  EXPECT_EQ(concat<double>({x, x}, 1).value().values(),
            (std::vector<double>{1, 2, 3, 1, 2, 3, 4, 5, 6, 4, 5, 6}));
  EXPECT_EQ(add(x, constant(t({2, 1}, {10, 20}))).value().values(),
            (std::vector<double>{11, 12, 13, 24, 25, 26}));
  EXPECT_NEAR(norm(x, 1).value()[0], std::sqrt(14.0), 1e-12);
  const V p = constant(t({2, 3, 4}, std::vector<double>(24)));
  EXPECT_EQ(permute(p, {2, 0, 1}).value().shape(), (Shape{4, 2, 3}));
  Tensor<double> q({2, 3, 4});
  for (int64_t k = 0; k < 24; ++k) q[k] = static_cast<double>(k);
  EXPECT_EQ(permute(constant(q), {2, 0, 1}).value().at({3, 1, 2}), q.at({1, 2, 3}));
}

TEST(Ops, LeakyReluValuesAndSlopes) {
  const double slope = 0.1;
  const std::vector<double> x = {-2, -0.5, 0, 1.5};
  V v = parameter(t({4}, x));
  const V y = leaky_relu(v, slope);
  EXPECT_EQ(y.value().values(), (std::vector<double>{x[0] * slope, x[1] * slope, 0, 1.5}));
  backward(sum(y));
  EXPECT_EQ(v.grad().values(), (std::vector<double>{slope, slope, slope, 1}));
}

TEST(Ops, SoftmaxIsNormalisedAndStable) {
  const V x = constant(t({2, 3}, {1000, 1001, 1002, -5, 0, 5}));
  const Tensor<double> s = softmax(x, -1).value(), ls = log_softmax(x, -1).value();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.at({i, 0}) + s.at({i, 1}) + s.at({i, 2}), 1, 1e-12);
  }
  for (int64_t k = 0; k < 6; ++k) EXPECT_NEAR(std::log(s[k]), ls[k], 1e-12);
  EXPECT_NEAR(s[2], 1 / (1 + std::exp(-1.0) + std::exp(-2.0)), 1e-12);
  const Tensor<double> s0 = softmax(x, 0).value();
  EXPECT_NEAR(s0.at({0, 0}) + s0.at({1, 0}), 1, 1e-12);
}

TEST(Ops, FloatMatchesDouble) {
  const Tensor<double> xd = t({2, 3}, {0.1, -0.4, 0.9, 0.3, -0.7, 0.2});
  const Var<float> xf = parameter(xd.cast<float>());
  const Var<float> yf = sum(mul(softmax(tanh(xf), 1), sigmoid(xf)));
  const V yd = sum(mul(softmax(tanh(constant(xd)), 1), sigmoid(constant(xd))));
  EXPECT_NEAR(yf.value()[0], yd.value()[0], 1e-6);
  backward(yf);
  EXPECT_TRUE(xf.grad().array().isFinite().all());
}

}  // namespace
}  // namespace sixpack::autograd
