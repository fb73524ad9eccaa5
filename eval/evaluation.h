#pragma once
// `sixpack eval`: tracks every instance of the held-out sequences with each method from the same
// noisy initial poses and scores them (the structure of the paper's Table I and Fig. 5).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "eval/bootstrap.h"
#include "eval/metrics.h"

namespace sixpack::eval {

// One tracked instance of one scene: where a category's score comes from (a track that ran
// away shows here as one bad row among good ones).
struct TrackSummary {
  int scene = 0;  // 1-based, in the order the sequences are evaluated
  int instance_id = 0;
  std::string category;
  Summary summary;
  int64_t held = 0;          // held_frames of the track
  int64_t start_pixels = 0;  // the object's mask pixels in the track's first frame
};

// The diagnostic column of `methods.icp_object_points`: ICP given the object's GT mask.
inline constexpr const char* kIcpObjectPoints = "ICP, object points (GT mask)";
// `methods.ours_icp`: ours with each pose refined by ICP on the search cube.
inline constexpr const char* kOursIcp = "ours + ICP";

struct MethodResult {
  std::string name;  // "ICP", "no-anchor", "ours w/o temporal", "ours"
  std::map<std::string, MetricAccumulator> by_category;
  std::vector<TrackSummary> tracks;
  int64_t frames = 0;
  double seconds = 0;  // time inside init/track (frame preparation + network + pose)
  double frames_per_second() const { return seconds > 0 ? frames / seconds : 0.0; }
  MetricAccumulator overall() const;
};

struct SampleImage {
  std::string category, path;  // path relative to the report directory
};

struct EvalResults {
  std::vector<MethodResult> methods;         // the main table, in column order
  std::vector<MethodResult> init_seeds;      // ours with other initial-noise seeds
  std::vector<MethodResult> dropped_frames;  // ours on sequences with frames removed (0 or 1)
  std::vector<std::string> categories;       // evaluated, in NOCS order
  std::vector<SampleImage> samples;
  // "ours" timed as the speed target asks: one object at a time with nothing else running, the
  // network's products split over `solo_threads` threads (report.solo_frames; frames 0: not run).
  // Per category the median of `solo_repeats` runs (name: the category); empty: not run.
  std::vector<MethodResult> solo_categories;
  int solo_threads = 0;
  int solo_repeats = 0;
  std::vector<std::string> notes;  // what was skipped and why
  std::string tracker;             // the options "ours" ran with (eval::describe)
  int sequences = 0;
  double drop_fraction = 0;
  BootstrapOptions intervals;  // resamples 0: the report gives no intervals
  // Scored from pose files (`sixpack score`): nothing was tracked or timed, so the report has no
  // robustness or speed sections.
  bool from_pose_files = false;

  // The categories' timed-alone frames and seconds summed.
  MethodResult solo() const;
};

using ProgressFn = std::function<void(int64_t done, int64_t total)>;

// Runs the evaluation described by `config` (eval/eval_config.h); sample images and every track's
// poses (poses/<method folder>/scene_<n>_<instance id>.txt, eval/pose_file.h) go to out_dir, but
// for the dropped-frames run's, which has no pose for the frames it never saw.
EvalResults evaluate(const core::Config& config, const std::string& out_dir,
                     const ProgressFn& progress = {});

}  // namespace sixpack::eval
