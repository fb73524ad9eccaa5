#pragma once
// `sixpack train`: one model per category from a validated config, on the CPU.
//
// Run directory runs/NAME/: config.yaml (resolved), metrics.jsonl (a line per logged step and per
// validation), checkpoints/step_N.safetensors (weights, Adam state, step, data cursor, config
// hash), best.safetensors (lowest validation score), latest (name of the newest checkpoint),
// loss.svg. Resuming continues bit-identically: pair i is a pure function of (seed, i) and every
// op is deterministic, so the data cursor and the optimiser state are all the state there is.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/frame.h"
#include "data/frame_bank.h"

namespace sixpack::train {

struct TrainResult {
  std::string run_dir;
  int64_t steps = 0;           // completed steps
  double first_loss = 0;       // mean total loss of the first logged window
  double last_loss = 0;        // ... and of the last
  double best_validation = 0;  // lowest validation score
  double seconds = 0;          // wall time of this invocation
  double pairs_per_second = 0;
  double data_wait_fraction = 0;  // share of wall time the trainer waited for pairs
};

struct TrainOptions {
  std::string resume_dir;  // non-empty: continue the run in this directory
  bool quiet = false;      // no progress output on stderr
  // Stop after this many steps of this invocation (0: run to schedule.steps); for tests that
  // simulate an interrupted run.
  int64_t stop_after = 0;
};

// The run folder is locked for the call (core::DirectoryLock): a second training of the same run
// is an error naming it. Every check is made before the first write, so a run that fails to start
// or to resume leaves its folder as it was (a new one is removed again). A folder whose run
// stopped before its first checkpoint is refused, fresh or resumed; temporary files of killed
// processes are removed.
TrainResult train(const core::Config& config, const TrainOptions& options);

// An Error naming `run_dir` unless it holds a run with a checkpoint to resume.
void check_resumable(const std::string& run_dir);

// The fixed validation set: schedule.val_pairs pairs of the held-out val instances, from their own
// seed stream (schedule.val_seed); from the frame bank of data.bank when the config has one.
std::vector<core::TrainingPair> validation_pairs(const core::Config& config);
std::vector<core::TrainingPair> validation_pairs(
    const core::Config& config, const std::shared_ptr<const data::FrameBank>& bank);

// Loads a trained model's config from its run directory (config.yaml there).
core::Config load_run_config(const std::string& run_dir);

}  // namespace sixpack::train
