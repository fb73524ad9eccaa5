// Optimisers against hand-computed updates, their state round trip, gradient clipping, and an
// end-to-end MLP fit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "autograd/ops.h"
#include "autograd/optimizers.h"
#include "core/errors.h"

namespace sixpack::autograd {
namespace {

using ::testing::HasSubstr;

Var<double> scalar_param(double value) { return parameter(Tensor<double>({1}, value)); }
void set_grad(Var<double>& p, double g) { p.mutable_grad()[0] = g; }

TEST(Adam, FirstStepsMatchHandComputedValues) {
  Var<double> p = scalar_param(1.0);
  Adam<double> adam({p}, {.lr = 0.1});
  // Step 1 (g = 0.5): m = 0.05, v = 0.00025; bias-corrected m = 0.5 and v = 0.25, so the
  // update is lr * 0.5 / (sqrt(0.25) + 1e-8).
  set_grad(p, 0.5);
  adam.step();
  EXPECT_NEAR(p.value()[0], 1 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);
  // Step 2 (g = -0.25): m = 0.9 * 0.05 - 0.1 * 0.25 = 0.02, v = 0.999 * 0.00025 + 0.001 * 0.0625
  // = 0.00031225; corrections 1 - 0.9^2 = 0.19 and 1 - 0.999^2 = 0.001999.
  set_grad(p, -0.25);
  adam.step();
  const double p2 = 0.900000002 - 0.1 * (0.02 / 0.19) / (std::sqrt(0.00031225 / 0.001999) + 1e-8);
  EXPECT_NEAR(p.value()[0], p2, 1e-12);
  EXPECT_NEAR(p.value()[0], 0.8733662987078463, 1e-12);
  EXPECT_EQ(adam.step_count(), 2);
}

TEST(Adam, WeightDecayIsAddedToTheGradient) {
  Var<double> p = scalar_param(1.0);
  Adam<double> adam({p}, {.lr = 0.1, .weight_decay = 0.1});
  set_grad(p, 0.5);  // effective gradient 0.5 + 0.1 * 1 = 0.6: step 1 is still ~lr
  adam.step();
  EXPECT_NEAR(p.value()[0], 1 - 0.1 * 0.6 / (0.6 + 1e-8), 1e-15);
  const double p1 = p.value()[0];
  set_grad(p, -0.25);  // effective g = -0.25 + 0.1 p1 (about -0.16)
  adam.step();
  const double g = -0.25 + 0.1 * p1;
  const double m = 0.9 * 0.06 + 0.1 * g, v = 0.999 * 0.00036 + 0.001 * g * g;
  EXPECT_NEAR(p.value()[0], p1 - 0.1 * (m / 0.19) / (std::sqrt(v / 0.001999) + 1e-8), 1e-12);
}

TEST(Sgd, MomentumMatchesHandComputedValues) {
  Var<double> p = scalar_param(1.0);
  Sgd<double> sgd({p}, {.lr = 0.1, .momentum = 0.9});
  set_grad(p, 0.5);  // b = 0.5 (first step: the gradient itself), p = 1 - 0.05
  sgd.step();
  EXPECT_NEAR(p.value()[0], 0.95, 1e-15);
  set_grad(p, -0.25);  // b = 0.45 - 0.25 = 0.2, p = 0.95 - 0.02
  sgd.step();
  EXPECT_NEAR(p.value()[0], 0.93, 1e-15);
  set_grad(p, 1.0);  // b = 0.18 + 1 = 1.18, p = 0.93 - 0.118
  sgd.step();
  EXPECT_NEAR(p.value()[0], 0.812, 1e-15);
}

TEST(Sgd, PlainAndWeightDecay) {
  Var<double> p = scalar_param(1.0);
  Sgd<double> sgd({p}, {.lr = 0.1, .weight_decay = 0.1});
  set_grad(p, 0.5);  // p = 1 - 0.1 * (0.5 + 0.1)
  sgd.step();
  EXPECT_NEAR(p.value()[0], 0.94, 1e-15);
  sgd.zero_grad();
  EXPECT_EQ(p.grad()[0], 0);
}

TEST(ClipGradNorm, ScalesOnlyAboveTheLimit) {
  Var<double> a = parameter(Tensor<double>({2})), b = scalar_param(0);
  a.mutable_grad() = Tensor<double>({2}, {3, 4});
  set_grad(b, 12);
  EXPECT_DOUBLE_EQ(clip_grad_norm<double>({a, b}, 20.0), 13.0);  // below: unchanged
  EXPECT_EQ(a.grad()[0], 3);
  EXPECT_DOUBLE_EQ(clip_grad_norm<double>({a, b}, 6.5), 13.0);
  const double f = 6.5 / (13 + 1e-6);
  EXPECT_DOUBLE_EQ(a.grad()[1], 4 * f);
  EXPECT_DOUBLE_EQ(b.grad()[0], 12 * f);
  EXPECT_NEAR(clip_grad_norm<double>({a, b}, 100.0), 6.5, 1e-6);
}

TEST(OptimizerState, AdamRoundTripContinuesIdentically) {
  const std::vector<std::string> names{"w", "b"};
  auto run = [&](Adam<double>& adam, std::vector<Var<double>>& ps, int steps) {
    for (int s = 0; s < steps; ++s) {
      for (auto& p : ps) p.mutable_grad().array() = p.value().array().sin() + 0.1 * s;
      adam.step();
    }
  };
  std::vector<Var<double>> ps{parameter(Tensor<double>({2, 2}, {1, 2, 3, 4})), scalar_param(-1)};
  Adam<double> adam(ps, {.lr = 0.01});
  run(adam, ps, 3);
  const auto state = adam.state(names);
  EXPECT_EQ(state.size(), 5u);
  EXPECT_EQ(state.at("adam.step")[0], 3);
  EXPECT_EQ(state.at("adam.m.w").shape(), (Shape{2, 2}));

  std::vector<Var<double>> qs{parameter(ps[0].value()), parameter(ps[1].value())};
  Adam<double> resumed(qs, {.lr = 0.01});
  resumed.load_state(state, names);
  EXPECT_EQ(resumed.step_count(), 3);
  run(adam, ps, 2);
  run(resumed, qs, 2);
  EXPECT_EQ(ps[0].value().values(), qs[0].value().values());
  EXPECT_EQ(ps[1].value().values(), qs[1].value().values());
}

TEST(OptimizerState, SgdRoundTripAndErrors) {
  Var<double> p = scalar_param(1.0);
  Sgd<double> sgd({p}, {.lr = 0.1, .momentum = 0.9});
  set_grad(p, 0.5);
  sgd.step();
  auto state = sgd.state({"p"});
  EXPECT_EQ(state.at("sgd.momentum.p")[0], 0.5);
  Var<double> q = scalar_param(p.value()[0]);
  Sgd<double> resumed({q}, {.lr = 0.1, .momentum = 0.9});
  resumed.load_state(state, {"p"});
  set_grad(p, -0.25);
  set_grad(q, -0.25);
  sgd.step();
  resumed.step();  // uses the loaded momentum, not the first-step rule
  EXPECT_EQ(q.value()[0], p.value()[0]);

  auto error_of = [&](const std::map<std::string, Tensor<double>>& s,
                      const std::vector<std::string>& names) {
    try {
      resumed.load_state(s, names);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of(state, {"x"}), HasSubstr("missing key 'sgd.momentum.x'"));
  EXPECT_THAT(error_of(state, {"p", "q"}), HasSubstr("2 names for 1 parameters"));
  state["sgd.momentum.p"] = Tensor<double>({2});
  EXPECT_THAT(error_of(state, {"p"}), HasSubstr("'sgd.momentum.p' has shape [2], expected [1]"));
}

// A 2 -> 16 -> 1 tanh MLP fits y = sin(2 x0) x1 on 64 points: Adam cuts the loss 10x.
TEST(Adam, TrainsSmallMlp) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<float> unit(-1, 1);
  auto uniform = [&](Shape shape, float limit) {
    Tensor<float> t(std::move(shape));
    for (int64_t k = 0; k < t.numel(); ++k) t[k] = limit * unit(rng);
    return t;
  };
  const Tensor<float> x = uniform({64, 2}, 1);
  Tensor<float> y({64, 1});
  for (int i = 0; i < 64; ++i) y[i] = std::sin(2 * x.at({i, 0})) * x.at({i, 1});
  std::vector<Var<float>> params{parameter(uniform({16, 2}, 0.7f)), parameter(uniform({16}, 0.7f)),
                                 parameter(uniform({1, 16}, 0.25f)),
                                 parameter(uniform({1}, 0.25f))};
  auto loss = [&] {
    const Var<float> h = tanh(linear(constant(x), params[0], params[1]));
    const Var<float> d = sub(linear(h, params[2], params[3]), constant(y));
    return mean(mul(d, d));
  };
  Adam<float> adam(params, {.lr = 0.02f});
  const float initial = loss().value()[0];
  clear_tape<float>();
  for (int step = 0; step < 500; ++step) {
    adam.zero_grad();
    backward(loss());
    adam.step();
  }
  const float final_loss = loss().value()[0];
  clear_tape<float>();
  RecordProperty("initial_loss", std::to_string(initial));
  RecordProperty("final_loss", std::to_string(final_loss));
  EXPECT_LT(final_loss, initial / 10) << "initial " << initial << ", final " << final_loss;
}

}  // namespace
}  // namespace sixpack::autograd
