#include "eval/model_loader.h"

#include <filesystem>

#include "core/errors.h"
#include "train/checkpoint.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace sixpack::eval {

namespace fs = std::filesystem;

LoadedModel load_model(const std::string& path) {
  core::check(fs::exists(path), "{}: no such model (expected a run directory or .safetensors)",
              path);
  std::string weights = path;
  std::string run_dir = fs::path(path).parent_path().string();
  if (fs::is_directory(path)) {
    run_dir = path;
    weights = fs::exists(path + "/best.safetensors") ? path + "/best.safetensors"
                                                     : train::latest_checkpoint(path);
  }
  core::check(fs::exists(run_dir + "/config.yaml"),
              "{}: no config.yaml beside the weights; it records the network's sizes", run_dir);
  const core::Config config = train::load_run_config(run_dir);
  LoadedModel model;
  model.source = weights;
  model.category = config.get_string("data.category");
  model.settings = train::frame_settings(config);
  model.settings.point_noise = 0.0;
  model.net = std::make_unique<models::SixPackNet<float>>(train::net_config(config), 0);
  train::load_weights(weights, model.net->parameters());
  return model;
}

}  // namespace sixpack::eval
