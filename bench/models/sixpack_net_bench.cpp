// The 6-PACK network at the default sizes (M = 500, S = 64, G = 5, K = 8), in float: one tracking
// forward, one training pair (two forwards, all losses, backward, Adam step), and its parts.
#include <benchmark/benchmark.h>

#include "autograd/ops.h"
#include "autograd/optimizers.h"
#include "autograd/product_threads.h"
#include "core/allocator.h"
#include "losses/pair_loss.h"
#include "models/point_fusion.h"
#include "models/rgb_encoder.h"
#include "models/sixpack_net.h"
#include "tests/losses/pair_testing.h"

namespace sixpack::models {
namespace {

const core::TrainingPair& default_pair() {
  static const core::TrainingPair kPair =
      testing::make_synthetic_pair({.points = 500, .grid = 5, .crop = 64});
  return kPair;
}

NetConfig config(bool recentred) {
  NetConfig c;
  c.recentred_pooling = recentred;
  return c;
}

ParameterLookup<float> lookup(const SixPackNet<float>& net) {
  return [&net](const std::string& name) { return net.parameters().get(name); };
}

void BM_TrackingForward(benchmark::State& state) {
  const SixPackNet<float> net(config(false), 1);
  autograd::NoGradGuard guard;
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(default_pair().frames[1]));
}
BENCHMARK(BM_TrackingForward)->Unit(benchmark::kMillisecond);

void BM_TrainingPair(benchmark::State& state) {
  SixPackNet<float> net(config(state.range(0) != 0), 1);
  autograd::Adam<float> adam(net.parameters().all(), {.lr = 1e-4f});
  const core::TrainingPair& pair = default_pair();
  for (auto _ : state) {
    std::array<losses::FramePrediction<float>, 2> p;
    for (int f = 0; f < 2; ++f) {
      const auto out = net.forward(pair.frames[f]);
      p[f] = {out.confidence, out.keypoints};
    }
    const auto terms = losses::pair_losses(p, pair);
    adam.zero_grad();
    autograd::backward(terms.total);
    adam.step();
  }
}
BENCHMARK(BM_TrainingPair)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainingPair)
    ->Name("BM_TrainingPairRecentred")
    ->Arg(1)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);

// Parts of the forward (range 0 = 0) and of forward + backward (range 0 = 1), with the products
// on range 1 threads (autograd::set_product_threads).
template <typename F>
void run_part(benchmark::State& state, F&& part) {
  const autograd::ProductThreadsScope threads(static_cast<int>(state.range(1)));
  for (auto _ : state) {
    const Var<float> out = part();
    if (state.range(0) != 0) {
      autograd::backward(autograd::sum(out));
    } else {
      autograd::clear_tape<float>();
    }
  }
}

void BM_RgbEncoder(benchmark::State& state) {
  const SixPackNet<float> net(config(false), 1);
  const core::PreparedFrame& frame = default_pair().frames[1];
  const core::Tensor<float>& rgb = frame.rgb;
  run_part(state,
           [&] { return rgb_point_features(lookup(net), net.config(), rgb, frame.pixel_index); });
}
BENCHMARK(BM_RgbEncoder)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PointFusion(benchmark::State& state) {
  const SixPackNet<float> net(config(false), 1);
  const core::PreparedFrame& frame = default_pair().frames[1];
  const Var<float> points = autograd::constant(frame.points);
  const Var<float> colour = autograd::parameter(core::Tensor<float>({500, 32}, 0.1f));
  run_part(state, [&] { return point_fusion(lookup(net), net.config(), points, colour); });
}
BENCHMARK(BM_PointFusion)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace sixpack::models

// The CLI tunes the allocator at start-up; so does this benchmark, to time what users get.
int main(int argc, char** argv) {
  sixpack::core::tune_allocator();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
