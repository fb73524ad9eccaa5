// End-to-end tracking speed per object and frame (frame preparation + network + Kabsch) at the
// default sizes on a rendered 640x480 frame, for 6-PACK and the ICP baseline. Weights are random:
// the cost does not depend on them. The target is >= 100 frames/s per object on 2 cores.
#include <benchmark/benchmark.h>

#include "autograd/product_threads.h"
#include "core/allocator.h"
#include "data/categories.h"
#include "data/frame_preparation.h"
#include "data/shape_generator.h"
#include "eval/icp_baseline.h"
#include "eval/tracker.h"
#include "render/renderer.h"

namespace sixpack::eval {
namespace {

struct Scene {
  core::Mesh mesh = data::generate_instance(data::category_by_name("mug"), 7);
  core::Pose pose = core::Pose::from_euler({0.4, 0.3, 0.1}, {0.02, -0.01, 0.7});
  render::RenderedFrame frame;
  Eigen::Vector3d extents = mesh.bounds().sizes().cast<double>();

  Scene() {
    render::Renderer renderer(core::Intrinsics{});
    render::Scene scene;
    scene.objects.push_back({&mesh, pose, 1});
    scene.lights.push_back({});
    frame = renderer.render(scene);
  }
};

const Scene& scene() {
  static const Scene kScene;
  return kScene;
}

// threads: those the network's products are split over (autograd::set_product_threads).
void time_tracking(benchmark::State& state, const models::NetConfig& config, int64_t threads) {
  data::FrameSettings frame_settings;
  frame_settings.crop_size = config.crop_size;
  core::tune_allocator();
  autograd::set_product_threads(static_cast<int>(threads));
  const Scene& s = scene();
  const models::SixPackNet<float> net(config, 1);
  // Random keypoints would walk the cube off the object and later frames would skip the network
  // as lost, so each timed frame follows an untimed start at the true pose (one refinement
  // round: the pose stays there), and a lost frame is an error.
  TrackerOptions options;
  options.init_rounds = 1;
  KeypointTracker tracker(net, frame_settings, core::Intrinsics{}, options, 1);
  for (auto _ : state) {
    state.PauseTiming();
    tracker.init(s.frame.rgb, s.frame.depth, s.pose, s.extents);
    state.ResumeTiming();
    if (tracker.track(s.frame.rgb, s.frame.depth).lost) {
      state.SkipWithError("the object was lost: the frame did not run the network");
      break;
    }
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Arg: threads.
void BM_SixPackTrack(benchmark::State& state) {
  time_tracking(state, models::NetConfig{}, state.range(0));
}
BENCHMARK(BM_SixPackTrack)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A model cut by `sixpack cut-colour`: no RGB encoder.
void BM_SixPackTrackWithoutColour(benchmark::State& state) {
  models::NetConfig config;
  config.colour = false;
  time_tracking(state, config, state.range(0));
}
BENCHMARK(BM_SixPackTrackWithoutColour)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Smaller RGB crops (args: crop side, threads): 48 pixels (models/pretrained/*_crop48) and 40,
// the crop of the camera and bowl the benchmark tracks with (models/pretrained/*_motion180).
void BM_SixPackTrackCrop(benchmark::State& state) {
  models::NetConfig config;
  config.crop_size = static_cast<int>(state.range(0));
  time_tracking(state, config, state.range(1));
}
BENCHMARK(BM_SixPackTrackCrop)
    ->ArgsProduct({{48, 40}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PrepareFrame(benchmark::State& state) {
  const Scene& s = scene();
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(data::prepare_frame(s.frame.rgb, s.frame.depth, core::Intrinsics{},
                                                 s.pose, s.extents, data::FrameSettings{}, rng));
  }
}
BENCHMARK(BM_PrepareFrame)->Unit(benchmark::kMicrosecond);

void BM_IcpTrack(benchmark::State& state) {
  const Scene& s = scene();
  std::mt19937_64 rng(1);
  data::FrameSettings crop;
  crop.num_points = 2000;
  crop.anchor_grid = 1;
  crop.crop_size = 4;
  const auto frame = data::prepare_frame(s.frame.rgb, s.frame.depth, core::Intrinsics{}, s.pose,
                                         s.extents, crop, rng);
  const std::vector<Eigen::Vector3d> cloud = frame->camera_points();
  IcpTracker icp;
  icp.init(cloud, s.pose);
  for (auto _ : state) benchmark::DoNotOptimize(icp.track(cloud));
}
BENCHMARK(BM_IcpTrack)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sixpack::eval

BENCHMARK_MAIN();
