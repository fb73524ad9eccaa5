#pragma once
// `sixpack cut-colour`: a trained model without its colour path (models::NetConfig::colour), for a
// model whose first colour layer died in training (docs/architecture.md, "colour-blind models").
// Such a model ignores the RGB crop, so the RGB encoder is a third of its cost for nothing. The
// cut is written only if the model with and without the colour path give the same confidences and
// keypoints, to the last bit, on every frame of `pairs` validation pairs of its own config (its
// held-out val instances); otherwise it is an error naming the model and nothing is written.
#include <cstdint>
#include <string>

namespace sixpack::train {

struct ColourCut {
  std::string weights;  // the weights file read
  int64_t frames = 0;   // frames on which both networks were compared
  std::string out_dir;  // config.yaml (model.colour: false) and weights.safetensors
};

ColourCut cut_colour(const std::string& model, const std::string& out_dir, int64_t pairs);

}  // namespace sixpack::train
