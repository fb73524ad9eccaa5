#include "train/checkpoint.h"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "core/errors.h"
#include "core/io.h"
#include "core/safetensors.h"

namespace sixpack::train {

namespace fs = std::filesystem;

namespace {
constexpr const char* kModelPrefix = "model.";
constexpr const char* kOptimPrefix = "optim.";

core::SafetensorsFile weights_file(const RunState& state,
                                   const autograd::ParameterStore<float>& params,
                                   const core::Config& config) {
  core::SafetensorsFile file;
  for (auto& [name, value] : params.values()) file.f32[kModelPrefix + name] = value;
  file.metadata["format"] = "sixpack-checkpoint-1";
  file.metadata["step"] = std::to_string(state.step);
  file.metadata["best_validation"] = fmt::format("{:.17g}", state.best_validation);
  file.metadata["config_hash"] = config.hash();
  file.metadata["category"] = config.get_string("data.category");
  file.metadata["anchor_grid"] = std::to_string(config.get_int("frame.anchor_grid"));
  return file;
}

// step_N.safetensors files of the run, oldest first.
std::vector<std::pair<int64_t, fs::path>> step_checkpoints(const std::string& run_dir) {
  static const std::regex kStepFile(R"(step_(\d+)\.safetensors)");
  std::vector<std::pair<int64_t, fs::path>> found;
  std::smatch m;
  for (const auto& entry : fs::directory_iterator(run_dir + "/checkpoints")) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, kStepFile)) found.emplace_back(std::stoll(m[1]), entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

const std::string& metadata(const std::map<std::string, std::string>& metadata,
                            const std::string& key, const std::string& path) {
  const auto it = metadata.find(key);
  core::check(it != metadata.end(), "{}: not a sixpack checkpoint (no '{}' in __metadata__)", path,
              key);
  return it->second;
}

void assign_weights(const core::SafetensorsFile& file, const std::string& path,
                    autograd::ParameterStore<float>& params) {
  std::map<std::string, core::Tensor<float>> weights;
  const std::string prefix = kModelPrefix;
  for (const auto& [name, value] : file.f32) {
    if (name.rfind(prefix, 0) == 0) weights[name.substr(prefix.size())] = value;
  }
  params.assign(weights, path, /*allow_extra=*/false);
}
}  // namespace

void save_weights(const std::string& path, const RunState& state,
                  const autograd::ParameterStore<float>& params, const core::Config& config) {
  core::save_safetensors(path, weights_file(state, params, config));
}

void save_checkpoint(const std::string& run_dir, const RunState& state,
                     const autograd::ParameterStore<float>& params, const OptimizerState& optimizer,
                     const core::Config& config) {
  core::SafetensorsFile file = weights_file(state, params, config);
  for (const auto& [key, value] : optimizer) file.f32[kOptimPrefix + key] = value;
  // The data cursor: training pairs consumed so far (pairs are a pure function of seed, index).
  file.i64["data.cursor"] = {state.step * config.get_int("optim.accumulate")};
  const std::string name = fmt::format("step_{}.safetensors", state.step);
  core::save_safetensors(run_dir + "/checkpoints/" + name, file);
  core::write_text_atomic(run_dir + "/latest", "checkpoints/" + name + "\n");
  auto all = step_checkpoints(run_dir);
  const auto keep = static_cast<size_t>(config.get_int("schedule.keep_checkpoints"));
  for (size_t i = 0; i + keep < all.size(); ++i) fs::remove(all[i].second);
}

void save_diagnostic(const std::string& run_dir, const RunState& state,
                     const autograd::ParameterStore<float>& params, const core::Config& config) {
  save_weights(fmt::format("{}/checkpoints/diagnostic_step_{}.safetensors", run_dir, state.step),
               state, params, config);
}

std::string latest_checkpoint(const std::string& run_dir) {
  const std::string pointer = run_dir + "/latest";
  core::check(fs::exists(pointer), "{}: no checkpoint to resume from ({} is missing)", run_dir,
              pointer);
  std::string name = core::read_text(pointer);
  name.erase(name.find_last_not_of(" \n\r\t") + 1);
  return run_dir + "/" + name;
}

RunState load_checkpoint(const std::string& path, const core::Config& config,
                         autograd::ParameterStore<float>& params,
                         const std::function<void(const OptimizerState&)>& restore_optimizer) {
  const core::SafetensorsFile file = core::load_safetensors(path);
  const std::string& hash = metadata(file.metadata, "config_hash", path);
  // The keys of the run's config.yaml only: keys added to the schema since take their defaults.
  core::check(hash == config.given_hash(),
              "{}: the checkpoint was trained with config {} but this config is {}; resume with "
              "the run's own config.yaml",
              path, hash, config.given_hash());
  assign_weights(file, path, params);
  OptimizerState optimizer;
  const std::string prefix = kOptimPrefix;
  for (const auto& [name, value] : file.f32) {
    if (name.rfind(prefix, 0) == 0) optimizer[name.substr(prefix.size())] = value;
  }
  restore_optimizer(optimizer);
  const RunState state = run_state(file.metadata, path);
  const auto cursor = file.i64.find("data.cursor");
  core::check(cursor != file.i64.end() && cursor->second.size() == 1 &&
                  cursor->second[0] == state.step * config.get_int("optim.accumulate"),
              "{}: data cursor missing or inconsistent with step {}", path, state.step);
  return state;
}

RunState run_state(const std::map<std::string, std::string>& metadata_of, const std::string& path) {
  RunState state;
  state.step = std::stoll(metadata(metadata_of, "step", path));
  state.best_validation = std::stod(metadata(metadata_of, "best_validation", path));
  return state;
}

ModelFiles model_files(const std::string& path) {
  core::check(fs::exists(path),
              "{}: no such model (expected a run or model folder, or .safetensors)", path);
  ModelFiles files{path, fs::path(path).parent_path().string()};
  if (fs::is_directory(path)) {
    files.run_dir = path;
    const std::string best = path + "/best.safetensors", model = path + "/weights.safetensors";
    files.weights = fs::exists(best) ? best : fs::exists(model) ? model : latest_checkpoint(path);
  }
  core::check(fs::exists(files.run_dir + "/config.yaml"),
              "{}: no config.yaml beside the weights; it records the network's sizes",
              files.run_dir);
  return files;
}

std::map<std::string, std::string> load_weights(const std::string& path,
                                                autograd::ParameterStore<float>& params) {
  const core::SafetensorsFile file = core::load_safetensors(path);
  metadata(file.metadata, "format", path);
  assign_weights(file, path, params);
  return file.metadata;
}

bool has_parameter(const std::string& path, const std::string& name) {
  return core::load_safetensors(path).f32.contains(kModelPrefix + name);
}

}  // namespace sixpack::train
