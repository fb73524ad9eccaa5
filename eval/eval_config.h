#pragma once
// The schema of `sixpack eval` configs (configs/eval*.yaml).
#include <string>

#include "core/config.h"
#include "data/categories.h"
#include "data/sequences.h"
#include "eval/tracker.h"

namespace sixpack::eval {

const core::ConfigSchema& eval_schema();

// The held-out benchmark sequences the config asks for.
data::SequenceSettings sequence_settings(const core::Config& config);

// The tracker options of "ours" (tracker.*) shared by every category; `symmetric` and
// `cube_turn` are left at their defaults.
TrackerOptions tracker_options(const core::Config& config);
// `options` for one category: its symmetry and its tracker.cube_turn.<category>.
TrackerOptions with_category(TrackerOptions options, const core::Config& config,
                             const data::Category& category);
// The per-category settings that differ from the paper's, for the report ("" if none).
std::string describe_categories(const core::Config& config);

}  // namespace sixpack::eval
