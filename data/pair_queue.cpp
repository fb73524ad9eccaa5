#include "data/pair_queue.h"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/io.h"
#include "core/json.h"
#include "data/binary_io.h"
#include "data/categories.h"
#include "data/frame_preparation.h"
#include "render/renderer.h"

namespace sixpack::data {

namespace fs = std::filesystem;

// ---- queue ----

PairQueue::PairQueue(PairMakerFactory factory, int64_t first, int64_t count, int workers,
                     int capacity)
    : factory_(std::move(factory)),
      end_(count < 0 ? -1 : first + count),
      capacity_(std::max(capacity, 1)),
      next_claim_(first),
      next_out_(first) {
  core::check(workers >= 1, "PairQueue: workers must be >= 1, got {}", workers);
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

namespace {

// One worker's live renderer and generator; the generator goes first, as it holds the renderer.
struct LiveMaker {
  explicit LiveMaker(const PairConfig& config)
      : renderer(config.intrinsics), generator(config, renderer) {}
  render::Renderer renderer;
  PairGenerator generator;
};

}  // namespace

PairQueue::PairQueue(const PairConfig& config, uint64_t seed, int64_t first, int64_t count,
                     int workers, int capacity)
    : PairQueue(
          [config, seed]() -> PairMaker {
            // An OSMesa context belongs to the thread that made it: this runs on the worker.
            auto live = std::make_shared<LiveMaker>(config);
            return [live, seed](int64_t index) { return live->generator.make(seed, index); };
          },
          first, count, workers, capacity) {}

PairQueue::~PairQueue() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  space_.notify_all();
  for (auto& t : threads_) t.join();
}

void PairQueue::work() {
  try {
    const PairMaker make = factory_();
    for (;;) {
      int64_t index = 0;
      {
        std::unique_lock lock(mutex_);
        // Claim only within `capacity` of the consumer, so memory stays
        // bounded.
        space_.wait(lock, [&] { return stop_ || next_claim_ < next_out_ + capacity_; });
        if (stop_ || (end_ >= 0 && next_claim_ >= end_)) return;
        index = next_claim_++;
      }
      core::TrainingPair pair = make(index);
      {
        std::lock_guard lock(mutex_);
        done_.emplace(index, std::move(pair));
      }
      ready_.notify_all();
    }
  } catch (...) {
    {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    ready_.notify_all();
  }
}

std::optional<core::TrainingPair> PairQueue::next() {
  std::unique_lock lock(mutex_);
  if (end_ >= 0 && next_out_ >= end_) return std::nullopt;
  ready_.wait(lock, [&] { return error_ || done_.count(next_out_) > 0; });
  if (error_) std::rethrow_exception(error_);
  auto node = done_.extract(next_out_++);
  lock.unlock();
  space_.notify_all();
  return std::move(node.mapped());
}

// ---- binary pair files ----

namespace {

constexpr char kMagic[8] = {'S', 'X', 'P', 'A', 'I', 'R', '1', '\0'};

void put_frame(Writer& w, const core::PreparedFrame& f) {
  w.put(f.scale);
  w.put_pose(f.prior);
  w.put<int32_t>(f.observed_points);
  w.put_array(f.points.data(), f.points.numel());
  w.put_array(f.pixel_index.data(), f.pixel_index.size());
  w.put_array(f.anchors.data(), f.anchors.numel());
  const cv::Mat crop = denormalise_crop(f.rgb);
  core::check(normalise_crop(crop).values() == f.rgb.values(),
              "write_pair: the RGB crop is not an 8-bit image normalised by "
              "normalise_crop");
  w.put<int32_t>(crop.rows);
  w.put<int32_t>(crop.cols);
  w.put_array(crop.data, crop.total() * 3);
}

core::PreparedFrame get_frame(Reader& r) {
  core::PreparedFrame f;
  f.scale = r.get<double>();
  f.prior = r.get_pose();
  f.observed_points = r.get<int32_t>();
  std::vector<float> points = r.get_array<float>();
  core::check(points.size() % 3 == 0, "{}: point array of {} floats", r.path(), points.size());
  const auto m = static_cast<int64_t>(points.size() / 3);
  f.points = core::Tensor<float>({m, 3}, std::move(points));
  f.pixel_index = r.get_array<int64_t>(static_cast<size_t>(m));
  std::vector<float> anchors = r.get_array<float>();
  core::check(anchors.size() % 3 == 0, "{}: anchor array of {} floats", r.path(), anchors.size());
  const auto n = static_cast<int64_t>(anchors.size() / 3);
  f.anchors = core::Tensor<float>({n, 3}, std::move(anchors));
  const int rows = r.get<int32_t>(), cols = r.get<int32_t>();
  core::check(rows > 0 && cols > 0 && rows < 65536 && cols < 65536, "{}: bad crop size {}x{}",
              r.path(), rows, cols);
  std::vector<uint8_t> pixels = r.get_array<uint8_t>(size_t(rows) * cols * 3);
  f.rgb = normalise_crop(cv::Mat(rows, cols, CV_8UC3, pixels.data()));
  for (int64_t index : f.pixel_index)
    core::check(index >= 0 && index < int64_t{rows} * cols, "{}: pixel index {} outside the crop",
                r.path(), index);
  return f;
}

std::string pair_path(const std::string& dir, int64_t index) {
  return (fs::path(dir) / "pairs" / fmt::format("{:06d}.bin", index)).string();
}

}  // namespace

void write_pair(const core::TrainingPair& pair, const std::string& path) {
  Writer w;
  for (char c : kMagic) w.put(c);
  w.put<int32_t>(pair.category);
  w.put<uint8_t>(pair.symmetric);
  for (int i = 0; i < 3; ++i) w.put(pair.extents(i));
  for (const auto& pose : pair.gt_pose) w.put_pose(pose);
  w.put_array(pair.surface_samples.data(), pair.surface_samples.size());
  for (const auto& frame : pair.frames) put_frame(w, frame);
  core::write_bytes_atomic(path, w.bytes);
}

core::TrainingPair read_pair(const std::string& path) {
  Reader r(core::read_bytes(path), path);
  r.expect_magic(kMagic, "sixpack pair file");
  core::TrainingPair pair;
  pair.category = r.get<int32_t>();
  core::check(pair.category >= 0 && pair.category < static_cast<int>(categories().size()),
              "{}: bad category index {}", path, pair.category);
  pair.symmetric = r.get<uint8_t>() != 0;
  for (int i = 0; i < 3; ++i) pair.extents(i) = r.get<double>();
  for (auto& pose : pair.gt_pose) pose = r.get_pose();
  pair.surface_samples = r.get_array<Eigen::Vector3f>();
  for (auto& frame : pair.frames) frame = get_frame(r);
  r.expect_end();
  return pair;
}

// ---- dataset folders ----

void make_dataset(const PairConfig& config, uint64_t seed, int64_t count, int workers,
                  const std::string& dir, const Progress& progress) {
  core::check(count > 0, "make_dataset: count must be positive, got {}", count);
  PairQueue queue(config, seed, 0, count, workers);
  for (int64_t i = 0; i < count; ++i) {
    write_pair(*queue.next(), pair_path(dir, i));
    if (progress) progress(i + 1, count);
  }
  const nlohmann::json meta = {{"format", "sixpack-pairs-1"},
                               {"count", count},
                               {"seed", seed},
                               {"category", category_by_id(config.category_id).name}};
  core::write_text_atomic((fs::path(dir) / "dataset.json").string(), meta.dump(2) + "\n");
}

DatasetReader::DatasetReader(const std::string& dir) : dir_(dir) {
  const std::string meta_path = (fs::path(dir) / "dataset.json").string();
  nlohmann::json meta;
  try {
    meta = core::read_json(meta_path);
    core::check(meta.at("format").get<std::string>() == "sixpack-pairs-1",
                "{}: unknown format '{}'", meta_path, meta.at("format").get<std::string>());
    count_ = meta.at("count").get<int64_t>();
  } catch (const nlohmann::json::exception& e) {
    core::fail("{}: {}", meta_path, e.what());
  }
  for (int64_t i = 0; i < count_; ++i)
    core::check(fs::is_regular_file(pair_path(dir, i)), "{}: missing (dataset.json says {} pairs)",
                pair_path(dir, i), count_);
}

core::TrainingPair DatasetReader::read(int64_t index) const {
  core::check(index >= 0 && index < count_, "{}: pair {} out of range 0..{}", dir_, index,
              count_ - 1);
  return read_pair(pair_path(dir_, index));
}

}  // namespace sixpack::data
