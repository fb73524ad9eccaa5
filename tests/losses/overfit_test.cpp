// Training end to end on one pair: the network, every loss and Adam together must be able to
// over-fit it.
#include <gtest/gtest.h>

#include "autograd/optimizers.h"
#include "losses/pair_loss.h"
#include "models/sixpack_net.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::losses {
namespace {

double train_step(const models::SixPackNet<float>& net, const core::TrainingPair& pair,
                  const LossConfig& loss, autograd::Adam<float>& adam) {
  std::array<FramePrediction<float>, 2> p;
  for (int f = 0; f < 2; ++f) {
    const auto out = net.forward(pair.frames[f]);
    p[f] = {out.confidence, out.keypoints};
  }
  const LossTerms<float> terms = pair_losses(p, pair, loss);
  adam.zero_grad();
  autograd::backward(terms.total);
  adam.step();
  return terms.total.value()[0];
}

TEST(Overfit, TotalLossFallsEightfoldIn300AdamSteps) {
  for (const auto& [symmetric, cube_units] :
       {std::pair{false, true}, {true, true}, {true, false}}) {
    LossConfig loss;
    loss.cube_units = cube_units;
    const core::TrainingPair pair =
        testing::make_synthetic_pair({.points = 64, .grid = 3, .crop = 16, .symmetric = symmetric});
    models::NetConfig config;
    config.crop_size = 16;
    config.width_divisor = 4;
    models::SixPackNet<float> net(config, 11);
    // A high rate: the attention head must sharpen a 27-way softmax within the 300 steps.
    autograd::Adam<float> adam(net.parameters().all(), {.lr = 1e-2f});
    const double first = train_step(net, pair, loss, adam);
    double last = first;
    for (int step = 1; step < 300; ++step) last = train_step(net, pair, loss, adam);
    EXPECT_LT(last, first / 8) << "symmetric " << symmetric << ", cube units " << cube_units << ": "
                               << first << " -> " << last;
  }
}

}  // namespace
}  // namespace sixpack::losses
