// The gradient checker itself must catch wrong, overwriting and missing gradients, and ops
// that op_names() does not list.
#include "autograd/gradcheck.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "autograd/ops.h"

namespace sixpack::autograd {
namespace {

using ::testing::HasSubstr;

// These tests check the checker with an op made up for them, "square", which op_names() does
// not list.
GradcheckOptions made_up_ops_allowed(double min_gradient = GradcheckOptions{}.min_gradient) {
  GradcheckOptions options;
  options.allow_unlisted_ops = true;
  options.min_gradient = min_gradient;
  return options;
}

// x^2 with a backward that adds factor * x * g, assigning instead of adding when `overwrite`.
Var<double> square_with(const Var<double>& x, double factor, bool overwrite) {
  Tensor<double> y(x.shape());
  y.array() = x.value().array().square();
  return make_result<double>("square", std::move(y), {x}, [factor, overwrite](Node<double>& n) {
    Node<double>& in = *n.inputs[0];
    if (overwrite) {
      in.grad_buffer().array() = factor * in.value.array() * n.grad.array();
    } else {
      in.grad_buffer().array() += factor * in.value.array() * n.grad.array();
    }
  });
}

TEST(Gradcheck, PassesCorrectGradient) {
  const auto f = [](const std::vector<Var<double>>& v) { return square_with(v[0], 2, false); };
  const GradcheckResult r = gradcheck(f, {random_tensor({2, 3}, 1)}, made_up_ops_allowed());
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.max_abs_error, 1e-8);
}

TEST(Gradcheck, NamesInputElementAndValuesOfWrongGradient) {
  // Input 0 is unused (zero gradient, correctly); input 1 gets half its true gradient.
  const auto f = [](const std::vector<Var<double>>& v) { return square_with(v[1], 1, false); };
  const Tensor<double> x({2, 2}, {0.5, -0.25, 1.0, 2.0});
  const GradcheckResult r = gradcheck(f, {random_tensor({3}, 2), x}, made_up_ops_allowed());
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("input 1 element [0, 0]"));
  EXPECT_THAT(r.message, HasSubstr("analytic"));
  EXPECT_THAT(r.message, HasSubstr("numeric"));
  EXPECT_GT(r.max_abs_error, 1e-2);
}

TEST(Gradcheck, CatchesOverwrittenGradient) {
  const auto f = [](const std::vector<Var<double>>& v) { return square_with(v[0], 2, true); };
  const GradcheckResult r = gradcheck(f, {random_tensor({4}, 3)}, made_up_ops_allowed());
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("not accumulated"));
}

TEST(Gradcheck, CatchesMissingGradient) {
  // The result ignores the graph: a constant copy of x^2 has no gradient at all.
  const auto f = [](const std::vector<Var<double>>& v) {
    Tensor<double> y(v[0].shape());
    y.array() = v[0].value().array().square();
    return constant(y);
  };
  EXPECT_FALSE(gradcheck(f, {random_tensor({3}, 4)}).ok);
}

TEST(Gradcheck, FailsWhenEveryGradientIsTooSmallToJudge) {
  // 1e-7 * x^2 with no backward at all: atol alone would pass its zero gradient.
  const auto f = [](const std::vector<Var<double>>& v) { return square_with(v[0], 0, false); };
  const auto tiny = [&](const std::vector<Var<double>>& v) { return scale(f(v), 1e-7); };
  const GradcheckResult r = gradcheck(tiny, {random_tensor({3}, 5)}, made_up_ops_allowed());
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("too small"));
  EXPECT_LT(r.max_abs_numeric, 1e-6);
  EXPECT_TRUE(gradcheck(tiny, {random_tensor({3}, 5)}, made_up_ops_allowed(0)).ok);
}

TEST(Gradcheck, NamesTheOpsOfTheGraph) {
  const auto f = [](const std::vector<Var<double>>& v) {
    return add(square_with(v[0], 2, false), v[1]);
  };
  const GradcheckResult r =
      gradcheck(f, {random_tensor({3}, 6), random_tensor({3}, 7)}, made_up_ops_allowed());
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.ops, (std::set<std::string>{"add", "square", "leaf"}));
}

TEST(Gradcheck, FailsOnAnOpThatOpNamesDoesNotList) {
  // Its gradient is right, but op_coverage_test would never ask for a check of "square".
  const auto f = [](const std::vector<Var<double>>& v) {
    return add(square_with(v[0], 2, false), v[1]);
  };
  const GradcheckResult r = gradcheck(f, {random_tensor({3}, 6), random_tensor({3}, 7)});
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("op 'square'"));
  EXPECT_THAT(r.message, HasSubstr("op_names()"));
}

TEST(Gradcheck, RandomTensorIsSeededAndInRange) {
  const Tensor<double> a = random_tensor({50}, 7, 2, 3), b = random_tensor({50}, 7, 2, 3);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_NE(a.values(), random_tensor({50}, 8, 2, 3).values());
  EXPECT_GE(a.array().minCoeff(), 2);
  EXPECT_LT(a.array().maxCoeff(), 3);
}

}  // namespace
}  // namespace sixpack::autograd
