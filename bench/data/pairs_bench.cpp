// Training-pair throughput of the worker pool, and the per-frame cost of prepare_frame (which the
// tracker pays every frame). Real time: the pairs are made on other threads.
#include <benchmark/benchmark.h>

#include <cmath>

#include "data/frame_preparation.h"
#include "data/pair_queue.h"

namespace sixpack::data {
namespace {

// Args: workers, image width (the training configs render 320x240; REAL275 is 640x480). Compare
// with the trainer's consumption, ~21 pairs/s on one core (training log, `pairs_per_s`).
void BM_PairsPerSecond(benchmark::State& state) {
  PairConfig config;
  config.category_id = 6;  // mug
  const int width = static_cast<int>(state.range(1));
  config.intrinsics = core::scaled_intrinsics(config.intrinsics, width, width * 3 / 4);
  PairQueue queue(config, /*seed=*/1, 0, /*count=*/-1, static_cast<int>(state.range(0)));
  for (int i = 0; i < 4; ++i) queue.next();  // warm-up: GL contexts, instance meshes
  for (auto _ : state) benchmark::DoNotOptimize(queue.next());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PairsPerSecond)
    ->ArgsProduct({{1, 2}, {320, 640}})
    ->ArgNames({"workers", "width"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(10);

// A 640x480 frame with a 10 cm sphere at 0.7 m in front of a wall, prepared around its centre.
void BM_PrepareFrame(benchmark::State& state) {
  const core::Intrinsics k;
  const Eigen::Vector3d centre(0.02, -0.01, 0.7);
  const double radius = 0.05;
  cv::Mat depth(k.height, k.width, CV_32FC1, cv::Scalar(2.0f));
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = k.back_project(u, v, 1.0);
      const double a = ray.squaredNorm(), b = ray.dot(centre);
      const double disc = b * b - a * (centre.squaredNorm() - radius * radius);
      if (disc >= 0) depth.at<float>(v, u) = static_cast<float>((b - std::sqrt(disc)) / a);
    }
  cv::Mat rgb(k.height, k.width, CV_8UC3, cv::Scalar(90, 120, 200));
  const core::Pose prior = core::Pose::from_euler({0.2, 0.1, -0.3}, centre);
  std::mt19937_64 rng(1);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        prepare_frame(rgb, depth, k, prior, Eigen::Vector3d::Constant(2 * radius), {}, rng));
}
BENCHMARK(BM_PrepareFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sixpack::data

BENCHMARK_MAIN();
