#include "train/colour_cut.h"

#include <filesystem>

#include "autograd/variable.h"
#include "core/errors.h"
#include "models/sixpack_net.h"
#include "train/checkpoint.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace sixpack::train {

namespace {

using Net = models::SixPackNet<float>;

bool same_values(const autograd::Var<float>& a, const autograd::Var<float>& b) {
  return a.shape() == b.shape() && (a.value().array() == b.value().array()).all();
}

// Frames of `pairs` on which the two networks' outputs differ in any value.
int64_t differing_frames(const Net& full, const Net& cut,
                         const std::vector<core::TrainingPair>& pairs) {
  autograd::NoGradGuard no_grad;
  int64_t differing = 0;
  for (const core::TrainingPair& pair : pairs) {
    for (const core::PreparedFrame& frame : pair.frames) {
      const Net::Output a = full.forward(frame), b = cut.forward(frame);
      differing +=
          !(same_values(a.confidence, b.confidence) && same_values(a.keypoints, b.keypoints));
    }
  }
  return differing;
}

}  // namespace

ColourCut cut_colour(const std::string& model, const std::string& out_dir, int64_t pairs) {
  core::check(pairs > 0, "cut-colour: {} validation pairs; at least one is needed", pairs);
  const ModelFiles files = model_files(model);
  const std::string config_path = files.run_dir + "/config.yaml";
  const core::Config config = core::Config::load(train_schema(), config_path,
                                                 {"schedule.val_pairs=" + std::to_string(pairs)});
  core::check(config.get_bool("model.colour"), "{}: the model has no colour path to cut", model);
  const core::Config cut_config =
      core::Config::load(train_schema(), config_path, {"model.colour=false"});

  Net full(net_config(config), 0);
  const auto metadata = load_weights(files.weights, full.parameters());
  Net cut(net_config(cut_config), 0);
  cut.parameters().assign(full.parameters().values(), files.weights);  // all but the colour path
  const std::vector<core::TrainingPair> val = validation_pairs(config);
  ColourCut result{files.weights, 2 * static_cast<int64_t>(val.size()), out_dir};
  const int64_t differing = differing_frames(full, cut, val);
  core::check(differing == 0,
              "{}: the colour path changes the output on {} of {} validation frames, so the model "
              "uses colour; not cut",
              files.weights, differing, result.frames);

  const RunState state = run_state(metadata, files.weights);
  std::filesystem::create_directories(out_dir);
  save_weights(out_dir + "/weights.safetensors", state, cut.parameters(), cut_config);
  cut_config.save(out_dir + "/config.yaml");  // last: without it the folder is no model
  return result;
}

}  // namespace sixpack::train
