#pragma once
// Checkpoints of a training run, in safetensors: weights as "model.<name>" (F32), optimiser state
// as "optim.<key>", and in __metadata__ the step, the data cursor (index of the next training
// pair: the whole data RNG state, since pair i is a pure function of (seed, i)), the best
// validation score and the config hash. Weights-only files (best.safetensors, pretrained models)
// hold just the "model.*" entries and the metadata.
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>

#include "autograd/parameters.h"
#include "core/config.h"

namespace sixpack::train {

struct RunState {
  int64_t step = 0;  // completed optimiser steps
  double best_validation = std::numeric_limits<double>::infinity();
};

using OptimizerState = std::map<std::string, core::Tensor<float>>;

// checkpoints/step_N.safetensors, then `latest`, then prunes to the newest
// schedule.keep_checkpoints.
void save_checkpoint(const std::string& run_dir, const RunState& state,
                     const autograd::ParameterStore<float>& params, const OptimizerState& optimizer,
                     const core::Config& config);
void save_weights(const std::string& path, const RunState& state,
                  const autograd::ParameterStore<float>& params, const core::Config& config);
// checkpoints/diagnostic_step_N.safetensors: the weights as they were when training stopped.
void save_diagnostic(const std::string& run_dir, const RunState& state,
                     const autograd::ParameterStore<float>& params, const core::Config& config);

// The checkpoint `latest` points to; an Error naming the run if there is none.
std::string latest_checkpoint(const std::string& run_dir);

// A trained model's files, from a weights file or a folder: a run's best.safetensors, a model
// folder's weights.safetensors (models/pretrained/*), else the run's latest checkpoint. Its
// config.yaml (which records the network's sizes) must be in `run_dir`.
struct ModelFiles {
  std::string weights;
  std::string run_dir;
};
ModelFiles model_files(const std::string& path);

// Restores weights (every parameter must be present with its shape), hands the optimiser state to
// `restore_optimizer`, and returns the run state. The config hash must match the checkpoint's:
// resuming with another config is an error naming both hashes.
RunState load_checkpoint(const std::string& path, const core::Config& config,
                         autograd::ParameterStore<float>& params,
                         const std::function<void(const OptimizerState&)>& restore_optimizer);

// The step and best validation score in a checkpoint's metadata (e.g. load_weights'); an Error
// naming `path` if either is missing.
RunState run_state(const std::map<std::string, std::string>& metadata, const std::string& path);

// Weights only (any checkpoint or weights file), e.g. for tracking. Returns the metadata.
std::map<std::string, std::string> load_weights(const std::string& path,
                                                autograd::ParameterStore<float>& params);

// Whether the weights file at `path` holds the model parameter `name` (e.g. "fusion.col1.weight").
bool has_parameter(const std::string& path, const std::string& name);

}  // namespace sixpack::train
