#include "eval/evaluation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <thread>

#include "autograd/product_threads.h"
#include "core/errors.h"
#include "core/io.h"
#include "data/categories.h"
#include "data/sequence_reader.h"
#include "data/sequences.h"
#include "eval/eval_config.h"
#include "eval/icp_baseline.h"
#include "eval/model_loader.h"
#include "eval/pose_file.h"
#include "eval/scoring.h"
#include "eval/tracker.h"

namespace sixpack::eval {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

MetricAccumulator MethodResult::overall() const {
  MetricAccumulator all;
  for (const auto& [category, acc] : by_category) all.merge(acc);
  return all;
}

namespace {

// One method as the evaluation drives it, whatever its kind.
class MethodTracker {
 public:
  virtual ~MethodTracker() = default;
  virtual TrackResult init(const data::SequenceFrame& frame, const core::Pose& pose,
                           const Eigen::Vector3d& extents) = 0;
  virtual TrackResult track(const data::SequenceFrame& frame) = 0;
};

class SixPackMethod : public MethodTracker {
 public:
  SixPackMethod(const LoadedModel& model, const core::Intrinsics& k, const TrackerOptions& options,
                uint64_t seed)
      : tracker_(*model.net, model.settings, k, options, seed) {}
  TrackResult init(const data::SequenceFrame& f, const core::Pose& pose,
                   const Eigen::Vector3d& extents) override {
    return tracker_.init(f.rgb, f.depth, pose, extents);
  }
  TrackResult track(const data::SequenceFrame& f) override {
    return tracker_.track(f.rgb, f.depth);
  }

 private:
  KeypointTracker tracker_;
};

// The points of the search cube around a prior, in camera metres, as ICP registers them; with
// an `object_id` (> 0), only those of that instance's GT mask.
class CubeCloud {
 public:
  CubeCloud(int points, int min_points, const core::Intrinsics& k, uint64_t seed, int object_id)
      : intrinsics_(k), rng_(seed), object_id_(object_id) {
    crop_.num_points = points;
    crop_.min_points = min_points;
    crop_.anchor_grid = 1;
    crop_.crop_size = 4;
  }
  std::vector<Eigen::Vector3d> operator()(const data::SequenceFrame& f, const core::Pose& prior,
                                          const Eigen::Vector3d& extents) {
    const cv::Mat depth = object_id_ > 0 ? instance_depth(f.depth, f.mask, object_id_) : f.depth;
    const auto frame = data::prepare_frame(f.rgb, depth, intrinsics_, prior, extents, crop_, rng_);
    return frame ? frame->camera_points() : std::vector<Eigen::Vector3d>();
  }

 private:
  core::Intrinsics intrinsics_;
  std::mt19937_64 rng_;
  data::FrameSettings crop_;
  int object_id_;
};

// Open3D ICP on the points of the search cube around the previous pose.
class IcpMethod : public MethodTracker {
 public:
  IcpMethod(const IcpConfig& icp, int points, const core::Intrinsics& k, uint64_t seed,
            int object_id)
      : icp_(icp), cloud_(points, icp.min_points, k, seed, object_id) {}
  TrackResult init(const data::SequenceFrame& f, const core::Pose& pose,
                   const Eigen::Vector3d& extents) override {
    extents_ = extents;
    const auto points = cloud_(f, pose, extents_);
    icp_.init(points, pose);
    return {pose, points.empty(), {}};
  }
  TrackResult track(const data::SequenceFrame& f) override {
    const auto points = cloud_(f, icp_.pose(), extents_);
    if (points.empty()) return {icp_.pose(), true, {}};
    return {icp_.track(points), false, {}};
  }

 private:
  IcpTracker icp_;
  CubeCloud cloud_;
  Eigen::Vector3d extents_ = Eigen::Vector3d::Ones();
};

// "ours + ICP": each frame's learned motion, from the last output pose to the keypoints' pose,
// starts the same point-to-plane ICP between the last and the current search cube's points;
// the motion ICP refines it to gives the output. The keypoint tracker runs as in "ours" and
// never sees the refined poses, so the column shows what ICP adds to the keypoints' start.
class OursIcpMethod : public MethodTracker {
 public:
  OursIcpMethod(const LoadedModel& model, const core::Intrinsics& k, const TrackerOptions& options,
                uint64_t seed, const IcpConfig& icp, int points)
      : ours_(model, k, options, seed), icp_(icp), cloud_(points, icp.min_points, k, seed, 0) {}
  TrackResult init(const data::SequenceFrame& f, const core::Pose& pose,
                   const Eigen::Vector3d& extents) override {
    extents_ = extents;
    TrackResult result = ours_.init(f, pose, extents);
    output_ = result.pose;
    previous_ = cloud_(f, output_, extents_);
    return result;
  }
  TrackResult track(const data::SequenceFrame& f) override {
    TrackResult result = ours_.track(f);
    std::vector<Eigen::Vector3d> current = cloud_(f, result.pose, extents_);
    const core::Pose start = result.pose * output_.inverse();
    std::vector<Eigen::Vector3d> moved;
    moved.reserve(previous_.size());
    for (const auto& p : previous_) moved.push_back(start.apply(p));
    const auto refined = result.lost ? std::nullopt : estimate_motion(moved, current, icp_);
    output_ = refined ? *refined * result.pose : result.pose;
    previous_ = std::move(current);
    result.pose = output_;
    return result;
  }

 private:
  SixPackMethod ours_;
  IcpConfig icp_;
  CubeCloud cloud_;
  Eigen::Vector3d extents_ = Eigen::Vector3d::Ones();
  core::Pose output_;
  std::vector<Eigen::Vector3d> previous_;
};

enum class Group { kMain, kInitSeed, kDropped };

struct RunSpec {
  std::string method;
  Group group = Group::kMain;
  const std::map<std::string, LoadedModel>* models = nullptr;  // null: ICP
  TrackerOptions options;
  uint64_t noise_seed = 0;
  double drop = 0;
  bool draw = false;
  bool object_points = false;  // ICP: the object's GT mask only
  bool icp_refined = false;    // ours: each pose refined by ICP ("ours + ICP")
};

struct Track {
  const RunSpec* spec = nullptr;
  size_t run = 0;
  int instance = 0;  // index into the reader's instances
  std::string category;
  std::unique_ptr<MethodTracker> tracker;
  std::vector<bool> kept;
  bool started = false;
  TrackPoses poses;  // of the kept frames
  double seconds = 0;
};

uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  x ^= x >> 31;
  return x * 0xBF58476D1CE4E5B9ull;
}

core::Pose noisy_pose(const core::Pose& gt, double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  core::Pose p = gt;
  for (int i = 0; i < 3; ++i) p.t(i) += u(rng);
  return p;
}

std::vector<bool> kept_frames(int n, double drop, uint64_t seed) {
  std::vector<bool> kept(static_cast<size_t>(n), true);
  std::vector<int> order(static_cast<size_t>(std::max(n - 1, 0)));
  for (int i = 1; i < n; ++i) order[static_cast<size_t>(i - 1)] = i;
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  const auto removed = static_cast<size_t>(std::lround(drop * n));
  for (size_t i = 0; i < std::min(removed, order.size()); ++i)
    kept[static_cast<size_t>(order[i])] = false;
  return kept;
}

void draw_box(cv::Mat& image, const core::Pose& pose, const Eigen::Vector3d& extents,
              const core::Intrinsics& k, const cv::Scalar& colour) {
  std::vector<cv::Point> corners;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d local(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
    const Eigen::Vector3d x = pose.apply(local.cwiseProduct(extents));
    if (x.z() <= 1e-3) return;
    const Eigen::Vector2d uv = k.project(x);
    corners.emplace_back(static_cast<int>(std::lround(uv.x())),
                         static_cast<int>(std::lround(uv.y())));
  }
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (!(a & bit)) cv::line(image, corners[a], corners[a | bit], colour, 1, cv::LINE_AA);
    }
  }
}

std::string draw_sample(const data::SequenceFrame& frame, const Track& track,
                        const TrackResult& result, const data::InstanceAnnotation& gt,
                        const core::Intrinsics& k, const std::string& out_dir, int scene) {
  cv::Mat image = frame.rgb.clone();  // RGB
  draw_box(image, gt.pose, gt.extents, k, cv::Scalar(0, 200, 0));
  if (!result.lost) draw_box(image, result.pose, gt.extents, k, cv::Scalar(230, 30, 30));
  for (int i = 0; i < result.keypoints.rows(); ++i) {
    const Eigen::Vector3d p = result.keypoints.row(i).transpose();
    if (p.z() <= 1e-3) continue;
    const Eigen::Vector2d uv = k.project(p);
    cv::circle(image, cv::Point(static_cast<int>(uv.x()), static_cast<int>(uv.y())), 3,
               cv::Scalar(255, 220, 0), cv::FILLED, cv::LINE_AA);
  }
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> png;
  cv::imencode(".png", bgr, png);
  std::string name =
      fmt::format("frames/{}_scene{}_frame{:04d}.png", track.category, scene, frame.index);
  core::write_bytes_atomic(out_dir + "/" + name, png);
  return name;
}

void write_poses(const std::string& out_dir, const std::string& method, size_t scene,
                 const data::InstanceInfo& instance, const TrackPoses& poses) {
  const std::string name = pose_file_name(static_cast<int>(scene) + 1, instance.instance_id);
  core::write_text_atomic(out_dir + "/poses/" + method_folder(method) + "/" + name,
                          format_poses(poses));
}

std::map<std::string, LoadedModel> load_models(const core::Config& c, const std::string& prefix,
                                               std::vector<std::string>& notes) {
  std::map<std::string, LoadedModel> models;
  for (const auto& category : data::categories()) {
    const std::string path = c.get_string(prefix + category.name);
    if (path.empty()) continue;
    LoadedModel model = load_model(path);
    core::check(model.category == category.name, "{}{}: {} was trained on '{}', not '{}'", prefix,
                category.name, path, model.category, category.name);
    models.emplace(category.name, std::move(model));
  }
  return models;
}

std::vector<RunSpec> run_specs(const core::Config& c,
                               const std::map<std::string, LoadedModel>& ours,
                               const std::map<std::string, LoadedModel>& no_anchor) {
  const TrackerOptions base = tracker_options(c);
  const auto seed = static_cast<uint64_t>(c.get_int("seed"));
  std::vector<RunSpec> specs;
  if (c.get_bool("methods.icp")) specs.push_back({"ICP", Group::kMain, nullptr, base, seed});
  if (c.get_bool("methods.icp_object_points")) {
    specs.push_back({kIcpObjectPoints, Group::kMain, nullptr, base, seed, 0.0, false, true});
  }
  if (c.get_bool("methods.no_anchor") && !no_anchor.empty()) {
    specs.push_back({"no-anchor", Group::kMain, &no_anchor, base, seed});
  }
  TrackerOptions no_temporal = base;
  no_temporal.temporal = false;
  if (c.get_bool("methods.ours_no_temporal")) {
    specs.push_back({"ours w/o temporal", Group::kMain, &ours, no_temporal, seed});
  }
  if (c.get_bool("methods.ours_centre_anchor")) {
    TrackerOptions centre = base;
    centre.centre_anchor = true;
    specs.push_back({"ours, centre anchor", Group::kMain, &ours, centre, seed});
  }
  if (c.get_bool("methods.ours_icp")) {
    specs.push_back({kOursIcp, Group::kMain, &ours, base, seed, 0.0, false, false, true});
  }
  if (c.get_bool("methods.ours")) {
    specs.push_back({"ours", Group::kMain, &ours, base, seed, 0.0, true});
    for (int64_t k = 1; k <= c.get_int("robustness.seeds"); ++k) {
      specs.push_back({fmt::format("ours, init seed {}", k), Group::kInitSeed, &ours, base,
                       mix(seed, static_cast<uint64_t>(k))});
    }
    const double drop = c.get_double("robustness.drop_fraction");
    if (drop > 0) {
      specs.push_back({"ours, dropped frames", Group::kDropped, &ours, base, seed, drop});
    }
  }
  return specs;
}

// fn(0..n-1) on `threads` threads taking indices in turn.
void parallel_for(size_t n, unsigned threads, const std::function<void(size_t)>& fn) {
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < n; i = next++) fn(i);
  };
  std::vector<std::jthread> pool;
  for (unsigned k = 1; k < std::min<size_t>(threads, n); ++k) pool.emplace_back(work);
  work();
}

std::vector<std::string> ensure_sequences(const core::Config& c, const ProgressFn& progress) {
  const std::string root = c.get_string("sequences.root");
  const bool present = fs::is_directory(root) && [&] {
    for (const auto& e : fs::directory_iterator(root)) {
      if (fs::exists(e.path() / "intrinsics.txt")) return true;
    }
    return false;
  }();
  if (!present) {
    core::check(c.get_bool("sequences.generate"),
                "{}: no test sequences here and sequences.generate is false", root);
    data::make_sequences(sequence_settings(c), root, progress);
  }
  return data::list_sequences(root);
}

// The time inside init and track (as in the main runs) of the first `frames` frames of instance
// `i`, tracked alone from its GT pose.
MethodResult time_track(const data::SequenceReader& reader, size_t i, const LoadedModel& model,
                        const TrackerOptions& options, uint64_t seed, int frames) {
  SixPackMethod method(model, reader.intrinsics(), options, seed);
  MethodResult m;
  for (int f = 0; f < frames; ++f) {
    const data::SequenceFrame frame = reader.frame(f);
    const auto& gt = frame.instances[i];
    const auto start = Clock::now();
    if (f == 0) {
      method.init(frame, gt.pose, gt.extents);
    } else {
      method.track(frame);
    }
    m.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    ++m.frames;
  }
  return m;
}

// Times "ours" alone: the first `frames` frames of each category's first instance in `reader`,
// one track at a time, the products split over `threads` threads. One MethodResult per category
// (name: the category), the median of `repeats` runs, since the host's other load varies from
// second to second. The repeats go round the categories (all of them once, then again), so a
// slow minute of the host falls on one run of several categories, not on every run of one.
std::vector<MethodResult> time_alone(const data::SequenceReader& reader,
                                     const std::map<std::string, LoadedModel>& ours,
                                     const core::Config& c, int frames, int threads, int repeats) {
  const autograd::ProductThreadsScope scope(threads);
  struct Timed {
    std::string category;
    size_t instance;
    TrackerOptions options;
    std::vector<MethodResult> runs;
  };
  std::vector<Timed> timed;
  for (size_t i = 0; i < reader.instances().size(); ++i) {
    const auto& category = data::category_by_id(reader.instances()[i].category_id);
    const auto seen = [&](const Timed& t) { return t.category == category.name; };
    if (!ours.count(category.name) || std::any_of(timed.begin(), timed.end(), seen)) continue;
    timed.push_back({category.name, i, with_category(tracker_options(c), c, category), {}});
  }
  const int n = std::min(frames, reader.size());
  for (int r = 0; r < repeats; ++r) {
    for (Timed& t : timed) {
      t.runs.push_back(time_track(reader, t.instance, ours.at(t.category), t.options,
                                  static_cast<uint64_t>(c.get_int("seed")), n));
    }
  }
  std::vector<MethodResult> medians;
  for (Timed& t : timed) {
    const auto median = t.runs.begin() + repeats / 2;
    std::nth_element(
        t.runs.begin(), median, t.runs.end(),
        [](const MethodResult& a, const MethodResult& b) { return a.seconds < b.seconds; });
    medians.push_back(std::move(*median));
    medians.back().name = t.category;
  }
  return medians;
}

}  // namespace

MethodResult EvalResults::solo() const {
  MethodResult total;
  for (const MethodResult& m : solo_categories) {
    total.frames += m.frames;
    total.seconds += m.seconds;
  }
  return total;
}

EvalResults evaluate(const core::Config& c, const std::string& out_dir,
                     const ProgressFn& progress) {
  EvalResults results;
  const auto ours = load_models(c, "models.", results.notes);
  const auto no_anchor = load_models(c, "no_anchor.", results.notes);
  core::check(!ours.empty(), "eval: no models.<category> given: nothing to evaluate");
  for (const auto& category : data::categories()) {
    if (ours.count(category.name)) results.categories.push_back(category.name);
    if (ours.count(category.name) && c.get_bool("methods.no_anchor") &&
        !no_anchor.count(category.name)) {
      results.notes.push_back(fmt::format("no-anchor: no model for {} (no_anchor.{} empty)",
                                          category.name, category.name));
    }
  }
  const std::vector<RunSpec> specs = run_specs(c, ours, no_anchor);
  if (c.get_bool("methods.ours")) {
    results.tracker = describe(tracker_options(c)) + describe_categories(c);
  }
  std::vector<MethodResult> methods(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) methods[i].name = specs[i].method;

  const auto scenes = ensure_sequences(c, progress);
  const auto max_frames = static_cast<int>(c.get_int("sequences.max_frames"));
  IcpConfig icp;
  icp.max_correspondence = c.get_double("icp.max_correspondence");
  icp.max_iterations = static_cast<int>(c.get_int("icp.max_iterations"));
  icp.voxel = c.get_double("icp.voxel");
  const auto icp_points = static_cast<int>(c.get_int("icp.points"));
  IcpConfig refine_icp = icp;
  refine_icp.max_iterations = static_cast<int>(c.get_int("methods.ours_icp_iterations"));
  const auto samples_per_category = static_cast<int>(c.get_int("report.sample_frames"));
  const double noise = c.get_double("init.noise");
  const auto configured_threads = static_cast<unsigned>(c.get_int("threads"));
  const unsigned threads = configured_threads > 0
                               ? configured_threads
                               : std::max(1u, std::thread::hardware_concurrency());

  std::vector<data::SequenceReader> readers;
  int64_t total_frames = 0;
  for (const auto& dir : scenes) {
    readers.emplace_back(dir);
    total_frames +=
        max_frames > 0 ? std::min(max_frames, readers.back().size()) : readers.back().size();
  }
  int64_t done_frames = 0;
  for (size_t s = 0; s < readers.size(); ++s) {
    const auto& reader = readers[s];
    const int n = max_frames > 0 ? std::min(max_frames, reader.size()) : reader.size();
    std::vector<Track> tracks;
    for (size_t r = 0; r < specs.size(); ++r) {
      for (size_t i = 0; i < reader.instances().size(); ++i) {
        const auto& info = reader.instances()[i];
        const auto& category = data::category_by_id(info.category_id);
        if (!ours.count(category.name)) continue;
        const RunSpec& spec = specs[r];
        const uint64_t track_seed =
            mix(mix(spec.noise_seed, s), static_cast<uint64_t>(info.instance_id));
        Track t;
        t.spec = &spec;
        t.run = r;
        t.instance = static_cast<int>(i);
        t.category = category.name;
        if (spec.models == nullptr) {
          t.tracker = std::make_unique<IcpMethod>(icp, icp_points, reader.intrinsics(), track_seed,
                                                  spec.object_points ? info.instance_id : 0);
        } else if (spec.icp_refined && spec.models->count(category.name)) {
          t.tracker = std::make_unique<OursIcpMethod>(
              spec.models->at(category.name), reader.intrinsics(),
              with_category(spec.options, c, category), track_seed, refine_icp, icp_points);
        } else if (spec.models->count(category.name)) {
          t.tracker =
              std::make_unique<SixPackMethod>(spec.models->at(category.name), reader.intrinsics(),
                                              with_category(spec.options, c, category), track_seed);
        } else {
          continue;
        }
        t.kept = spec.drop > 0 ? kept_frames(n, spec.drop, track_seed) : std::vector<bool>(n, true);
        tracks.push_back(std::move(t));
      }
    }
    std::map<std::string, int> drawn;
    std::vector<TrackResult> step(tracks.size());
    std::vector<int64_t> start_pixels;  // every track starts at frame 0
    for (int f = 0; f < n; ++f) {
      const data::SequenceFrame frame = reader.frame(f);
      if (f == 0) start_pixels = visible_pixels(frame, reader.instances());
      // Tracks are independent, so they run on `threads` threads; each result depends on its
      // own track alone, whatever the schedule.
      parallel_for(tracks.size(), threads, [&](size_t i) {
        Track& t = tracks[i];
        if (!t.kept[static_cast<size_t>(f)]) return;
        const auto& gt = frame.instances[static_cast<size_t>(t.instance)];
        const auto start = Clock::now();
        step[i] = t.started
                      ? t.tracker->track(frame)
                      : t.tracker->init(frame,
                                        noisy_pose(gt.pose, noise,
                                                   mix(t.spec->noise_seed, s * 1000 + t.instance)),
                                        gt.extents);
        t.seconds += std::chrono::duration<double>(Clock::now() - start).count();
        t.started = true;
      });
      for (size_t i = 0; i < tracks.size(); ++i) {
        Track& t = tracks[i];
        if (!t.kept[static_cast<size_t>(f)]) continue;
        const auto& gt = frame.instances[static_cast<size_t>(t.instance)];
        const TrackResult& r = step[i];
        t.poses.push_back({f, r.lost ? std::nullopt : std::optional(r.pose)});
        const int every = samples_per_category > 0 ? std::max(1, n / samples_per_category) : 0;
        if (t.spec->draw && every > 0 && s == 0 && f % every == every / 2 &&
            drawn[t.category] < samples_per_category) {
          ++drawn[t.category];
          results.samples.push_back({t.category, draw_sample(frame, t, r, gt, reader.intrinsics(),
                                                             out_dir, static_cast<int>(s) + 1)});
        }
      }
      if (progress) progress(++done_frames, total_frames);
    }
    for (auto& t : tracks) {
      MethodResult& m = methods[t.run];
      const auto instance = static_cast<size_t>(t.instance);
      add_track(m, reader, static_cast<int>(s) + 1, instance, t.poses, start_pixels[instance]);
      m.seconds += t.seconds;
      // A pose file lists every frame; the dropped-frames run never saw some of them.
      if (t.spec->group != Group::kDropped)
        write_poses(out_dir, m.name, s, reader.instances()[instance], t.poses);
    }
  }
  for (size_t r = 0; r < specs.size(); ++r) {
    switch (specs[r].group) {
      case Group::kMain:
        results.methods.push_back(std::move(methods[r]));
        break;
      case Group::kInitSeed:
        results.init_seeds.push_back(std::move(methods[r]));
        break;
      case Group::kDropped:
        results.dropped_frames.push_back(std::move(methods[r]));
        break;
    }
  }
  const auto solo_frames = static_cast<int>(c.get_int("report.solo_frames"));
  if (c.get_bool("methods.ours") && solo_frames > 0 && !readers.empty()) {
    results.solo_threads = static_cast<int>(c.get_int("report.solo_threads"));
    results.solo_repeats = static_cast<int>(c.get_int("report.solo_repeats"));
    results.solo_categories =
        time_alone(readers[0], ours, c, solo_frames, results.solo_threads, results.solo_repeats);
  }
  results.sequences = static_cast<int>(readers.size());
  results.drop_fraction = c.get_double("robustness.drop_fraction");
  results.intervals = {static_cast<int>(c.get_int("report.resamples")),
                       c.get_double("report.confidence"), static_cast<uint64_t>(c.get_int("seed"))};
  return results;
}

}  // namespace sixpack::eval
