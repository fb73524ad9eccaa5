#include "eval/eval_config.h"

#include <fmt/format.h>

#include "data/categories.h"
#include "data/instance_split.h"
#include "data/scene_generator.h"
#include "render/sensor_presets.h"

namespace sixpack::eval {

namespace {
std::string cube_turn_key(const data::Category& category) {
  return "tracker.cube_turn." + category.name;
}

core::ConfigSchema make_schema() {
  core::ConfigSchema s;
  s.add_int("seed", 1, 0, INT64_MAX, "seed of the initial-pose noise and frame sampling");
  s.add_int("threads", 0, 0, 256, "tracking threads (0: one per core)");
  s.add_string("run.name", "eval", {}, "report directory name under run.root");
  s.add_string("run.root", "runs", {}, "folder holding run directories");
  s.add_string("sequences.root", "datasets/sequences", {}, "test sequences (NOCS layout)");
  s.add_bool("sequences.generate", true, "render the sequences first if root holds none");
  s.add_int("sequences.scenes", 6, 1, 1000, "scenes to generate");
  s.add_int("sequences.frames", 300, 2, 100000, "frames per scene to generate");
  s.add_int("sequences.width", 640, 32, 4096, "image width (NOCS camera scaled)");
  s.add_int("sequences.height", 480, 32, 4096, "image height");
  s.add_int("sequences.seed", 275, 0, INT64_MAX, "seed of the generated scenes");
  s.add_string("sequences.sensor", "clean", render::sensor_preset_names(),
               "depth-sensor model of the generated scenes: clean (mild), structured_light "
               "(Kinect v1, Structure Sensor) or active_stereo (RealSense D4xx)");
  s.add_string("sequences.split", "test", {"test", "val"},
               "instances to film: test (the benchmark) or val (tuning the tracker)");
  s.add_int("sequences.max_frames", 0, 0, 100000, "evaluate only the first N frames (0: all)");
  // Scene k films each category's k-th instance of the split, cycling, so more instances than
  // the default need at least as many scenes to be seen.
  const data::SplitCounts filmed = data::InstanceSource{}.counts;
  s.add_int("sequences.instances.test", filmed.test, 1, 1000,
            "test instances per category, cycled over the scenes");
  s.add_int("sequences.instances.val", filmed.val, 1, 1000,
            "val instances per category, cycled over the scenes");
  for (const auto& category : data::categories()) {
    s.add_string("models." + category.name, "", {},
                 "6-PACK run dir or weights (.safetensors); empty: category not evaluated");
    s.add_string("no_anchor." + category.name, "", {}, "no-anchor ablation run dir or weights");
  }
  s.add_bool("methods.icp", true, "Open3D point-to-plane ICP baseline");
  s.add_bool("methods.icp_object_points", false,
             "diagnostic: the same ICP on the object's own points only (its GT mask), without "
             "the static scene that the search cube also holds");
  s.add_bool("methods.no_anchor", true, "KeypointNet-like ablation (needs no_anchor.*)");
  s.add_bool("methods.ours_no_temporal", true, "6-PACK without temporal prediction");
  s.add_bool("methods.ours", true, "6-PACK");
  s.add_bool("methods.ours_icp", false,
             "6-PACK with each pose refined by the ICP baseline's point-to-plane ICP on the search "
             "cube, started from the keypoints' motion");
  s.add_int("methods.ours_icp_iterations", 10, 1, 1000, "ICP iterations of ours + ICP");
  s.add_bool("methods.ours_centre_anchor", true, "6-PACK with the centre anchor's keypoints");
  s.add_double("init.noise", 0.02, 0, 1, "initial pose: GT + U(+-noise) per axis, metres");
  s.add_int("robustness.seeds", 5, 0, 100, "extra runs of ours with other init-noise seeds");
  s.add_double("robustness.drop_fraction", 0.14, 0, 0.9, "dropped-frames run (0: off)");
  const TrackerOptions tracker;
  s.add_bool("tracker.candidate_search", tracker.candidate_search,
             "released code's 27 translation candidates");
  s.add_int("tracker.init_rounds", tracker.init_rounds, 1, 100, "T of the initial refinement");
  s.add_bool("tracker.init_centre_every_round", tracker.init_centre_every_round,
             "the first frame's refinement takes the centre anchor's keypoints in every round (the "
             "released tracker), not in the first only");
  s.add_double("tracker.max_step_translation", tracker.max_step_translation, 0, 10,
               "ours: a frame-to-frame move of the centre beyond this (metres) is a keypoint "
               "failure: the pose keeps the prediction (0: no gate)");
  s.add_double("tracker.max_step_rotation", tracker.max_step_rotation, 0, 4,
               "ours: the same for the frame-to-frame turn (radians)");
  s.add_double("tracker.keyframe_degrees", tracker.keyframe_degrees, 0, 360,
               "view change that renews the reference keypoints (0: every frame, 360: frame 0's)");
  for (const auto& category : data::categories()) {
    s.add_double(cube_turn_key(category), tracker.cube_turn, 0, 1,
                 "ours: fraction of the turn from the reference's pose to the prediction that "
                 "the search cube's axes take (1: the paper's cube at the prediction)");
  }
  s.add_bool("tracker.stratified", tracker.stratified,
             "systematic instead of random point sampling per frame, for ours");
  s.add_int("tracker.num_points", tracker.num_points, 0, 100000,
            "points per frame for ours (0: the model's training setting)");
  s.add_double("tracker.measurement_gain", tracker.measurement_gain, 0.01, 1,
               "ours: fraction of the way from the prediction to the keypoint pose (1: paper)");
  s.add_double("tracker.velocity_gain", tracker.velocity_gain, 0, 1,
               "ours: fraction of each motion surprise taken into the velocity (1: paper)");
  s.add_double("icp.max_correspondence", 0.015, 1e-4, 1, "metres");
  s.add_int("icp.max_iterations", 50, 1, 10000, "ICP iterations per frame");
  s.add_double("icp.voxel", 0.004, 0, 0.1, "downsampling voxel, metres");
  s.add_int("icp.points", 2000, 50, 100000, "points cropped from the search cube");
  s.add_int("report.sample_frames", 3, 0, 100, "frames drawn per category");
  s.add_int("report.solo_frames", 100, 0, 100000,
            "speed alone: frames of each category's first track timed one object at a time "
            "(0: off)");
  s.add_int("report.solo_threads", 2, 1, 2, "speed alone: threads the network's products use");
  s.add_int("report.solo_repeats", 3, 1, 99,
            "speed alone: runs over each category's frames, of which the median counts (the "
            "host's other load varies; the runs go round the categories)");
  s.add_int("report.resamples", 2000, 0, 1000000,
            "bootstrap resamples of the tracks for confidence intervals (0: none)");
  s.add_double("report.confidence", 0.95, 0.5, 0.999, "level of the confidence intervals");
  return s;
}
}  // namespace

const core::ConfigSchema& eval_schema() {
  static const core::ConfigSchema kSchema = make_schema();
  return kSchema;
}

data::SequenceSettings sequence_settings(const core::Config& c) {
  data::SequenceSettings s;
  s.scenes = static_cast<int>(c.get_int("sequences.scenes"));
  s.frames = static_cast<int>(c.get_int("sequences.frames"));
  s.seed = static_cast<uint64_t>(c.get_int("sequences.seed"));
  s.split = data::split_from_name(c.get_string("sequences.split"));
  s.depth_noise = render::sensor_preset(c.get_string("sequences.sensor"));
  s.instances.counts.test = static_cast<int>(c.get_int("sequences.instances.test"));
  s.instances.counts.val = static_cast<int>(c.get_int("sequences.instances.val"));
  s.intrinsics =
      core::scaled_intrinsics(s.intrinsics, static_cast<int>(c.get_int("sequences.width")),
                              static_cast<int>(c.get_int("sequences.height")));
  return s;
}

TrackerOptions tracker_options(const core::Config& c) {
  TrackerOptions o;
  o.candidate_search = c.get_bool("tracker.candidate_search");
  o.keyframe_degrees = c.get_double("tracker.keyframe_degrees");
  o.max_step_translation = c.get_double("tracker.max_step_translation");
  o.max_step_rotation = c.get_double("tracker.max_step_rotation");
  o.init_rounds = static_cast<int>(c.get_int("tracker.init_rounds"));
  o.init_centre_every_round = c.get_bool("tracker.init_centre_every_round");
  o.measurement_gain = c.get_double("tracker.measurement_gain");
  o.velocity_gain = c.get_double("tracker.velocity_gain");
  o.num_points = static_cast<int>(c.get_int("tracker.num_points"));
  o.stratified = c.get_bool("tracker.stratified");
  return o;
}

TrackerOptions with_category(TrackerOptions options, const core::Config& c,
                             const data::Category& category) {
  options.symmetric = category.symmetric;
  options.cube_turn = c.get_double(cube_turn_key(category));
  return options;
}

std::string describe_categories(const core::Config& c) {
  std::string text;
  for (const auto& category : data::categories()) {
    const double turn = c.get_double(cube_turn_key(category));
    if (turn < 1) {
      text += fmt::format("; {}: search cube turn {:g} (1: the paper)", category.name, turn);
    }
  }
  return text;
}

}  // namespace sixpack::eval
