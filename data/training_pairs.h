#pragma once
// Rendered training pairs for one category's train instances. Frame 0 shows the instance in a
// random table-top scene; frame 1 shows it after a random relative motion (of the object, or of
// the camera about it). Each frame is prepared around its GT pose jittered in translation, after
// depth noise and colour jitter. Pair i of a seed is a pure function of (config, seed, i).
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/mesh.h"
#include "data/frame_preparation.h"
#include "data/scene_generator.h"
#include "render/depth_noise.h"
#include "render/renderer.h"

namespace sixpack::data {

struct ColourJitter {
  double brightness = 0.1;  // offset U(+-b) of the [0, 1] range
  double contrast = 0.2;    // gain U(1 +- c) about the image mean
  double channel = 0.05;    // per-channel gain U(1 +- h): a hue-ish tint
};

struct PairConfig {
  int category_id = 1;          // NOCS id (data/categories.h)
  InstanceSource instances;     // targets: all instances of the category in `split`
  Split split = Split::kTrain;  // kVal for validation pairs
  int distractor_pool = 4;      // distractors: the first train instances of each other category
  core::Intrinsics intrinsics;  // render camera (default: REAL275's)
  FrameSettings frame{.point_noise = 0.003};
  SceneSettings scene;
  render::DepthNoiseOptions depth_noise;
  ColourJitter colour;
  double max_rotation = std::numbers::pi / 10;    // relative motion: Euler U(+-max) per axis
  double max_translation = 0.05;                  // and U(+-max) metres per axis
  double camera_motion_probability = 0.5;         // else the object moves
  double prior_jitter = 0.02;                     // prior = GT + U(+-jitter) per axis, metres
  double prior_rotation = std::numbers::pi / 10;  // prior turned by Euler U(+-max) per axis
  // Share of still pairs: frame 1 is the same view again (new sensor noise, colour jitter and
  // prior), so the only thing that differs between the frames is where the search cube sits.
  double still_probability = 0;
  int surface_samples = 1000;
  int max_attempts = 50;  // re-draws (object hidden, out of view) before giving up
  int mesh_cache = 64;    // instance meshes kept per generator
};

// The relative motion of frame 1: rotation about the object's origin, expressed in the camera
// frame, then translation: pose1 = (R_d R_0, t_0 + t_d).
core::Pose apply_relative_motion(const core::Pose& pose0, const core::Pose& delta);

// Brightness / contrast / per-channel gain on a CV_8UC3 image, in place.
void jitter_colours(cv::Mat& rgb, const ColourJitter& jitter, std::mt19937_64& rng);

// Makes pairs with one Renderer (so one per thread). Instance meshes are generated on demand and
// cached.
class PairGenerator {
 public:
  PairGenerator(const PairConfig& config, render::Renderer& renderer);
  ~PairGenerator();

  core::TrainingPair make(uint64_t seed, int64_t index);

 private:
  struct Instance {
    core::Mesh mesh;
    std::vector<Eigen::Vector3f> surface;
  };
  const Instance& instance(const InstanceRecord& record);
  std::optional<core::TrainingPair> attempt(std::mt19937_64& rng);
  void release_cache();

  PairConfig config_;
  render::Renderer& renderer_;
  std::map<std::pair<std::string, uint64_t>, std::unique_ptr<Instance>> cache_;
  std::vector<InstanceRecord> targets_;
  std::vector<InstanceRecord> distractors_;
};

}  // namespace sixpack::data
