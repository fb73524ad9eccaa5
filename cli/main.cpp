// sixpack: the command-line entry point. Subcommands parse arguments, load and validate configs
// (a config error exits 2 before any work), and call the libraries.
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "autograd/product_threads.h"
#include "core/allocator.h"
#include "core/camera.h"
#include "core/errors.h"
#include "core/finite.h"
#include "core/io.h"
#include "core/limits.h"
#include "core/progress.h"
#include "core/run_dir.h"
#include "data/categories.h"
#include "data/frame_bank.h"
#include "data/mesh_io.h"
#include "data/pair_queue.h"
#include "data/sequence_reader.h"
#include "data/sequences.h"
#include "eval/compare.h"
#include "eval/cube_sensitivity.h"
#include "eval/eval_config.h"
#include "eval/evaluation.h"
#include "eval/model_loader.h"
#include "eval/pose_file.h"
#include "eval/report.h"
#include "eval/scoring.h"
#include "eval/tracker.h"
#include "render/frame_io.h"
#include "render/renderer.h"
#include "render/sensor_presets.h"
#include "train/colour_cut.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace {

using namespace sixpack;
namespace fs = std::filesystem;

// A config that failed validation: reported with exit code 2.
struct ConfigError {
  std::string message;
};

core::Config load_config(const core::ConfigSchema& schema, const std::string& path,
                         const std::vector<std::string>& overrides) {
  try {
    return path.empty() ? core::Config::defaults(schema, overrides)
                        : core::Config::load(schema, path, overrides);
  } catch (const core::Error& e) {
    throw ConfigError{e.what()};
  }
}

// A number option in [lo, hi]; CLI::Range lets NaN through, as no comparison with it is true.
CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        if (CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= lo && v <= hi) return {};
        return fmt::format("expected a number in [{}, {}], got {}", lo, hi, text);
      },
      fmt::format("FLOAT in [{} - {}]", lo, hi));
}

// CLI11 gives the first positional to CONFIG, so in `train --resume R key=value` the override
// would be read as a config file: a first positional with '=' that names no file is an override.
void take_override(std::string& config_path, std::vector<std::string>& overrides,
                   bool config_required) {
  if (config_path.find('=') == std::string::npos || fs::exists(config_path)) return;
  if (config_required)
    throw ConfigError{
        fmt::format("expected a config file first, got the override '{}'", config_path)};
  overrides.insert(overrides.begin(), config_path);
  config_path.clear();
}

// Progress as the callbacks of data/ and eval/ report it.
struct ProgressBar {
  core::Progress progress;
  explicit ProgressBar(const std::string& label) : progress(label) {}
  void operator()(int64_t done, int64_t total) { progress.update(done, total); }
};

// threads: product threads, 0 = 2 for pairs from a folder or a frame bank, 1 for live pairs
// (whose render worker needs the other core).
int run_train(const std::string& path, const std::vector<std::string>& overrides,
              const std::string& resume, bool print_config, bool quiet, int threads) {
  if (!resume.empty()) train::check_resumable(resume);
  const std::string config_path = resume.empty() || !path.empty() ? path : resume + "/config.yaml";
  const core::Config config = load_config(train::train_schema(), config_path, overrides);
  if (print_config) {
    fmt::print("{}", config.to_yaml(core::Config::Comments::kDocs));
    return 0;
  }
  const bool live_pairs =
      config.get_string("data.dataset").empty() && config.get_string("data.bank").empty();
  autograd::set_product_threads(threads > 0 ? threads : (live_pairs ? 1 : 2));
  train::TrainOptions options;
  options.resume_dir = resume;
  options.quiet = quiet;
  const train::TrainResult r = train::train(config, options);
  fmt::print(
      "trained {} steps in {:.1f} s ({:.1f} pairs/s, data wait {:.0f} %); loss {:.4f} -> {:.4f}; "
      "best validation {:.4f}\nrun: {}\n",
      r.steps, r.seconds, r.pairs_per_second, 100 * r.data_wait_fraction, r.first_loss, r.last_loss,
      r.best_validation, r.run_dir);
  return 0;
}

// The report goes to run.root/run.name, locked for the evaluation, and is written beside it first:
// an evaluation that fails leaves an earlier report there as it was.
int run_eval(const std::string& path, const std::vector<std::string>& overrides) {
  const core::Config config = load_config(eval::eval_schema(), path, overrides);
  const std::string out =
      core::run_directory(config.get_string("run.root"), config.get_string("run.name"), "run.name");
  core::RunFolder folder(out);
  core::remove_stale_temps(out);
  core::StagedOutput staged(out);
  ProgressBar bar("eval");
  const eval::EvalResults results = eval::evaluate(config, staged.path(), std::ref(bar));
  eval::write_report(
      results, staged.path(),
      fmt::format("Config: `{}` (hash {}).", path.empty() ? "defaults" : path, config.hash()));
  config.save(staged.path() + "/config.yaml");
  staged.commit();
  folder.keep();
  fmt::print("report: {}/report.md\nposes: {}/poses/\n", out, out);
  return 0;
}

// The report of the pose files, to `out` or, without one, report.md to stdout. Everything is read
// and scored before the first file is written, so a bad pose file leaves no folder behind.
int run_score(const eval::ScoreRequest& request, const std::string& out) {
  const eval::EvalResults results = eval::score_pose_files(request);
  std::vector<std::string> scored;
  for (size_t i = 0; i < results.methods.size(); ++i)
    scored.push_back(
        fmt::format("\"{}\" from `{}`", results.methods[i].name, request.pose_dirs[i]));
  const std::string context = fmt::format("Pose files scored by `sixpack score` on `{}`: {}.",
                                          request.sequences, fmt::join(scored, ", "));
  if (out.empty()) {
    fmt::print("{}", eval::format_report(results, context).markdown);
    return 0;
  }
  eval::write_report(results, out, context);
  fmt::print("report: {}/report.md\n", out);
  return 0;
}

int run_data_make(const std::string& path, const std::vector<std::string>& overrides,
                  const std::string& out, int64_t pairs) {
  const core::Config config = load_config(train::train_schema(), path, overrides);
  ProgressBar bar("pairs");
  data::make_dataset(
      train::pair_config(config, "train"), static_cast<uint64_t>(config.get_int("seed")), pairs,
      std::max<int>(1, static_cast<int>(config.get_int("data.workers"))), out, std::ref(bar));
  fmt::print("dataset: {} ({} pairs)\n", out, pairs);
  return 0;
}

int run_data_bank(const std::string& path, const std::vector<std::string>& overrides,
                  const std::string& out) {
  const core::Config config = load_config(train::train_schema(), path, overrides);
  const data::BankSettings settings = train::bank_settings(config);
  ProgressBar bar("views");
  const auto start = std::chrono::steady_clock::now();
  data::make_bank(settings, out, std::max<int>(1, static_cast<int>(config.get_int("data.workers"))),
                  std::ref(bar));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const data::FrameBank bank(out);
  fmt::print("bank: {} ({} instances x {} views of {}, {}x{}, hash {}; {:.0f} s)\n", out,
             bank.instances().size(), bank.views(), bank.category(), bank.intrinsics().width,
             bank.intrinsics().height, bank.hash(), seconds);
  return 0;
}

int run_data_sequences(const std::string& path, const std::vector<std::string>& overrides) {
  const core::Config config = load_config(eval::eval_schema(), path, overrides);
  ProgressBar bar("frames");
  const std::string root = config.get_string("sequences.root");
  data::make_sequences(eval::sequence_settings(config), root, std::ref(bar));
  fmt::print("sequences: {}\n", root);
  return 0;
}

struct RenderRequest {
  std::string mesh, pose, intrinsics, out;
  std::string sensor;  // preset name; empty: the exact rendered depth
  uint64_t seed = 1;
  double backdrop = 0;  // camera z of a grey wall behind the mesh; 0: none
};

// A fronto-parallel square at camera z, wide enough to fill the view of any camera at that depth.
core::Mesh backdrop_wall(double z) {
  core::Mesh wall;
  const auto h = static_cast<float>(100 * z);
  wall.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  wall.colors.assign(4, Eigen::Vector3f::Constant(0.6f));
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  return wall;
}

int run_render(const RenderRequest& request) {
  const core::Mesh mesh = data::load_mesh(request.mesh);
  const core::Pose pose = core::parse_pose(request.pose, "--pose");
  const core::Intrinsics k =
      request.intrinsics.empty() ? core::Intrinsics{} : core::load_intrinsics(request.intrinsics);
  render::Renderer renderer(k);
  render::Scene scene;
  scene.objects.push_back({&mesh, pose, 1});
  const core::Mesh wall = backdrop_wall(request.backdrop);
  if (request.backdrop > 0) {
    scene.objects.push_back({&wall, {Eigen::Matrix3d::Identity(), {0, 0, request.backdrop}}, 0});
  }
  scene.lights.push_back({});
  render::RenderedFrame frame = renderer.render(scene);
  if (!request.sensor.empty()) {
    const render::SensorInput input{frame.depth, frame.material, 0, request.seed};
    const cv::Mat exact = frame.depth;
    frame.depth =
        render::add_depth_noise(input, k, render::sensor_preset(request.sensor), request.seed);
    fmt::print("sensor {}: {} of the {} pixels with depth read one\n", request.sensor,
               cv::countNonZero(frame.depth), cv::countNonZero(exact));
  }
  render::save_frame(frame, request.out, "0000");
  fmt::print("wrote {}/0000_{{color,depth,mask}}.png\n", request.out);
  return 0;
}

// What `sixpack track` was asked: a NOCS-layout scene (meta files and GT poses) or a plain RGB-D
// recording (colour and depth only), which needs the initial pose and the box given.
struct TrackRequest {
  std::string weights, sequence, init_pose, extents, out;
  int instance = 0;  // 0: the first instance of the model's category (NOCS layout only)
};

Eigen::Vector3d parse_extents(const std::string& text) {
  const std::string where = fmt::format("--extents \"{}\"", text);
  const std::vector<double> v = core::parse_numbers(text, where);
  core::check(v.size() == 3, "{}: the box needs 3 sides in metres (x y z), got {} numbers", where,
              v.size());
  for (const double side : v) core::check_finite(side, where);
  Eigen::Vector3d e(v[0], v[1], v[2]);
  core::check(e.minCoeff() > 0, "{}: the sides must be positive", where);
  core::check_in_scene(e, where);
  return e;
}

// The instance's start pose and box in a NOCS-layout scene: GT of frame 0 unless given.
std::pair<core::Pose, Eigen::Vector3d> annotated_start(const data::SequenceReader& reader,
                                                       const TrackRequest& request,
                                                       const std::string& category) {
  std::optional<size_t> index;
  for (size_t i = 0; i < reader.instances().size() && !index; ++i) {
    const auto& info = reader.instances()[i];
    const bool wanted = request.instance == 0
                            ? data::category_by_id(info.category_id).name == category
                            : info.instance_id == request.instance;
    if (wanted) index = i;
  }
  core::check(index.has_value(), "{}: no instance {} in the sequence's meta files",
              request.sequence,
              request.instance == 0 ? "of the model's category " + category
                                    : std::to_string(request.instance));
  const auto& info = reader.instances()[*index];
  const std::string& seen = data::category_by_id(info.category_id).name;
  core::check(seen == category, "{}: instance {} is a {}; the model {} tracks the {} category",
              request.sequence, info.instance_id, seen, request.weights, category);
  const auto& gt = reader.annotations(0)[*index];
  return {request.init_pose.empty() ? gt.pose : core::parse_pose(request.init_pose, "--init-pose"),
          request.extents.empty() ? gt.extents : parse_extents(request.extents)};
}

// The pose file (eval/pose_file.h) of every frame of `reader` (a SequenceReader or an
// RgbdReader); the time inside the tracker (reading excluded) goes to `seconds`.
template <typename Reader>
std::string track_poses(const Reader& reader, const eval::LoadedModel& model,
                        const eval::TrackerOptions& options, const core::Pose& start,
                        const Eigen::Vector3d& extents, double& seconds) {
  eval::KeypointTracker tracker(*model.net, model.settings, reader.intrinsics(), options, 1);
  eval::TrackPoses poses;
  ProgressBar bar("track");
  for (int f = 0; f < reader.size(); ++f) {
    const auto frame = reader.frame(f);
    const auto begin = std::chrono::steady_clock::now();
    const auto r = f == 0 ? tracker.init(frame.rgb, frame.depth, start, extents)
                          : tracker.track(frame.rgb, frame.depth);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    poses.push_back({f, r.lost ? std::nullopt : std::optional(r.pose)});
    bar(f + 1, reader.size());
  }
  return eval::format_poses(poses);
}

int run_track(const TrackRequest& request, eval::TrackerOptions options) {
  core::check(fs::is_directory(request.sequence), "{}: no such folder (--sequence)",
              request.sequence);
  const eval::LoadedModel model = eval::load_model(request.weights);
  options.symmetric = data::category_by_name(model.category).symmetric;
  double seconds = 0;
  std::string lines;
  if (fs::exists(data::frame_path(request.sequence, 0, "meta.txt"))) {
    const data::SequenceReader reader(request.sequence);
    const auto [start, extents] = annotated_start(reader, request, model.category);
    lines = track_poses(reader, model, options, start, extents, seconds);
  } else {
    core::check(!request.init_pose.empty() && !request.extents.empty() && request.instance == 0,
                "{}: no 0000_meta.txt, so it is read as an RGB-D recording (NNNN_color.png, "
                "NNNN_depth.png): give --init-pose and --extents, and no --instance",
                request.sequence);
    lines = track_poses(data::RgbdReader(request.sequence), model, options,
                        core::parse_pose(request.init_pose, "--init-pose"),
                        parse_extents(request.extents), seconds);
  }
  const auto frames = std::count(lines.begin(), lines.end(), '\n');
  if (request.out.empty()) {
    fmt::print("{}", lines);
  } else {
    core::write_text_atomic(request.out, lines);
    fmt::print(stderr, "poses: {}\n", request.out);
  }
  fmt::print(stderr, "tracked {} frames at {:.1f} frames/s (reading the images excluded)\n", frames,
             frames / std::max(seconds, 1e-9));
  return 0;
}

// The instances of one category in the scenes under `root`, and their GT views.
struct ProbeTracks {
  std::vector<data::SequenceReader> readers;
  std::vector<std::pair<size_t, size_t>> tracks;  // (reader, instance)
  core::Intrinsics intrinsics;

  ProbeTracks(const std::string& root, const data::Category& category) {
    for (const std::string& dir : data::list_sequences(root)) {
      data::SequenceReader reader(dir);
      core::check(readers.empty() || reader.intrinsics() == intrinsics,
                  "{}: its camera differs from the first scene's; probe one scene at a time", dir);
      intrinsics = reader.intrinsics();
      for (size_t i = 0; i < reader.instances().size(); ++i) {
        if (reader.instances()[i].category_id == category.id)
          tracks.emplace_back(readers.size(), i);
      }
      readers.push_back(std::move(reader));
    }
    core::check(!tracks.empty(), "{}: no instance of '{}' (the model's category)", root,
                category.name);
  }

  std::optional<eval::GtView> view(int track, int frame) const {
    const auto [r, i] = tracks[static_cast<size_t>(track)];
    if (frame >= readers[r].size()) return std::nullopt;
    data::SequenceFrame f = readers[r].frame(frame);
    return eval::GtView{std::move(f.rgb),
                        std::move(f.depth),
                        f.instances[i].pose,
                        f.instances[i].extents,
                        track,
                        frame};
  }
};

// Every `every`-th frame of the model's category's instances in the scenes under `root`: the
// cube probe on each, and the view-change probe from each.
int run_sensitivity(const std::string& weights, const std::string& root, int every) {
  const eval::LoadedModel model = eval::load_model(weights);
  const data::Category& category = data::category_by_name(model.category);
  const ProbeTracks probed(root, category);
  std::vector<eval::GtView> views;
  for (size_t t = 0; t < probed.tracks.size(); ++t) {
    const int track = static_cast<int>(t);
    for (int f = 0; auto view = probed.view(track, f); f += every)
      views.push_back(std::move(*view));
  }
  eval::CubeProbe probe;
  probe.symmetric = category.symmetric;
  const data::FrameSettings settings = eval::tracking_settings(model.settings, {});
  const auto detector = [&] {
    return eval::network_detector(*model.net, settings, probed.intrinsics, probe.seed);
  };
  const auto rows = eval::cube_sensitivity(detector(), views, probe);
  const auto later = [&](const eval::GtView& start, int apart) {
    return probed.view(start.track, start.frame + apart);
  };
  const auto turns = eval::view_change(detector(), views, later, {.symmetric = category.symmetric});
  fmt::print("{} model {}, {} views of {}:\n\n{}\nThe cube at GT in two views of a track:\n\n{}",
             model.category, model.source, views.size(), root, eval::format_sensitivity(rows),
             eval::format_view_change(turns));
  return 0;
}

}  // namespace

// Only CLI11's construction errors (a bug in the option table) can escape before the try below.
int main(int argc, char** argv) {  // NOLINT(bugprone-exception-escape)
  sixpack::core::tune_allocator();
  CLI::App app{"sixpack: category-level 6D pose tracking with anchor-based keypoints (6-PACK)"};
  app.require_subcommand(1);

  std::string config_path, resume, out, weights;
  std::vector<std::string> overrides;
  bool print_config = false, quiet = false, no_temporal = false;
  int64_t pairs = 1000;

  auto* train_cmd = app.add_subcommand("train", "train a model from a config");
  train_cmd->add_option("config", config_path, "YAML config (configs/*.yaml)");
  train_cmd->add_option("overrides", overrides, "key=value overrides (+key=value adds a key)");
  train_cmd->add_option("--resume", resume, "continue the run in this directory");
  train_cmd->add_flag("--print-config", print_config, "print the resolved config and exit");
  train_cmd->add_flag("--quiet", quiet, "no progress output");
  // The network's matrix products split over this many threads (autograd::set_product_threads):
  // the numbers are the same to the last bit either way. Only train and track take it:
  // evaluation runs one track per core, each on one thread.
  const auto add_threads = [](CLI::App* cmd, int& threads, int lowest, const std::string& more) {
    cmd->add_option("--threads", threads,
                    "threads the network's matrix products are split over (the results are the "
                    "same to the last bit); " +
                        more)
        ->check(CLI::Range(lowest, 2))
        ->capture_default_str();
  };
  int train_threads = 0;
  add_threads(train_cmd, train_threads, 0,
              "0: 2 when the pairs come from a folder (data.dataset), 1 when they are rendered "
              "live and the render worker needs the other core; 1 for two trainings at a time");

  auto* eval_cmd = app.add_subcommand("eval", "track held-out sequences and write a report");
  eval_cmd->add_option("config", config_path, "YAML config (configs/eval*.yaml)");
  eval_cmd->add_option("overrides", overrides, "key=value overrides");

  std::string base_report, new_report, method = "ours", new_method;
  eval::BootstrapOptions compare_options;
  auto* compare_cmd = app.add_subcommand(
      "compare", "two evaluations of the same sequences, track by track, with paired intervals");
  compare_cmd->add_option("base", base_report, "report.json or its run directory")->required();
  compare_cmd->add_option("new", new_report, "report.json or its run directory")->required();
  compare_cmd->add_option("--method", method, "method column to compare")->capture_default_str();
  compare_cmd->add_option("--new-method", new_method, "method column of NEW (default: --method)");
  compare_cmd->add_option("--resamples", compare_options.resamples, "bootstrap resamples")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  compare_cmd->add_option("--confidence", compare_options.level, "interval level")
      ->check(finite_range(0.5, 0.999))
      ->capture_default_str();

  eval::ScoreRequest score_request;
  std::string score_out;
  auto* score_cmd = app.add_subcommand(
      "score",
      "score any tracker's pose files against the sequences' GT: the report of `sixpack eval`");
  score_cmd->add_option("--sequences", score_request.sequences, "folder of NOCS-layout scenes")
      ->required();
  score_cmd
      ->add_option("--poses", score_request.pose_dirs,
                   "one method's folder of pose files, scene_<n>_<instance id>.txt (as an "
                   "evaluation's poses/<method>/); several: side by side")
      ->required();
  score_cmd->add_option("--method", score_request.methods,
                        "each --poses folder's name in the report, in order (default: the "
                        "folder's name)");
  score_cmd->add_option("--out", score_out,
                        "folder for report.md, report.json, stability.svg (default: report.md to "
                        "stdout)");
  score_cmd
      ->add_option("--frames", score_request.max_frames,
                   "the first N frames of each scene, as eval's sequences.max_frames (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  score_cmd
      ->add_option("--resamples", score_request.intervals.resamples,
                   "bootstrap resamples (0: no intervals), as eval's report.resamples")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  score_cmd
      ->add_option("--confidence", score_request.intervals.level,
                   "interval level, as eval's report.confidence")
      ->check(finite_range(0.5, 0.999))
      ->capture_default_str();
  score_cmd->add_option("--seed", score_request.intervals.seed, "bootstrap seed, as eval's seed")
      ->capture_default_str();

  auto* track_cmd =
      app.add_subcommand("track", "track one instance of a sequence, one pose per frame");
  TrackRequest track_request;
  track_cmd
      ->add_option("--checkpoint", track_request.weights, "run or model folder, or .safetensors")
      ->required();
  track_cmd
      ->add_option("--sequence", track_request.sequence,
                   "scene folder in the NOCS layout, or an RGB-D recording (intrinsics.txt, "
                   "NNNN_color.png, NNNN_depth.png)")
      ->required();
  track_cmd
      ->add_option("--instance", track_request.instance,
                   "instance id (NOCS layout; default: the first of the model's category)")
      ->check(CLI::PositiveNumber);
  track_cmd->add_option(
      "--init-pose", track_request.init_pose,
      "initial pose, camera from object: 12 numbers 'R | t' or 16 (4x4); default: GT of frame 0");
  track_cmd->add_option("--extents", track_request.extents,
                        "the object's box 'x y z' in metres; default: GT of frame 0");
  track_cmd->add_option("--out", track_request.out,
                        "pose file, one line per frame (the format of `sixpack score`; default: "
                        "stdout)");
  eval::TrackerOptions track_options;
  track_cmd->add_flag("--no-temporal", no_temporal, "previous pose as prior");
  track_cmd
      ->add_option("--points", track_options.num_points,
                   "points sampled per frame (default 0: as the model was trained)")
      ->check(CLI::Range(0, 100000));
  track_cmd
      ->add_option("--velocity-gain", track_options.velocity_gain,
                   "motion filter's velocity gain (1: the paper's constant velocity)")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  track_cmd
      ->add_option("--keyframe-degrees", track_options.keyframe_degrees,
                   "view change renewing the reference keypoints (0: every frame)")
      ->check(finite_range(0.0, 360.0))
      ->capture_default_str();
  track_cmd
      ->add_option("--cube-turn", track_options.cube_turn,
                   "fraction of the turn from the reference keypoints' pose to the prediction that "
                   "the search cube's axes take (1: the paper; the benchmark's bottle: 0)")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  track_cmd->add_flag("--stratified,!--random-points", track_options.stratified,
                      "systematic point sampling per frame (--random-points: simple random)");
  int track_threads = 2;
  add_threads(track_cmd, track_threads, 1, "1: one core per tracked object");

  std::string sequences_root;
  int every = 60;
  auto* sensitivity_cmd = app.add_subcommand(
      "sensitivity",
      "how much a model's keypoints follow the search cube instead of the object, and turn with "
      "the object when the view changes");
  sensitivity_cmd->add_option("--checkpoint", weights, "run or model folder, or .safetensors")
      ->required();
  sensitivity_cmd->add_option("--sequences", sequences_root, "folder of NOCS-layout scenes")
      ->required();
  sensitivity_cmd->add_option("--every", every, "probe every N-th frame")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();

  int64_t cut_pairs = 256;
  auto* cut_cmd = app.add_subcommand(
      "cut-colour",
      "write a trained model without its colour path, if that gives the same keypoints to the "
      "last bit on its validation pairs (for models whose colour layer died in training)");
  cut_cmd->add_option("model", weights, "run or model folder, or .safetensors")->required();
  cut_cmd->add_option("--out", out, "folder for config.yaml and weights.safetensors")->required();
  cut_cmd->add_option("--pairs", cut_pairs, "validation pairs compared (two frames each)")
      ->check(CLI::Range(int64_t{1}, int64_t{100000}))
      ->capture_default_str();

  auto* render_cmd = app.add_subcommand("render", "render one mesh at one pose to PNGs");
  RenderRequest render_request;
  render_cmd->add_option("--mesh", render_request.mesh, "OBJ/PLY/STL/OFF/glTF file")->required();
  render_cmd
      ->add_option("--pose", render_request.pose,
                   "camera from object: 'R | t' (12 numbers) or 4x4 (16)")
      ->required();
  render_cmd->add_option("--intrinsics", render_request.intrinsics,
                         "fx fy cx cy width height file (default: NOCS REAL275)");
  render_cmd->add_option("--out", render_request.out, "output folder")->required();
  render_cmd
      ->add_option("--sensor", render_request.sensor,
                   "depth through this sensor model (default: the exact rendered depth)")
      ->check(CLI::IsMember(render::sensor_preset_names()));
  render_cmd->add_option("--seed", render_request.seed, "seed of the sensor model's noise")
      ->capture_default_str();
  render_cmd
      ->add_option("--backdrop", render_request.backdrop,
                   "a wall this far along the camera's z behind the mesh, metres (0: none), to "
                   "see the sensor's shadows and flying pixels")
      ->check(finite_range(0.0, core::limits::kSceneMetres));

  auto* data_cmd = app.add_subcommand("data", "make datasets");
  data_cmd->require_subcommand(1);
  auto* make_cmd = data_cmd->add_subcommand("make", "render training pairs once into a folder");
  make_cmd->add_option("config", config_path, "training config")->required();
  make_cmd->add_option("overrides", overrides, "key=value overrides");
  make_cmd->add_option("--out", out, "dataset folder")->required();
  make_cmd->add_option("--pairs", pairs, "number of pairs")->check(CLI::PositiveNumber);
  auto* bank_cmd = data_cmd->add_subcommand(
      "bank", "render views of each train and val instance once (bank.*), to train from");
  bank_cmd->add_option("config", config_path, "training config")->required();
  bank_cmd->add_option("overrides", overrides, "key=value overrides");
  bank_cmd->add_option("--out", out, "bank folder (an unfinished bank there is completed)")
      ->required();
  auto* seq_cmd = data_cmd->add_subcommand("sequences", "render the held-out test sequences");
  seq_cmd->add_option("config", config_path, "eval config (sequences.*)");
  seq_cmd->add_option("overrides", overrides, "key=value overrides");

  CLI11_PARSE(app, argc, argv);
  try {
    take_override(config_path, overrides, *make_cmd || *bank_cmd);
    if (*train_cmd) {
      return run_train(config_path, overrides, resume, print_config, quiet, train_threads);
    }
    if (*eval_cmd) return run_eval(config_path, overrides);
    if (*score_cmd) return run_score(score_request, score_out);
    if (*compare_cmd) {
      const auto comparison =
          eval::compare_reports(base_report, method, new_report,
                                new_method.empty() ? method : new_method, compare_options);
      fmt::print("{}", eval::comparison_markdown(comparison));
      return 0;
    }
    if (*track_cmd) {
      track_options.temporal = !no_temporal;
      autograd::set_product_threads(track_threads);
      return run_track(track_request, track_options);
    }
    if (*sensitivity_cmd) return run_sensitivity(weights, sequences_root, every);
    if (*cut_cmd) {
      const train::ColourCut cut = train::cut_colour(weights, out, cut_pairs);
      fmt::print(
          "{}: same confidences and keypoints on all {} validation frames without colour; "
          "wrote {}\n",
          cut.weights, cut.frames, cut.out_dir);
      return 0;
    }
    if (*render_cmd) return run_render(render_request);
    if (*make_cmd) return run_data_make(config_path, overrides, out, pairs);
    if (*bank_cmd) return run_data_bank(config_path, overrides, out);
    if (*seq_cmd) return run_data_sequences(config_path, overrides);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "sixpack: invalid config:\n{}\n", e.message);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sixpack: error: {}\n", e.what());
    return 1;
  }
  return 1;
}
