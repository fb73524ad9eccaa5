#pragma once
// Trained models for tracking: a run or model folder, or a weights file with the run's config.yaml
// beside it (train::model_files).
#include <memory>
#include <string>

#include "data/frame_preparation.h"
#include "models/sixpack_net.h"

namespace sixpack::eval {

struct LoadedModel {
  std::string source;  // the weights file read
  std::string category;
  data::FrameSettings settings;  // frame preparation the model was trained with (no point noise)
  std::unique_ptr<models::SixPackNet<float>> net;
};

LoadedModel load_model(const std::string& path);

}  // namespace sixpack::eval
