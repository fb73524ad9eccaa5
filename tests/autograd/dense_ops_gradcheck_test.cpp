// Gradient checks and forward correctness of the dense ops: linear algebra, geometry, images.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>

#include "autograd/ops.h"
#include "core/errors.h"
#include "tests/autograd/gradcheck_testing.h"

namespace sixpack::autograd {
namespace {

using Vars = std::vector<Var<double>>;
using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Tensor<double> tensor3(const Mat3& m) {
  return Tensor<double>({3, 3}, std::vector<double>(m.data(), m.data() + 9));
}
Mat3 mat3(const Tensor<double>& t) { return Eigen::Map<const Mat3>(t.data()); }

// A random rotation (proper, det +1) from a seed.
Mat3 random_rotation(uint64_t seed) {
  const Tensor<double> q = random_tensor({4}, seed);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Q1 diag(s) Q2^T with random rotations: a matrix with prescribed singular values.
Tensor<double> with_singular_values(const Eigen::Vector3d& s, uint64_t seed) {
  return tensor3(random_rotation(seed) * s.asDiagonal() * random_rotation(seed + 100).transpose());
}

// ---- matmul, linear ---------------------------------------------------------------------------

TEST(DenseOps, MatmulGradients) {
  GRADCHECK_OP("matmul", [](const Vars& v) { return matmul(v[0], v[1]); },
               {random_tensor({4, 5}, 1), random_tensor({5, 3}, 2)});
  GRADCHECK_OP("matmul", [](const Vars& v) { return matmul(v[0], v[1]); },
               {random_tensor({2, 3, 4}, 3), random_tensor({2, 4, 5}, 4)});
  // The same input on both sides accumulates both contributions.
  GRADCHECK_OP("matmul", [](const Vars& v) { return matmul(v[0], v[0]); },
               {random_tensor({3, 3}, 5)});
}

TEST(DenseOps, MatmulForwardAndShapeErrors) {
  const Tensor<double> a = random_tensor({2, 3, 4}, 6), b = random_tensor({2, 4, 2}, 7);
  const Tensor<double> c = matmul(constant(a), constant(b)).value();
  ASSERT_EQ(c.shape(), (Shape{2, 3, 2}));
  for (int64_t i = 0; i < 2; ++i) {
    const Eigen::MatrixXd expected =
        a.matrix(6, 4).middleRows(3 * i, 3) * b.matrix(8, 2).middleRows(4 * i, 4);
    EXPECT_LT((c.matrix(6, 2).middleRows(3 * i, 3) - expected).norm(), 1e-12);
  }
  EXPECT_THROW(matmul(constant(a), constant(random_tensor({2, 3, 2}, 8))), core::Error);
  EXPECT_THROW(matmul(constant(a), constant(random_tensor({3, 4, 2}, 8))), core::Error);
}

TEST(DenseOps, LinearGradients) {
  GRADCHECK_OP("linear", [](const Vars& v) { return linear(v[0], v[1], v[2]); },
               {random_tensor({6, 5}, 1), random_tensor({4, 5}, 2), random_tensor({4}, 3)});
  GRADCHECK_OP("linear", [](const Vars& v) { return linear(v[0], v[1], Var<double>()); },
               {random_tensor({3, 5}, 4), random_tensor({2, 5}, 5)});
}

TEST(DenseOps, LinearForward) {
  const Tensor<double> x = random_tensor({3, 4}, 1), w = random_tensor({2, 4}, 2),
                       b({2}, {0.5, -1});
  const Tensor<double> y = linear(constant(x), constant(w), constant(b)).value();
  const Eigen::MatrixXd expected =
      (x.matrix() * w.matrix().transpose()).rowwise() + Eigen::RowVector2d(0.5, -1);
  EXPECT_LT((y.matrix() - expected).norm(), 1e-12);
  try {
    linear(constant(x), constant(random_tensor({2, 3}, 3)), Var<double>());
    FAIL() << "expected a shape error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("linear"), std::string::npos) << e.what();
  }
}

// ---- cdist, det3 ------------------------------------------------------------------------------

TEST(DenseOps, CdistGradients) {
  GRADCHECK_OP("cdist", [](const Vars& v) { return cdist(v[0], v[1]); },
               {random_tensor({5, 3}, 1), random_tensor({4, 3}, 2)});
}

TEST(DenseOps, CdistCoincidentPointsHaveFiniteZeroGradient) {
  Tensor<double> a = random_tensor({3, 3}, 3), b = random_tensor({2, 3}, 4);
  for (int k = 0; k < 3; ++k) b.at({1, k}) = a.at({0, k});  // b_1 == a_0
  Var<double> va = parameter(a), vb = parameter(b);
  const Var<double> d = cdist(va, vb);
  EXPECT_EQ(d.value().at({0, 1}), 0.0);
  // Only the pair (a_0, b_1) is seeded: its distance is 0 there, so its gradient is exactly 0.
  Tensor<double> seed({3, 2});
  seed.at({0, 1}) = 1;
  backward(d, seed);
  EXPECT_EQ(va.grad().array().abs().maxCoeff(), 0.0);
  EXPECT_EQ(vb.grad().array().abs().maxCoeff(), 0.0);
  // Finite differences agree at coincident points too (|x| has a symmetric difference of 0).
  GRADCHECK_OP("cdist", [](const Vars& v) { return cdist(v[0], v[1]); }, {a, b});
}

TEST(DenseOps, Det3GradientsAndValues) {
  GRADCHECK_OP("det3", [](const Vars& v) { return det3(v[0]); }, {random_tensor({3, 3}, 1)});
  GRADCHECK_OP("det3", [](const Vars& v) { return det3(v[0]); }, {random_tensor({4, 3, 3}, 2)});
  // Rank 2: det 0, but the cofactor gradient is not zero (at rank 1 it would be, and checked
  // nothing).
  Tensor<double> singular({3, 3}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  GRADCHECK_OP("det3", [](const Vars& v) { return det3(v[0]); }, {singular});
  const Tensor<double> x = random_tensor({2, 3, 3}, 3);
  const Tensor<double> d = det3(constant(x)).value();
  ASSERT_EQ(d.shape(), Shape{2});
  for (int64_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(d[i], Mat3(x.matrix(6, 3).middleRows(3 * i, 3)).determinant(), 1e-14);
  }
  EXPECT_EQ(det3(constant(random_tensor({3, 3}, 4))).shape(), Shape{1});
}

// ---- svd3 -------------------------------------------------------------------------------------

// U diag(S) V^T from svd3's outputs.
Var<double> reconstruct(const Var<double>& x) {
  const Svd3<double> s = svd3(x);
  return linear(mul(s.U, s.S), s.V, Var<double>());
}
// U V^T: invariant under the sign and rotation gauges of U and V.
Var<double> polar(const Var<double>& x) {
  const Svd3<double> s = svd3(x);
  return linear(s.U, s.V, Var<double>());
}

TEST(DenseOps, Svd3Forward) {
  const Tensor<double> x = random_tensor({3, 3}, 11);
  const Svd3<double> s = svd3(constant(x));
  const Mat3 u = mat3(s.U.value()), v = mat3(s.V.value());
  const Eigen::Vector3d sv(s.S.value()[0], s.S.value()[1], s.S.value()[2]);
  EXPECT_LT((u * sv.asDiagonal() * v.transpose() - mat3(x)).norm(), 1e-12);
  EXPECT_LT((u.transpose() * u - Mat3::Identity()).norm(), 1e-12);
  EXPECT_LT((v.transpose() * v - Mat3::Identity()).norm(), 1e-12);
  EXPECT_GE(sv[0], sv[1]);
  EXPECT_GE(sv[1], sv[2]);
  EXPECT_GE(sv[2], 0.0);
}

TEST(DenseOps, Svd3Gradients) {
  const auto singular_values = [](const Vars& v) { return svd3(v[0]).S; };
  const auto reconstruction = [](const Vars& v) { return reconstruct(v[0]); };
  const auto polar_factor = [](const Vars& v) { return polar(v[0]); };
  const Tensor<double> distinct = with_singular_values({3, 1.5, 0.5}, 1);
  GRADCHECK_OP("svd3", singular_values, {distinct});
  GRADCHECK_OP("svd3", reconstruction, {distinct});
  GRADCHECK_OP("svd3", polar_factor, {distinct});
  GRADCHECK_OP("svd3", reconstruction, {random_tensor({3, 3}, 2)});
  // Nearly repeated singular values: U and V individually turn fast, gauge-invariant functions
  // of them stay smooth, and the unclamped 1/(s_j^2 - s_i^2) terms must cancel correctly.
  const Tensor<double> near = with_singular_values({2, 1 + 1e-3, 1}, 3);
  GRADCHECK_OP("svd3", singular_values, {near});
  GRADCHECK_OP("svd3", polar_factor, {near});
  GRADCHECK_OP("svd3", reconstruction, {near});
}

TEST(DenseOps, Svd3RepeatedSingularValuesGiveFiniteGradients) {
  // Exactly diagonal, so the computed s_1 and s_2 are exactly equal: 1 / (s_2^2 - s_1^2) is
  // infinite unless clamped.
  Var<double> x = parameter(Tensor<double>({3, 3}, {2, 0, 0, 0, 1, 0, 0, 0, 1}));
  const Svd3<double> s = svd3(x);
  ASSERT_EQ(s.S.value()[1], s.S.value()[2]);
  backward(sum(add(sum(s.U), sum(s.V))));
  EXPECT_TRUE(x.grad().array().isFinite().all());
  // The singular values are smooth there: d(s_0 + s_1 + s_2)/dX = U V^T = I, d s_0 / dX = e0 e0^T.
  x.zero_grad();
  backward(sum(svd3(x).S));
  EXPECT_LT((x.grad().matrix() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  x.zero_grad();
  backward(index_select(svd3(x).S, 0, {0}));
  Eigen::Matrix3d e00 = Eigen::Matrix3d::Zero();
  e00(0, 0) = 1;
  EXPECT_LT((x.grad().matrix() - e00).cwiseAbs().maxCoeff(), 1e-9);
}

// ---- kabsch_rotation --------------------------------------------------------------------------

TEST(DenseOps, KabschRecoversKnownRotation) {
  const Mat3 r = random_rotation(21);
  const Tensor<double> p = random_tensor({10, 3}, 22);
  const Eigen::MatrixXd q = p.matrix() * r.transpose();          // q_i = R p_i
  const Tensor<double> h = tensor3(p.matrix().transpose() * q);  // sum_i p_i q_i^T
  const Mat3 estimate = mat3(kabsch_rotation(constant(h)).value());
  EXPECT_LT((estimate - r).cwiseAbs().maxCoeff(), 1e-9);
  // Planar points: H has rank 2, the reflection fix still yields the rotation.
  Tensor<double> flat = p;
  for (int64_t i = 0; i < 10; ++i) flat.at({i, 2}) = 0;
  const Eigen::MatrixXd qf = flat.matrix() * r.transpose();
  const Mat3 flat_estimate =
      mat3(kabsch_rotation(constant(tensor3(flat.matrix().transpose() * qf))).value());
  EXPECT_LT((flat_estimate - r).cwiseAbs().maxCoeff(), 1e-9);
  // Float: same rotation to float precision.
  const Mat3 single = mat3(kabsch_rotation(constant(h.cast<float>())).value().cast<double>());
  EXPECT_LT((single - r).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(DenseOps, KabschGradients) {
  const auto rotation = [](const Vars& v) { return kabsch_rotation(v[0]); };
  GRADCHECK_OP("kabsch_rotation", rotation, {random_tensor({3, 3}, 1)});
  GRADCHECK_OP("kabsch_rotation", rotation, {with_singular_values({3, 2, 1}, 2)});
  // Two (and three) equal singular values: the polar factor is smooth there.
  GRADCHECK_OP("kabsch_rotation", rotation, {with_singular_values({2, 1, 1}, 3)});
  GRADCHECK_OP("kabsch_rotation", rotation, {with_singular_values({2, 2, 1}, 4)});
  GRADCHECK_OP("kabsch_rotation", rotation, {with_singular_values({1, 1, 1}, 5)});
  // Reflection: det(H) < 0, so the result is V diag(1, 1, -1) U^T.
  Mat3 reflect = Mat3::Identity();
  reflect(2, 2) = -1;
  const Tensor<double> h = tensor3(mat3(with_singular_values({3, 2, 1}, 6)) * reflect);
  ASSERT_LT(mat3(h).determinant(), 0);
  const Mat3 r = mat3(kabsch_rotation(constant(h)).value());
  EXPECT_NEAR(r.determinant(), 1, 1e-12);
  GRADCHECK_OP("kabsch_rotation", rotation, {h});
  const Tensor<double> h_repeated = tensor3(mat3(with_singular_values({2, 2, 1}, 7)) * reflect);
  GRADCHECK_OP("kabsch_rotation", rotation, {h_repeated});
}

// ---- conv2d -----------------------------------------------------------------------------------

// Direct-loop convolution, the reference for the im2col + GEMM version.
Tensor<double> naive_conv2d(const Tensor<double>& x, const Tensor<double>& w,
                            const Tensor<double>* b, int stride, int pad) {
  const int64_t batch = x.size(0), c_in = x.size(1), h = x.size(2), wd = x.size(3);
  const int64_t c_out = w.size(0), k = w.size(2);
  const int64_t ho = (h + int64_t{2} * pad - k) / stride + 1,
                wo = (wd + int64_t{2} * pad - k) / stride + 1;
  Tensor<double> y({batch, c_out, ho, wo});
  for (int64_t n = 0; n < batch; ++n)
    for (int64_t o = 0; o < c_out; ++o)
      for (int64_t oy = 0; oy < ho; ++oy)
        for (int64_t ox = 0; ox < wo; ++ox) {
          double acc = b ? (*b)[o] : 0;
          for (int64_t c = 0; c < c_in; ++c)
            for (int64_t ky = 0; ky < k; ++ky)
              for (int64_t kx = 0; kx < k; ++kx) {
                const int64_t iy = oy * stride - pad + ky, ix = ox * stride - pad + kx;
                if (iy >= 0 && iy < h && ix >= 0 && ix < wd) {
                  acc += w.at({o, c, ky, kx}) * x.at({n, c, iy, ix});
                }
              }
          y.at({n, o, oy, ox}) = acc;
        }
  return y;
}

struct ConvCase {
  Shape x, w;
  int stride, pad;
  bool bias;
};

TEST(DenseOps, Conv2dMatchesNaiveLoops) {
  const std::vector<ConvCase> cases = {
      {{2, 3, 7, 6}, {4, 3, 3, 3}, 2, 1, true},
      {{1, 2, 5, 5}, {3, 2, 3, 3}, 1, 0, false},
      {{1, 2, 6, 4}, {2, 2, 1, 1}, 1, 0, true},    // no im2col
      {{1, 2, 5, 7}, {2, 2, 5, 5}, 3, 2, true},    // wide pad
      {{1, 1, 2, 2}, {1, 1, 3, 3}, 1, 1, false}};  // kernel > image
  uint64_t seed = 1;
  for (const ConvCase& c : cases) {
    const Tensor<double> x = random_tensor(c.x, seed++), w = random_tensor(c.w, seed++);
    const Tensor<double> b = random_tensor({c.w[0]}, seed++);
    const Tensor<double> y =
        conv2d(constant(x), constant(w), c.bias ? constant(b) : Var<double>(), c.stride, c.pad)
            .value();
    const Tensor<double> expected = naive_conv2d(x, w, c.bias ? &b : nullptr, c.stride, c.pad);
    ASSERT_EQ(y.shape(), expected.shape());
    EXPECT_LT((y.array() - expected.array()).abs().maxCoeff(), 1e-12) << core::shape_string(c.x);
  }
}

TEST(DenseOps, Conv2dGradients) {
  GRADCHECK_OP(
      "conv2d", [](const Vars& v) { return conv2d(v[0], v[1], v[2], 2, 1); },
      {random_tensor({2, 3, 7, 6}, 1), random_tensor({4, 3, 3, 3}, 2), random_tensor({4}, 3)});
  GRADCHECK_OP("conv2d", [](const Vars& v) { return conv2d(v[0], v[1], Var<double>(), 1, 1); },
               {random_tensor({1, 2, 5, 4}, 4), random_tensor({3, 2, 3, 3}, 5)});
  GRADCHECK_OP(
      "conv2d", [](const Vars& v) { return conv2d(v[0], v[1], v[2], 1, 0); },
      {random_tensor({2, 3, 4, 3}, 6), random_tensor({2, 3, 1, 1}, 7), random_tensor({2}, 8)});
}

TEST(DenseOps, Conv2dFloatMatchesDouble) {
  const Tensor<double> x = random_tensor({1, 8, 9, 9}, 1), w = random_tensor({5, 8, 3, 3}, 2);
  const Tensor<float> y =
      conv2d(constant(x.cast<float>()), constant(w.cast<float>()), Var<float>(), 2, 1).value();
  const Tensor<double> expected = naive_conv2d(x, w, nullptr, 2, 1);
  EXPECT_LT((y.cast<double>().array() - expected.array()).abs().maxCoeff(), 1e-5);
}

TEST(DenseOps, Conv2dShapeErrorNamesTheOp) {
  try {
    conv2d(constant(random_tensor({1, 3, 5, 5}, 1)), constant(random_tensor({2, 4, 3, 3}, 2)),
           Var<double>(), 1, 0);
    FAIL() << "expected a shape error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("conv2d"), std::string::npos) << e.what();
  }
}

// ---- upsample_bilinear_at ---------------------------------------------------------------------

TEST(DenseOps, UpsampleBilinearAtHandComputed) {
  // Per axis, align_corners=false with factor 2: out0 = x0, out1 = 0.75 x0 + 0.25 x1,
  // out2 = 0.25 x0 + 0.75 x1, out3 = x1 (source index clamped at both ends). Channel 1 is
  // channel 0 times 10.
  const Tensor<double> x({2, 2, 2}, {1, 2, 3, 4, 10, 20, 30, 40});
  const std::vector<double> plane = {1,   1.25, 1.75, 2,   1.5, 1.75, 2.25, 2.5,
                                     2.5, 2.75, 3.25, 3.5, 3,   3.25, 3.75, 4};
  const std::vector<int64_t> pixels = {15, 0, 5, 5, 9, 3};  // any order, repeats allowed
  const Tensor<double> y = upsample_bilinear_at(constant(x), 2, pixels).value();
  ASSERT_EQ(y.shape(), (Shape{6, 2}));
  for (int64_t i = 0; i < 6; ++i) {
    const double expected = plane[static_cast<size_t>(pixels[static_cast<size_t>(i)])];
    EXPECT_DOUBLE_EQ(y.at({i, 0}), expected) << i;
    EXPECT_DOUBLE_EQ(y.at({i, 1}), 10 * expected) << i;
  }
}

TEST(DenseOps, UpsampleBilinearAtGradients) {
  GRADCHECK_OP("upsample_bilinear_at",
               [](const Vars& v) {
                 return upsample_bilinear_at(v[0], 2, {0, 7, 7, 23, 12, 5});
               },
               {random_tensor({2, 3, 4}, 1)});
  GRADCHECK_OP("upsample_bilinear_at",
               [](const Vars& v) {
                 return upsample_bilinear_at(v[0], 3, {53, 0, 20, 31});
               },
               {random_tensor({2, 2, 3}, 2)});
}

TEST(DenseOps, UpsampleBilinearAtPixelOutsideIsAnError) {
  EXPECT_THROW(upsample_bilinear_at(constant(random_tensor({1, 2, 2}, 3)), 2, {16}), core::Error);
  EXPECT_THROW(upsample_bilinear_at(constant(random_tensor({1, 2, 2}, 3)), 2, {-1}), core::Error);
}

// ---- float instantiation ----------------------------------------------------------------------

// The precision of a Var, for constants in generic lambdas: Scalar<decltype(x)>(0.5).
template <typename V>
struct ScalarOf;
template <typename T>
struct ScalarOf<Var<T>> {
  using type = T;
};
template <typename V>
using Scalar = typename ScalarOf<std::decay_t<V>>::type;

// Value and input gradients (after backward with a fixed random seed) of f in precision T.
template <typename T, typename F>
std::vector<Tensor<double>> value_and_grads(const F& f, const std::vector<Tensor<double>>& inputs) {
  std::vector<Var<T>> vars;
  vars.reserve(inputs.size());
  for (const auto& x : inputs) vars.push_back(parameter(x.template cast<T>()));
  const Var<T> y = f(vars);
  backward(y, random_tensor(y.shape(), 99).template cast<T>());
  std::vector<Tensor<double>> out{y.value().template cast<double>()};
  for (const auto& v : vars) out.push_back(v.grad().template cast<double>());
  return out;
}

// Training runs the float instantiation: its values and gradients match double's.
template <typename F>
void expect_float_matches_double(const char* op, const F& f,
                                 const std::vector<Tensor<double>>& inputs) {
  const auto single = value_and_grads<float>(f, inputs),
             reference = value_and_grads<double>(f, inputs);
  for (size_t i = 0; i < reference.size(); ++i) {
    const double scale = 1 + reference[i].array().abs().maxCoeff();
    EXPECT_LT((single[i].array() - reference[i].array()).abs().maxCoeff(), 1e-5 * scale)
        << op << (i == 0 ? " value" : " gradient of input ")
        << (i == 0 ? "" : std::to_string(i - 1));
  }
}

TEST(DenseOps, FloatMatchesDouble) {
  std::set<std::string> covered;
  // Every op goes through `check`, which records it, so the list can be checked for gaps.
  const auto check = [&](const char* op, const auto& f, const std::vector<Tensor<double>>& inputs) {
    expect_float_matches_double(op, f, inputs);
    covered.insert(op);
  };
  const Tensor<double> a = random_tensor({3, 4}, 20), b = random_tensor({3, 4}, 21);
  const Tensor<double> positive = random_tensor({3, 4}, 22, 0.5, 2), row = random_tensor({4}, 23);
  check("add", [](const auto& v) { return add(v[0], v[1]); }, {a, row});
  check("sub", [](const auto& v) { return sub(v[0], v[1]); }, {a, row});
  check("mul", [](const auto& v) { return mul(v[0], v[1]); }, {a, b});
  check("div", [](const auto& v) { return div(v[0], v[1]); }, {a, positive});
  check("minimum", [](const auto& v) { return minimum(v[0], v[1]); }, {a, b});
  check("maximum", [](const auto& v) { return maximum(v[0], v[1]); }, {a, b});
  check("atan2", [](const auto& v) { return atan2(v[0], v[1]); }, {a, b});
  // UNARY(op, input, expression of x, the one input); c(k) is the constant k in x's precision.
#define UNARY(op, input, ...)                                                              \
  check(op,                                                                                \
        [](const auto& v) {                                                                \
          const auto& x = v[0];                                                            \
          [[maybe_unused]] const auto c = [](double k) { return Scalar<decltype(x)>(k); }; \
          return __VA_ARGS__;                                                              \
        },                                                                                 \
        {input})
  UNARY("scale", a, scale(x, c(-2.5)));
  UNARY("add_scalar", a, add_scalar(x, c(0.7)));
  UNARY("relu", a, relu(x));
  UNARY("leaky_relu", a, leaky_relu(x));
  UNARY("sigmoid", a, sigmoid(x));
  UNARY("tanh", a, tanh(x));
  UNARY("exp", a, exp(x));
  UNARY("log", positive, log(x));
  UNARY("sqrt", positive, sqrt(x));
  UNARY("pow", positive, pow(x, c(1.7)));
  UNARY("abs", a, abs(x));
  UNARY("clamp", a, clamp(x, c(-0.5), c(0.5)));
  UNARY("asin", a, asin(scale(x, c(0.9))));
  UNARY("acos", a, acos(scale(x, c(0.9))));
  UNARY("sum", a, sum(x, 1));
  UNARY("amin", a, amin(x, 0));
  UNARY("amax", a, amax(x, 1));
  UNARY("softmax", a, softmax(x, 1));
  UNARY("log_softmax", a, log_softmax(x, 0));
  UNARY("norm", a, norm(x, 1));
  UNARY("reshape", a, reshape(x, {2, -1}));
  UNARY("transpose", a, transpose(x));
  UNARY("permute", a, permute(x, {1, 0}));
  UNARY("concat", a, concat(std::vector{x, scale(x, c(2))}, 0));
  UNARY("slice", a, slice(x, 1, 1, 3));
  UNARY("index_select", a, index_select(x, 1, {3, 0, 3}));
#undef UNARY
  check("matmul", [](const auto& v) { return matmul(v[0], v[1]); },
        {random_tensor({2, 3, 4}, 1), random_tensor({2, 4, 5}, 2)});
  check("linear", [](const auto& v) { return linear(v[0], v[1], v[2]); },
        {random_tensor({6, 5}, 3), random_tensor({4, 5}, 4), random_tensor({4}, 5)});
  check("cdist", [](const auto& v) { return cdist(v[0], v[1]); },
        {random_tensor({5, 3}, 6), random_tensor({4, 3}, 7)});
  check("det3", [](const auto& v) { return det3(v[0]); }, {random_tensor({2, 3, 3}, 8)});
  check("svd3", [](const auto& v) { return svd3(v[0]).S; },
        {with_singular_values({3, 1.5, 0.5}, 9)});
  check("kabsch_rotation", [](const auto& v) { return kabsch_rotation(v[0]); },
        {with_singular_values({3, 2, 1}, 10)});
  check("conv2d", [](const auto& v) { return conv2d(v[0], v[1], v[2], 2, 1); },
        {random_tensor({2, 3, 7, 6}, 11), random_tensor({4, 3, 3, 3}, 12), random_tensor({4}, 13)});
  check("upsample_bilinear_at",
        [](const auto& v) {
          return upsample_bilinear_at(v[0], 2, {0, 9, 9, 47});
        },
        {random_tensor({2, 3, 4}, 14)});
  for (const char* name : op_names()) EXPECT_TRUE(covered.contains(name)) << name;
}

}  // namespace
}  // namespace sixpack::autograd
