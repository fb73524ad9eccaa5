// Forward + backward throughput of the dense ops at the model's shapes, in GFLOP/s, against a
// plain Eigen float GEMM (2048^3) as this machine's reference in the same run.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "autograd/ops.h"

namespace sixpack::autograd {
namespace {

Tensor<float> filled(const Shape& shape) {
  Tensor<float> t(shape);
  for (int64_t i = 0; i < t.numel(); ++i)
    t[i] = static_cast<float>((i * 7919) % 1000) / 1000 - 0.5f;
  return t;
}

void set_gflops(benchmark::State& state, double flops_per_iteration) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iteration * static_cast<double>(state.iterations()) / 1e9,
                         benchmark::Counter::kIsRate);
}

// Each iteration: y = f(), then backward from y with an all-ones seed.
template <typename F>
void forward_backward(benchmark::State& state, F&& f) {
  for (auto _ : state) {
    const Var<float> y = f();
    backward(y, Tensor<float>(y.shape(), 1.0f));
    benchmark::DoNotOptimize(y.value().data());
  }
}

// linear [M, C_in] -> C_out, all inputs trainable: forward 2 M K N, backward dx and dW 4 M K N.
void BM_LinearForwardBackward(benchmark::State& state) {
  const int64_t m = state.range(0), c_in = state.range(1), c_out = state.range(2);
  const Var<float> x = parameter(filled({m, c_in})), w = parameter(filled({c_out, c_in}));
  const Var<float> b = parameter(filled({c_out}));
  forward_backward(state, [&] { return linear(x, w, b); });
  set_gflops(state, 6.0 * m * c_in * c_out);
}
BENCHMARK(BM_LinearForwardBackward)
    ->Args({500, 640, 320})
    ->Args({500, 256, 256})
    ->Unit(benchmark::kMicrosecond);

// conv2d 3x3, padding 1, on [1, C_in, H, W] -> C_out: 6 C_out (C_in 9) (H' W') for all three GEMMs.
void BM_Conv2dForwardBackward(benchmark::State& state) {
  const int64_t c_in = state.range(0), size = state.range(1), c_out = state.range(2);
  const int stride = static_cast<int>(state.range(3));
  const Var<float> x = parameter(filled({1, c_in, size, size}));
  const Var<float> w = parameter(filled({c_out, c_in, 3, 3})), b = parameter(filled({c_out}));
  const int64_t out = (size + 2 - 3) / stride + 1;
  forward_backward(state, [&] { return conv2d(x, w, b, stride, 1); });
  set_gflops(state, 6.0 * c_out * c_in * 9 * out * out);
}
BENCHMARK(BM_Conv2dForwardBackward)
    ->ArgNames({"c_in", "hw", "c_out", "stride"})
    ->Args({32, 64, 64, 2})
    ->Args({128, 16, 128, 1})
    ->Unit(benchmark::kMicrosecond);

// The reference: one single-threaded Eigen float GEMM, C = A B at 2048^3.
void BM_EigenGemmReference(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  set_gflops(state, 2.0 * n * n * n);
}
BENCHMARK(BM_EigenGemmReference)->Arg(2048)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sixpack::autograd
