#include "eval/model_loader.h"

#include "core/errors.h"
#include "train/checkpoint.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace sixpack::eval {

LoadedModel load_model(const std::string& path) {
  const train::ModelFiles files = train::model_files(path);
  const core::Config config = train::load_run_config(files.run_dir);
  LoadedModel model;
  model.source = files.weights;
  model.category = config.get_string("data.category");
  model.settings = train::frame_settings(config);
  model.settings.point_noise = 0.0;
  model.net = std::make_unique<models::SixPackNet<float>>(train::net_config(config), 0);
  train::load_weights(files.weights, model.net->parameters());
  return model;
}

}  // namespace sixpack::eval
