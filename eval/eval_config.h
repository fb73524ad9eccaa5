#pragma once
// The schema of `sixpack eval` configs (configs/eval*.yaml).
#include "core/config.h"
#include "data/sequences.h"
#include "eval/tracker.h"

namespace sixpack::eval {

const core::ConfigSchema& eval_schema();

// The held-out benchmark sequences the config asks for.
data::SequenceSettings sequence_settings(const core::Config& config);

// The tracker options of "ours" (tracker.*); the per-category `symmetric` flag is left unset.
TrackerOptions tracker_options(const core::Config& config);

}  // namespace sixpack::eval
