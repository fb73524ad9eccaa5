// Every shipped config parses against its schema: evaluation configs (configs/eval*.yaml) against
// `sixpack eval`'s, the rest against `sixpack train`'s; the eval config's tracker keys reach the
// tracker and the instance counts reach the sequence generator.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/config.h"
#include "data/categories.h"
#include "eval/eval_config.h"
#include "eval/tracker.h"
#include "train/train_config.h"

namespace sixpack::eval {
namespace {

TEST(ShippedConfigs, EveryOneParsesAgainstItsSchema) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator("configs")) {
    if (entry.path().extension() != ".yaml") continue;
    const bool evaluation = entry.path().filename().string().starts_with("eval");
    const core::ConfigSchema& schema = evaluation ? eval_schema() : train::train_schema();
    EXPECT_NO_THROW(core::Config::load(schema, entry.path().string())) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 12);  // 6 categories, demo, smoke, no-anchor and 3 evaluations
}

TEST(EvalConfig, TrackerKeysReachTheTrackerAndDefaultToItsDefaults) {
  const TrackerOptions defaults;
  const TrackerOptions plain = tracker_options(core::Config::defaults(eval_schema()));
  EXPECT_EQ(plain.candidate_search, defaults.candidate_search);
  EXPECT_EQ(plain.init_rounds, defaults.init_rounds);
  EXPECT_EQ(plain.max_step_translation, defaults.max_step_translation);
  EXPECT_EQ(plain.max_step_rotation, defaults.max_step_rotation);
  EXPECT_EQ(plain.keyframe_degrees, defaults.keyframe_degrees);
  EXPECT_EQ(plain.stratified, defaults.stratified);
  EXPECT_EQ(plain.num_points, defaults.num_points);
  EXPECT_EQ(plain.measurement_gain, defaults.measurement_gain);
  EXPECT_EQ(plain.velocity_gain, defaults.velocity_gain);
  // Every key set to a value of its own, none a default, so no two keys can be swapped unseen.
  const TrackerOptions set = tracker_options(core::Config::defaults(
      eval_schema(),
      {"tracker.candidate_search=true", "tracker.init_rounds=3",
       "tracker.max_step_translation=0.03", "tracker.max_step_rotation=0.2",
       "tracker.keyframe_degrees=5", "tracker.stratified=false", "tracker.num_points=700",
       "tracker.measurement_gain=0.4", "tracker.velocity_gain=0.3"}));
  EXPECT_TRUE(set.candidate_search);
  EXPECT_EQ(set.init_rounds, 3);
  EXPECT_EQ(set.max_step_translation, 0.03);
  EXPECT_EQ(set.max_step_rotation, 0.2);
  EXPECT_EQ(set.keyframe_degrees, 5.0);
  EXPECT_FALSE(set.stratified);
  EXPECT_EQ(set.num_points, 700);
  EXPECT_EQ(set.measurement_gain, 0.4);
  EXPECT_EQ(set.velocity_gain, 0.3);
}

TEST(EvalConfig, EachCategoryGetsItsOwnCubeTurnAndSymmetry) {
  const core::Config config = core::Config::defaults(
      eval_schema(), {"tracker.cube_turn.bottle=0", "tracker.cube_turn.mug=0.25"});
  TrackerOptions base;
  base.temporal = false;  // a method's own options pass through
  for (const auto& category : data::categories()) {
    const TrackerOptions o = with_category(base, config, category);
    EXPECT_FALSE(o.temporal);
    EXPECT_EQ(o.symmetric, category.symmetric) << category.name;
    const double expected = category.name == "bottle" ? 0.0 : category.name == "mug" ? 0.25 : 1.0;
    EXPECT_EQ(o.cube_turn, expected) << category.name;
  }
  EXPECT_EQ(
      describe_categories(config),
      "; bottle: search cube turn 0 (1: the paper); mug: search cube turn 0.25 (1: the paper)");
  EXPECT_EQ(describe_categories(core::Config::defaults(eval_schema())), "");
}

TEST(EvalConfig, FilmedInstanceCountsReachTheSequencesAndDefaultToTheGenerators) {
  const data::SplitCounts defaults = data::InstanceSource{}.counts;
  const data::SequenceSettings plain = sequence_settings(core::Config::defaults(eval_schema()));
  EXPECT_EQ(plain.instances.counts.test, defaults.test);
  EXPECT_EQ(plain.instances.counts.val, defaults.val);
  EXPECT_EQ(plain.instances.counts.train, defaults.train);
  const data::SequenceSettings set = sequence_settings(core::Config::defaults(
      eval_schema(), {"sequences.instances.val=9", "sequences.instances.test=5"}));
  EXPECT_EQ(set.instances.counts.val, 9);
  EXPECT_EQ(set.instances.counts.test, 5);
  EXPECT_EQ(set.instances.counts.train, defaults.train);
}

}  // namespace
}  // namespace sixpack::eval
