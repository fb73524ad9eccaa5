#include "train/train_config.h"

#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "data/categories.h"
#include "render/sensor_presets.h"

namespace sixpack::train {

namespace {
core::ConfigSchema make_schema() {
  core::ConfigSchema s;
  const std::vector<std::string> categories = {"bottle", "bowl", "camera", "can", "laptop", "mug"};
  s.add_int("seed", 1, 0, INT64_MAX, "master seed: instances, pairs, weights, order");
  s.add_string("run.name", "run", {}, "run directory name under run.root");
  s.add_string("run.root", "runs", {}, "folder holding run directories");
  s.add_string("data.category", "mug", categories, "category trained");
  s.add_int("data.instances.train", 16, 1, 100000, "procedural training instances");
  s.add_int("data.instances.val", 2, 1, 100000, "held-out validation instances");
  s.add_int("data.instances.test", 2, 1, 100000, "held-out test instances (eval sequences)");
  s.add_string("data.manifest", "", {},
               "instance manifest JSON (e.g. ShapeNet OBJs); empty: procedural instances");
  s.add_int("data.instance_seed", 1, 0, INT64_MAX, "master seed of the procedural instances");
  s.add_string("data.dataset", "", {},
               "pairs folder from `sixpack data make` (same config and seed); empty: render live");
  s.add_string("data.bank", "", {},
               "frame bank from `sixpack data bank` to form pairs from (two views of one "
               "instance); empty: pairs rendered live");
  s.add_int("bank.views", 50, 2, 100000, "views rendered per instance into a frame bank");
  s.add_double("bank.max_prior_jitter", 0.05, 0, 0.5,
               "largest data.prior_jitter a bank's crops leave room for, metres");
  s.add_double("bank.max_cube_factor", 1.3, 1.0, 4.0,
               "largest frame.cube_factor a bank's crops leave room for");
  s.add_int("bank.seed", 1, 0, INT64_MAX, "seed of a bank's scenes and viewpoints");
  s.add_int("data.workers", 1, 0, 64, "pair-rendering threads (0: render on the training thread)");
  s.add_int("data.queue", 16, 1, 4096, "pairs buffered ahead of the trainer");
  s.add_int("data.image.width", 640, 32, 4096, "rendered image width (NOCS camera scaled)");
  s.add_int("data.image.height", 480, 32, 4096, "rendered image height");
  s.add_bool("data.depth_noise", true, "depth-sensor noise model on training frames");
  s.add_string("data.sensor", "clean", render::sensor_preset_names(),
               "the depth-sensor model when data.depth_noise is on: clean (mild), "
               "structured_light (Kinect v1, Structure Sensor) or active_stereo (RealSense D4xx)");
  s.add_double("data.point_noise", 0.003, 0, 0.1, "Gaussian point noise, metres");
  s.add_double("data.motion.max_angle_deg", 18, 0, 180, "relative motion: Euler U(+-a) per axis");
  s.add_double("data.motion.max_translation", 0.05, 0, 1, "relative motion: U(+-t) per axis, m");
  s.add_double("data.still_probability", 0, 0, 1,
               "share of still pairs: the same view twice, only the search cube placed anew (the "
               "keypoints must not follow the cube)");
  s.add_double("data.background_swap", 0, 0, 1,
               "bank pairs: share of frames whose background (colour and depth) is swapped for "
               "another view's, at the instance's mean depth (the released loader: 0.85)");
  s.add_double("data.max_view_change_deg", 180, 0, 180,
               "bank pairs: the second view's line of sight at most this far from the first's, in "
               "the object's frame (180: any two views, as the released loader)");
  s.add_double("data.prior_jitter", 0.02, 0, 0.5, "prior = GT + U(+-j) per axis, metres");
  s.add_double("data.prior_rotation_deg", 18, 0, 180, "prior turned by Euler U(+-a) per axis");
  s.add_double("data.look_jitter", 0.04, 0, 1,
               "camera's look-at point: the target's centre + U(+-j) per axis, metres (larger: "
               "the target off the image centre and cut by its border, as in the sequences)");
  s.add_int("frame.num_points", 500, 8, 100000, "M: points sampled in the search cube");
  s.add_int("frame.min_points", 50, 1, 100000, "fewer observed points: no object here");
  s.add_int("frame.anchor_grid", 5, 1, 15, "G: G^3 anchors (1: the no-anchor ablation)");
  s.add_int("frame.crop_size", 64, 8, 1024, "S: RGB crop size, a multiple of 4");
  s.add_double("frame.cube_factor", 1.3, 1.0, 4.0, "search cube side / longest box side");
  s.add_string("frame.cube_axes", "prior", {"prior", "camera"},
               "the search cube's axes: the prior's (the paper), or the camera's (only the "
               "cube's centre follows the prior)");
  s.add_int("model.num_keypoints", 8, 2, 64, "K");
  s.add_int("model.rgb_features", 32, 1, 512, "per-pixel colour feature size");
  s.add_bool("model.recentred_pooling", false, "released code's re-centred pooling (ablation)");
  s.add_int("model.width_divisor", 1, 1, 64, "divides hidden widths (tests only)");
  s.add_double("model.colour_slope", 0, 0, 1,
               "negative slope of the colour path's activations (0: ReLU, whose layers can die)");
  s.add_bool("model.colour", true,
             "the colour path (RGB encoder, fusion col1); false: geometry only (see `sixpack "
             "cut-colour`)");
  s.add_string("model.init", "", {},
               "weights (.safetensors) a new run starts from, e.g. to train a model longer; a "
               "model with colour may start a model.colour=false run, without its colour path "
               "(empty: random weights from seed)");
  // 4, the released code's anchor weight. The anchor term is the paper's (1/N) mean in the
  // search cube's units, and with loss.units: cube the metric terms are in cube units too, so
  // their pull against it does not shrink with the object's size. The first recipe kept the
  // metric terms in metres and raised this weight to 50 to compensate: the attention trained but
  // the keypoints barely did (docs/experiments.md, "Loss units and weights").
  s.add_double("loss.anc", 4, 0, 1000, "weight of the anchor loss (1/N mean, cube units)");
  s.add_double("loss.mvc", 3, 0, 1000, "weight of the multi-view consistency loss");
  s.add_double("loss.cen", 1, 0, 1000, "weight of the centroid loss");
  s.add_double("loss.rot", 0.2, 0, 1000, "weight of the rotation loss");
  s.add_double("loss.sil", 3, 0, 1000, "weight of the silhouette loss");
  s.add_double("loss.sep", 1, 0, 1000, "weight of the separation loss");
  s.add_double("loss.tra", 1, 0, 1000, "weight of the translation loss");
  s.add_string("loss.units", "cube", {"cube", "metres"},
               "metric terms in the total: in search-cube half sides, or in metres");
  s.add_double("loss.theta_scale", 0.01, 0, 100, "scale of rho's angle (symmetric classes)");
  s.add_string("optim.name", "adam", {"adam", "sgd"}, "optimiser");
  s.add_double("optim.lr", 1e-4, 0, 10, "learning rate");
  s.add_string("optim.schedule", "constant", {"constant", "cosine"},
               "learning rate over the run: constant, or a cosine from optim.lr to optim.lr_min");
  s.add_double("optim.lr_min", 0, 0, 10, "learning rate at the last step of a cosine schedule");
  s.add_double("optim.momentum", 0.9, 0, 1, "SGD momentum");
  s.add_double("optim.weight_decay", 0, 0, 1, "L2 weight decay");
  s.add_int("optim.accumulate", 8, 1, 4096, "pairs whose gradients make one step");
  s.add_int("optim.replicas", 1, 1, 16,
            "copies of the network a step's pairs are split over, each on its own thread, their "
            "gradients summed in copy order (the numbers depend on this, not on the threads)");
  s.add_double("optim.clip_norm", 10, 0, 1e9, "gradient-norm clip (0: off)");
  s.add_int("schedule.steps", 1000, 1, 100000000, "optimiser steps");
  s.add_int("schedule.log_every", 10, 1, 1000000, "steps between metrics.jsonl lines");
  s.add_int("schedule.val_every", 100, 1, 1000000, "steps between validations");
  s.add_int("schedule.val_pairs", 32, 1, 100000, "validation pairs (fixed, val instances)");
  s.add_int("schedule.val_seed", 0, 0, INT64_MAX,
            "seed of the validation pairs, so runs of other seeds are scored on the same pairs "
            "(0: the master seed)");
  s.add_int("schedule.checkpoint_every", 100, 1, 1000000, "steps between checkpoints");
  s.add_int("schedule.keep_checkpoints", 3, 1, 1000, "step checkpoints kept");
  return s;
}
}  // namespace

const core::ConfigSchema& train_schema() {
  static const core::ConfigSchema kSchema = make_schema();
  return kSchema;
}

data::FrameSettings frame_settings(const core::Config& c) {
  data::FrameSettings f;
  f.num_points = static_cast<int>(c.get_int("frame.num_points"));
  f.min_points = static_cast<int>(c.get_int("frame.min_points"));
  f.anchor_grid = static_cast<int>(c.get_int("frame.anchor_grid"));
  f.crop_size = static_cast<int>(c.get_int("frame.crop_size"));
  f.cube_factor = c.get_double("frame.cube_factor");
  f.cube_turns_with_prior = c.get_string("frame.cube_axes") == "prior";
  f.point_noise = c.get_double("data.point_noise");
  return f;
}

models::NetConfig net_config(const core::Config& c) {
  models::NetConfig n;
  n.crop_size = static_cast<int>(c.get_int("frame.crop_size"));
  n.rgb_features = static_cast<int>(c.get_int("model.rgb_features"));
  n.num_keypoints = static_cast<int>(c.get_int("model.num_keypoints"));
  n.recentred_pooling = c.get_bool("model.recentred_pooling");
  n.width_divisor = static_cast<int>(c.get_int("model.width_divisor"));
  n.colour_slope = c.get_double("model.colour_slope");
  n.colour = c.get_bool("model.colour");
  return n;
}

data::PairConfig pair_config(const core::Config& c, const std::string& split) {
  data::PairConfig p;
  p.category_id = data::category_by_name(c.get_string("data.category")).id;
  p.split = data::split_from_name(split);
  p.instances.manifest = c.get_string("data.manifest");
  p.instances.master_seed = static_cast<uint64_t>(c.get_int("data.instance_seed"));
  p.instances.counts = {static_cast<int>(c.get_int("data.instances.train")),
                        static_cast<int>(c.get_int("data.instances.val")),
                        static_cast<int>(c.get_int("data.instances.test"))};
  p.intrinsics =
      core::scaled_intrinsics(p.intrinsics, static_cast<int>(c.get_int("data.image.width")),
                              static_cast<int>(c.get_int("data.image.height")));
  p.frame = frame_settings(c);
  p.depth_noise = render::sensor_preset(c.get_string("data.sensor"));
  p.depth_noise.enabled = c.get_bool("data.depth_noise");
  p.max_rotation = c.get_double("data.motion.max_angle_deg") * std::numbers::pi / 180.0;
  p.max_translation = c.get_double("data.motion.max_translation");
  // Validation pairs stay moving ones, so scores with and without still pairs compare.
  p.still_probability = p.split == data::Split::kTrain ? c.get_double("data.still_probability") : 0;
  p.prior_jitter = c.get_double("data.prior_jitter");
  p.prior_rotation = c.get_double("data.prior_rotation_deg") * std::numbers::pi / 180.0;
  p.scene.look_jitter = c.get_double("data.look_jitter");
  return p;
}

data::BankSettings bank_settings(const core::Config& c) {
  const data::PairConfig pairs = pair_config(c, "train");
  data::BankSettings b;
  b.category_id = pairs.category_id;
  b.instances = pairs.instances;
  b.distractor_pool = pairs.distractor_pool;
  b.intrinsics = pairs.intrinsics;
  b.scene = pairs.scene;
  b.depth_noise = pairs.depth_noise;
  b.views = static_cast<int>(c.get_int("bank.views"));
  b.max_prior_jitter = c.get_double("bank.max_prior_jitter");
  b.max_cube_factor = c.get_double("bank.max_cube_factor");
  b.min_pixels = pairs.frame.min_points;
  b.surface_samples = pairs.surface_samples;
  b.seed = static_cast<uint64_t>(c.get_int("bank.seed"));
  return b;
}

data::BankPairSettings bank_pair_settings(const core::Config& c, const std::string& split) {
  const data::PairConfig pairs = pair_config(c, split);
  data::BankPairSettings b;
  b.split = pairs.split;
  b.frame = pairs.frame;
  b.colour = pairs.colour;
  b.prior_jitter = pairs.prior_jitter;
  b.prior_rotation = pairs.prior_rotation;
  b.background_swap = c.get_double("data.background_swap");
  b.max_view_change = c.get_double("data.max_view_change_deg") * std::numbers::pi / 180.0;
  return b;
}

void check_bank_fits(const data::FrameBank& bank, const core::Config& c) {
  const std::string category = c.get_string("data.category");
  core::check(bank.category() == category,
              "{}: the bank shows {} instances, but the config trains data.category {}", bank.dir(),
              bank.category(), category);
  const auto width = c.get_int("data.image.width"), height = c.get_int("data.image.height");
  core::check(bank.intrinsics().width == width && bank.intrinsics().height == height,
              "{}: the bank was rendered at {}x{}, but the config wants data.image {}x{}",
              bank.dir(), bank.intrinsics().width, bank.intrinsics().height, width, height);
}

double scheduled_lr(const core::Config& c, int64_t step, int64_t total_steps) {
  const double lr = c.get_double("optim.lr");
  if (c.get_string("optim.schedule") == "constant" || total_steps <= 1) return lr;
  const double lr_min = c.get_double("optim.lr_min");
  const double progress = static_cast<double>(step) / static_cast<double>(total_steps - 1);
  return lr_min + 0.5 * (lr - lr_min) * (1 + std::cos(std::numbers::pi * progress));
}

}  // namespace sixpack::train
