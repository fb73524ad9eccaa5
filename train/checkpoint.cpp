#include "train/checkpoint.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string_view>

#include "core/errors.h"
#include "core/io.h"
#include "core/safetensors.h"

namespace sixpack::train {

namespace fs = std::filesystem;

namespace {
constexpr const char* kModelPrefix = "model.";
constexpr const char* kOptimPrefix = "optim.";
// `latest` holds one short relative path.
constexpr uint64_t kPointerBytes = 4096;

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

// N of a whole non-negative number written as text, or nullopt.
std::optional<int64_t> whole_number(std::string_view text) {
  int64_t n = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (error != std::errc() || end != text.data() + text.size() || n < 0) return std::nullopt;
  return n;
}

// N of a checkpoint's file name step_N.safetensors, or nullopt.
std::optional<int64_t> checkpoint_step(std::string_view name) {
  constexpr std::string_view kPrefix = "step_", kSuffix = ".safetensors";
  if (!name.starts_with(kPrefix) || !name.ends_with(kSuffix)) return std::nullopt;
  return whole_number(name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size()));
}

// step_N.safetensors files of the run, oldest first.
std::vector<std::pair<int64_t, fs::path>> step_checkpoints(const std::string& run_dir) {
  std::vector<std::pair<int64_t, fs::path>> found;
  for (const auto& entry : fs::directory_iterator(run_dir + "/checkpoints")) {
    if (const auto step = checkpoint_step(entry.path().filename().string()))
      found.emplace_back(*step, entry.path());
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
  const std::string prefix = kModelPrefix;
  const auto check_f32 = [&](const auto& tensors, const char* dtype) {
    for (const auto& [name, value] : tensors) {
      core::check(name.rfind(prefix, 0) != 0, "{}: tensor '{}' is {}, but weights are F32", path,
                  name, dtype);
    }
  };
  check_f32(file.f64, "F64");
  check_f32(file.i64, "I64");
  std::map<std::string, core::Tensor<float>> weights;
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
  std::string name = core::read_text(pointer, kPointerBytes);
  name.erase(name.find_last_not_of(" \n\r\t") + 1);
  const std::string_view folder = "checkpoints/";
  core::check(name.starts_with(folder) &&
                  checkpoint_step(std::string_view(name).substr(folder.size())).has_value(),
              "{}: expected 'checkpoints/step_N.safetensors', got '{}'", pointer, name);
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
  const std::string& step = metadata(metadata_of, "step", path);
  const std::string& best = metadata(metadata_of, "best_validation", path);
  RunState state;
  const auto steps = whole_number(step);
  core::check(steps.has_value(), "{}: __metadata__ 'step' is '{}', expected a whole number >= 0",
              path, step);
  state.step = *steps;
  // Infinity is the score before the first validation.
  const auto [end, error] =
      std::from_chars(best.data(), best.data() + best.size(), state.best_validation);
  core::check(error == std::errc() && end == best.data() + best.size() &&
                  !std::isnan(state.best_validation),
              "{}: __metadata__ 'best_validation' is '{}', expected a number", path, best);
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
