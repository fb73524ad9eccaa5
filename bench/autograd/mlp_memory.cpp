// Peak resident memory before and after 1,000 forward+backward+Adam steps of a toy MLP. The two
// counters being equal shows that backward() releases each step's graph (nothing accumulates).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <random>

#include "autograd/ops.h"
#include "autograd/optimizers.h"

namespace sixpack::autograd {
namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

Tensor<float> uniform(Shape shape, float limit, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> dist(-limit, limit);
  Tensor<float> t(std::move(shape));
  for (int64_t k = 0; k < t.numel(); ++k) t[k] = dist(rng);
  return t;
}

// 2 -> 64 -> 1 tanh MLP on 256 points: each step's graph holds ~300 KB of intermediates, so a
// leak of the tape would show as ~300 MB over 1,000 steps.
void BM_MlpPeakMemory(benchmark::State& state) {
  std::mt19937_64 rng(7);
  const Var<float> x = constant(uniform({256, 2}, 1, rng)), y = constant(uniform({256, 1}, 1, rng));
  std::vector<Var<float>> params{
      parameter(uniform({64, 2}, 0.7f, rng)), parameter(uniform({64}, 0.7f, rng)),
      parameter(uniform({1, 64}, 0.1f, rng)), parameter(uniform({1}, 0.1f, rng))};
  Adam<float> adam(params, {.lr = 1e-3f});
  const auto train_step = [&] {
    adam.zero_grad();
    const Var<float> d =
        sub(linear(tanh(linear(x, params[0], params[1])), params[2], params[3]), y);
    const Var<float> loss = mean(mul(d, d));
    backward(loss);
    adam.step();
    return loss.value()[0];
  };
  for (int i = 0; i < 10; ++i) train_step();  // warm the allocator before the first reading
  for (auto _ : state) {
    const double before = peak_rss_mib();
    float loss = 0;
    for (int i = 0; i < 1000; ++i) loss = train_step();
    benchmark::DoNotOptimize(loss);
    state.counters["peak_rss_before_MiB"] = before;
    state.counters["peak_rss_after_MiB"] = peak_rss_mib();
    state.counters["tape_after"] = static_cast<double>(tape_size<float>());
  }
}
BENCHMARK(BM_MlpPeakMemory)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sixpack::autograd
