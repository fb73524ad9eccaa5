// Every shipped config parses against its schema: evaluation configs (configs/eval*.yaml) against
// `sixpack eval`'s, the rest against `sixpack train`'s.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/config.h"
#include "eval/eval_config.h"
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

}  // namespace
}  // namespace sixpack::eval
