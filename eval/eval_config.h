#pragma once
// The schema of `sixpack eval` configs (configs/eval*.yaml).
#include "core/config.h"
#include "data/sequences.h"

namespace sixpack::eval {

const core::ConfigSchema& eval_schema();

// The held-out benchmark sequences the config asks for.
data::SequenceSettings sequence_settings(const core::Config& config);

}  // namespace sixpack::eval
