#pragma once
// The frame bank: views of each instance rendered once to disk, and training pairs formed from
// them at load time, as the released 6-PACK loader forms its pairs from NOCS CAMERA frames: two
// independent views of one instance, each with its own search-cube perturbation.
//
// A view is one static table-top scene (the instance among distractors, lights, sometimes an
// occluder) seen from a random viewpoint over the whole viewing range, with the depth-sensor
// model applied. It keeps only what frame preparation reads: the image rectangle that the search
// cube can cover for any prior within the bank's margin, as colour, uint16 millimetre depth (the
// NOCS convention) and the instance's mask, plus the GT pose.
//
// Bank folder:
//   bank.json                      format, settings (JSON) and their hash, the instances
//   instances/<name>/instance.bin  split, extents and surface samples of the instance
//   instances/<name>/view_NNNN.bin one view
// Every file is written atomically and validated on read; errors name the file.
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/frame.h"
#include "core/se3.h"
#include "data/frame_preparation.h"
#include "data/instance_split.h"
#include "data/scene_generator.h"
#include "data/training_pairs.h"
#include "render/depth_noise.h"
#include "render/renderer.h"

namespace sixpack::data {

inline constexpr const char* kBankFormat = "sixpack-bank-1";

struct BankSettings {
  int category_id = 1;
  InstanceSource instances;  // the category's train and val instances are banked
  int distractor_pool = 4;   // distractors: the first train instances of each other category
  core::Intrinsics intrinsics;
  SceneSettings scene;
  render::DepthNoiseOptions depth_noise;
  int views = 50;  // per instance
  // The crops' margin: every search cube of a prior up to U(+-max_prior_jitter) per axis off the
  // GT centre, turned any way, with a cube factor up to max_cube_factor, lies inside the crop.
  double max_prior_jitter = 0.05;
  double max_cube_factor = 1.3;
  int min_pixels = 50;  // views showing fewer of the instance's pixels are drawn again
  int max_attempts = 50;
  int surface_samples = 1000;
  uint64_t seed = 1;
};

// The settings as JSON (stored in bank.json) and the hash a bank is recognised by.
nlohmann::json bank_settings_json(const BankSettings& settings);
std::string bank_settings_hash(const BankSettings& settings);

struct BankView {
  cv::Rect crop;    // where the crop lies in the full image
  cv::Mat rgb;      // CV_8UC3 RGB
  cv::Mat depth;    // CV_16UC1 millimetres, 0 = no reading
  cv::Mat mask;     // CV_8UC1, 1 on the instance, 0 elsewhere
  core::Pose pose;  // camera from object

  // The crop's camera: the full image's intrinsics shifted to the crop's origin.
  core::Intrinsics intrinsics(const core::Intrinsics& full) const;
};

struct BankInstance {
  std::string name;
  Split split = Split::kTrain;
  Eigen::Vector3d extents = Eigen::Vector3d::Ones();
  std::vector<Eigen::Vector3f> surface;  // object frame, metres
};

// The view's background (every pixel off its mask), colour and depth, replaced by the source's
// background resized to the view's crop, its depth shifted so that the mean of its readings there
// equals the mean of the instance's. Where the source shows its own instance, the view keeps its
// background. A view without readings on the instance, or a source without any on its background
// there, is left as it is.
void swap_background(BankView& view, const BankView& source);

void write_view(const BankView& view, const std::string& path);
BankView read_view(const std::string& path);
// The view's pose alone, from the file's header.
core::Pose read_view_pose(const std::string& path);
void write_bank_instance(const BankInstance& instance, const std::string& path);
BankInstance read_bank_instance(const std::string& path);

// The image rectangle (clamped to the image) holding every search cube the margin allows for an
// instance of `extents` at `pose`: the projection of the sphere that bounds them all. Empty when
// that sphere is not wholly in front of the camera or misses the image.
cv::Rect bank_crop(const core::Intrinsics& intrinsics, const core::Pose& pose,
                   const Eigen::Vector3d& extents, const BankSettings& settings);

// Renders view `index` of one instance: a pure function of (settings, the instance, index).
// `distractors` are the meshes the scene may draw from.
BankView render_view(const BankSettings& settings, const InstanceRecord& record,
                     const core::Mesh& mesh, const std::vector<const core::Mesh*>& distractors,
                     int index, render::Renderer& renderer);

// Renders the bank into `dir` with `workers` threads, or completes one made with the same
// settings: instance and view files already there and readable are kept. A folder holding a
// bank of other settings is an Error and is left as it is. progress counts views.
void make_bank(const BankSettings& settings, const std::string& dir, int workers,
               const Progress& progress = {});

// A complete bank, opened for reading: bank.json and every instance file are read and every
// view file checked to exist.
class FrameBank {
 public:
  explicit FrameBank(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const nlohmann::json& settings() const { return settings_; }
  const std::string& hash() const { return hash_; }
  const std::string& category() const { return category_; }
  const core::Intrinsics& intrinsics() const { return intrinsics_; }
  int views() const { return views_; }
  double max_prior_jitter() const { return max_prior_jitter_; }
  double max_cube_factor() const { return max_cube_factor_; }
  const std::vector<BankInstance>& instances() const { return instances_; }
  std::vector<int> instances_of(Split split) const;  // indices into instances()
  BankView view(int instance, int index) const;      // read and validated
  core::Pose view_pose(int instance, int index) const;

 private:
  std::string dir_;
  nlohmann::json settings_;
  std::string hash_, category_;
  core::Intrinsics intrinsics_;
  int views_ = 0;
  double max_prior_jitter_ = 0, max_cube_factor_ = 0;
  std::vector<BankInstance> instances_;
};

// How pairs are formed from a bank's views.
struct BankPairSettings {
  Split split = Split::kTrain;
  FrameSettings frame{.point_noise = 0.003};
  ColourJitter colour;
  double prior_jitter = 0.05;                     // prior = GT + U(+-jitter) per axis, metres
  double prior_rotation = std::numbers::pi / 10;  // prior turned by Euler U(+-max) per axis
  // Share of frames whose background (every pixel off the instance's mask), colour and depth, is
  // replaced by that of another random view of the split, its depth shifted so that its mean
  // equals the instance's: the released loader's swap, so the network cannot lean on the table.
  double background_swap = 0;
  // The second view's line of sight (camera centre seen from the object's centre, object frame)
  // lies at most this far from the first's, radians; a view with no other that close pairs with
  // its nearest. pi: any two views, as the released loader. Our tracker matches keypoints over a
  // keyframe chain, so it needs them consistent over small view changes only.
  double max_view_change = std::numbers::pi;
  int max_attempts = 50;
};

// Pairs of two distinct random views of one random instance of the split. Pair i of a seed is a
// pure function of (bank, settings, seed, i). The settings must fit the bank: the same category
// is the caller's to check; a prior jitter or cube factor beyond the bank's margin is an Error.
class BankPairs {
 public:
  BankPairs(const FrameBank& bank, const BankPairSettings& settings);
  core::TrainingPair make(uint64_t seed, int64_t index) const;

 private:
  std::optional<core::PreparedFrame> prepare(BankView view, const BankInstance& instance,
                                             std::mt19937_64& rng) const;
  std::vector<std::vector<std::vector<int>>> view_partners() const;
  int second_view(int instance, int first, std::mt19937_64& rng) const;

  const FrameBank& bank_;
  BankPairSettings settings_;
  std::vector<int> instances_;
  // [instance][view]: the views a pair may take second, when max_view_change limits them.
  std::vector<std::vector<std::vector<int>>> partners_;
};

}  // namespace sixpack::data
