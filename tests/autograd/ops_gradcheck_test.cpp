// Gradient checks of the elementwise, reduction and shape ops (double, central differences).
#include <gtest/gtest.h>

#include <cmath>

#include "autograd/ops.h"
#include "tests/autograd/gradcheck_testing.h"

namespace sixpack::autograd {
namespace {

using V = Var<double>;
using Vs = std::vector<V>;

Tensor<double> rnd(const Shape& shape, uint64_t seed, double lo = -1, double hi = 1) {
  return random_tensor(shape, seed, lo, hi);
}

// Random values in [-1, 1) at least `gap` away from each kink (kinks > 4 gap apart), so finite
// differences do not straddle one.
Tensor<double> avoiding(const Shape& shape, uint64_t seed, const std::vector<double>& kinks,
                        double gap = 0.05) {
  Tensor<double> t = rnd(shape, seed, -1, 1);
  for (int64_t k = 0; k < t.numel(); ++k) {
    for (double kink : kinks) {
      const double d = t[k] - kink;
      if (std::abs(d) < gap) t[k] = kink + (d < 0 ? -2 * gap : 2 * gap);
    }
  }
  return t;
}

// Magnitudes in [0.5, 2) with random signs: safe denominators.
Tensor<double> away_from_zero(const Shape& shape, uint64_t seed) {
  Tensor<double> t = rnd(shape, seed, 0.5, 2);
  const Tensor<double> sign = rnd(shape, seed + 1000);
  for (int64_t k = 0; k < t.numel(); ++k) t[k] *= sign[k] < 0 ? -1 : 1;
  return t;
}

// f of the first one or two inputs, as a GradFunction.
template <typename F>
GradFunction on1(F f) {
  return [f](const Vs& v) { return f(v[0]); };
}
template <typename F>
GradFunction on2(F f) {
  return [f](const Vs& v) { return f(v[0], v[1]); };
}

// The broadcasting pairs every binary op is checked on: equal shapes, either side broadcast,
// both sides broadcast, and a [1] scalar.
const std::vector<std::pair<Shape, Shape>>& broadcast_cases() {
  static const std::vector<std::pair<Shape, Shape>> kCases = {
      {{2, 3}, {2, 3}}, {{2, 3}, {3}}, {{3}, {2, 3}}, {{2, 1, 4}, {3, 1}}, {{1}, {2, 2}}};
  return kCases;
}

TEST(OpsGradcheck, AddSubMul) {
  for (const auto& [a, b] : broadcast_cases()) {
    GRADCHECK_OP("add", on2([](const V& x, const V& y) { return add(x, y); }),
                 {rnd(a, 1), rnd(b, 2)});
    GRADCHECK_OP("sub", on2([](const V& x, const V& y) { return x - y; }), {rnd(a, 3), rnd(b, 4)});
    GRADCHECK_OP("mul", on2([](const V& x, const V& y) { return x * y; }), {rnd(a, 5), rnd(b, 6)});
  }
}

TEST(OpsGradcheck, DivAtan2) {
  for (const auto& [a, b] : broadcast_cases()) {
    GRADCHECK_OP("div", on2([](const V& x, const V& y) { return x / y; }),
                 {rnd(a, 7), away_from_zero(b, 8)});
    GRADCHECK_OP("atan2", on2([](const V& y, const V& x) { return atan2(y, x); }),
                 {away_from_zero(a, 9), away_from_zero(b, 10)});
  }
}

TEST(OpsGradcheck, MinimumMaximum) {
  for (const auto& [a, b] : broadcast_cases()) {
    // Random doubles do not tie; the tie rule is tested in graph_test.cpp.
    GRADCHECK_OP("minimum", on2([](const V& x, const V& y) { return minimum(x, y); }),
                 {rnd(a, 11), rnd(b, 12)});
    GRADCHECK_OP("maximum", on2([](const V& x, const V& y) { return maximum(x, y); }),
                 {rnd(a, 13), rnd(b, 14)});
  }
}

TEST(OpsGradcheck, AffineUnary) {
  const Shape s{2, 3, 2};
  GRADCHECK_OP("scale", on1([](const V& x) { return -x; }), {rnd(s, 15)});
  GRADCHECK_OP("scale", on1([](const V& x) { return scale(x, -2.5); }), {rnd(s, 16)});
  GRADCHECK_OP("add_scalar", on1([](const V& x) { return add_scalar(x, 0.7); }), {rnd(s, 17)});
}

TEST(OpsGradcheck, PiecewiseUnary) {
  const Shape s{4, 5};
  GRADCHECK_OP("relu", on1([](const V& x) { return relu(x); }), {avoiding(s, 18, {0})});
  GRADCHECK_OP("leaky_relu", on1([](const V& x) { return leaky_relu(x, 0.1); }),
               {avoiding(s, 19, {0})});
  GRADCHECK_OP("abs", on1([](const V& x) { return abs(x); }), {avoiding(s, 20, {0})});
  // At exactly 0 the central difference of |x| is 0, which is the documented gradient.
  GRADCHECK_OP("abs", on1([](const V& x) { return abs(x); }),
               {Tensor<double>({3}, {0.0, 0.5, 0.0})});
  GRADCHECK_OP("clamp", on1([](const V& x) { return clamp(x, -0.4, 0.3); }),
               {avoiding(s, 21, {-0.4, 0.3})});
}

TEST(OpsGradcheck, SmoothUnary) {
  const Shape s{3, 4};
  GRADCHECK_OP("sigmoid", on1([](const V& x) { return sigmoid(x); }), {rnd(s, 22, -4, 4)});
  GRADCHECK_OP("tanh", on1([](const V& x) { return tanh(x); }), {rnd(s, 23, -2, 2)});
  GRADCHECK_OP("exp", on1([](const V& x) { return exp(x); }), {rnd(s, 24, -2, 2)});
  GRADCHECK_OP("log", on1([](const V& x) { return log(x); }), {rnd(s, 25, 0.2, 3)});
  GRADCHECK_OP("sqrt", on1([](const V& x) { return sqrt(x); }), {rnd(s, 26, 0.2, 3)});
  GRADCHECK_OP("pow", on1([](const V& x) { return pow(x, 2.5); }), {rnd(s, 27, 0.2, 3)});
  GRADCHECK_OP("pow", on1([](const V& x) { return pow(x, -1.5); }), {rnd(s, 28, 0.2, 3)});
  GRADCHECK_OP("pow", on1([](const V& x) { return pow(x, 3.0); }), {rnd(s, 29, -2, 2)});
}

TEST(OpsGradcheck, AsinAcos) {
  const Shape s{2, 5};
  GRADCHECK_OP("asin", on1([](const V& x) { return asin(x); }), {rnd(s, 30, -0.95, 0.95)});
  GRADCHECK_OP("acos", on1([](const V& x) { return acos(x); }), {rnd(s, 31, -0.95, 0.95)});
  // Close to the domain edges, still inside by more than the finite-difference step.
  const Tensor<double> edge({4}, {0.999, -0.999, 0.9999, -0.9999});
  GradcheckOptions loose;
  loose.rtol = 1e-2;
  GRADCHECK_OP("asin", on1([](const V& x) { return asin(x); }), {edge}, loose);
  GRADCHECK_OP("acos", on1([](const V& x) { return acos(x); }), {edge}, loose);
}

TEST(OpsGradcheck, SumMean) {
  const Tensor<double> x = rnd({2, 3, 4}, 32);
  GRADCHECK_OP("sum", on1([](const V& v) { return sum(v); }), {x});
  GRADCHECK_OP("sum", on1([](const V& v) { return mean(v); }), {x});
  for (int axis : {0, 1, 2, -1, -3}) {
    for (bool keep : {false, true}) {
      GRADCHECK_OP("sum", on1([=](const V& v) { return sum(v, axis, keep); }), {x});
      GRADCHECK_OP("sum", on1([=](const V& v) { return mean(v, axis, keep); }), {x});
    }
  }
  GRADCHECK_OP("sum", on1([](const V& v) { return sum(v, 0); }), {rnd({5}, 33)});
}

TEST(OpsGradcheck, AminAmax) {
  // Distinct entries (a shuffled grid) so that each lane has a unique extreme.
  Tensor<double> x({3, 4, 2});
  for (int64_t k = 0; k < x.numel(); ++k) x[k] = 0.1 * static_cast<double>((k * 7) % 24) - 1;
  for (int axis : {0, 1, -1}) {
    for (bool keep : {false, true}) {
      GRADCHECK_OP("amin", on1([=](const V& v) { return amin(v, axis, keep); }), {x});
      GRADCHECK_OP("amax", on1([=](const V& v) { return amax(v, axis, keep); }), {x});
    }
  }
}

TEST(OpsGradcheck, SoftmaxLogSoftmax) {
  const Tensor<double> x = rnd({2, 3, 4}, 34, -3, 3);
  for (int axis : {0, 1, 2, -1}) {
    GRADCHECK_OP("softmax", on1([=](const V& v) { return softmax(v, axis); }), {x});
    GRADCHECK_OP("log_softmax", on1([=](const V& v) { return log_softmax(v, axis); }), {x});
  }
  GRADCHECK_OP("softmax", on1([](const V& v) { return softmax(v, 0); }), {rnd({6}, 35)});
}

TEST(OpsGradcheck, Norm) {
  const Tensor<double> x = rnd({2, 3, 4}, 36);
  for (int axis : {0, 1, -1}) {
    for (bool keep : {false, true}) {
      GRADCHECK_OP("norm", on1([=](const V& v) { return norm(v, axis, keep); }), {x});
    }
  }
  // A zero lane: the central difference of |x| there is 0, the documented gradient.
  Tensor<double> z = rnd({3, 3}, 37);
  for (int j = 0; j < 3; ++j) z.at({1, j}) = 0;
  GRADCHECK_OP("norm", on1([](const V& v) { return norm(v, -1); }), {z});
}

TEST(OpsGradcheck, ReshapeTransposePermute) {
  const Tensor<double> x = rnd({2, 3, 4}, 38);
  GRADCHECK_OP("reshape", on1([](const V& v) { return reshape(v, {4, -1}); }), {x});
  GRADCHECK_OP("reshape", on1([](const V& v) { return reshape(v, {24}); }), {x});
  GRADCHECK_OP("transpose", on1([](const V& v) { return transpose(v); }), {x});
  GRADCHECK_OP("transpose", on1([](const V& v) { return transpose(v); }), {rnd({3, 5}, 39)});
  GRADCHECK_OP("permute", on1([](const V& v) { return permute(v, {2, 0, 1}); }), {x});
  GRADCHECK_OP("permute", on1([](const V& v) { return permute(v, {-1, 1, 0}); }), {x});
  GRADCHECK_OP("permute", on1([](const V& v) {
                 return permute(v, {1, 3, 0, 2});
               }),
               {rnd({2, 3, 2, 2}, 40)});
}

TEST(OpsGradcheck, Concat) {
  for (int axis : {0, 1, -1}) {
    Shape a{2, 3, 2}, b{2, 3, 2}, c{2, 3, 2};
    const int ax = axis < 0 ? axis + 3 : axis;
    b[ax] = 1;
    c[ax] = 3;
    GRADCHECK_OP("concat", [=](const Vs& v) { return concat(v, axis); },
                 {rnd(a, 41), rnd(b, 42), rnd(c, 43)});
  }
  // One input a constant: only the others get gradients.
  const V k = constant(rnd({2, 2}, 44));
  GRADCHECK_OP("concat", on1([k](const V& v) {
                 return concat<double>({k, v, k}, 1);
               }),
               {rnd({2, 3}, 45)});
}

TEST(OpsGradcheck, SliceIndexSelect) {
  const Tensor<double> x = rnd({3, 5, 2}, 46);
  GRADCHECK_OP("slice", on1([](const V& v) { return slice(v, 1, 1, 4); }), {x});
  GRADCHECK_OP("slice", on1([](const V& v) { return slice(v, -1, 0, 1); }), {x});
  GRADCHECK_OP("slice", on1([](const V& v) { return slice(v, 0, -2, 3); }), {x});
  GRADCHECK_OP("index_select", on1([](const V& v) {
                 return index_select(v, 1, {4, 0, 4, 2, 4});
               }),
               {x});
  GRADCHECK_OP("index_select", on1([](const V& v) { return index_select(v, -1, {1, 1}); }), {x});
  GRADCHECK_OP("index_select", on1([](const V& v) { return index_select(v, 0, {2}); }), {x});
}

// A composite, as the losses use them: gradients flow through chains and shared inputs.
TEST(OpsGradcheck, Composite) {
  GRADCHECK_OP("mul",
               [](const Vs& v) {
                 const V d = norm(sub(v[0], v[1]), -1);  // [4]
                 return mean(mul(softmax(scale(d, -1.0), 0), d)) + sum(mul(v[0], v[0]));
               },
               {rnd({4, 3}, 47), rnd({1, 3}, 48)});
}

}  // namespace
}  // namespace sixpack::autograd
