// Training on configs/smoke.yaml: the loss goes down, and an interrupted run resumed from its
// checkpoint reproduces the uninterrupted run's metrics exactly.
#include "train/trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "core/errors.h"
#include "core/io.h"
#include "core/safetensors.h"
#include "data/frame_bank.h"
#include "data/pair_queue.h"
#include "tests/testing/error_of.h"
#include "tests/testing/temp_dir.h"
#include "train/checkpoint.h"
#include "train/train_config.h"

namespace sixpack::train {
namespace {

namespace fs = std::filesystem;

core::Config smoke(const std::string& root, const std::string& name,
                   std::vector<std::string> overrides = {}) {
  overrides.push_back("run.root=" + root);
  overrides.push_back("run.name=" + name);
  return core::Config::load(train_schema(), "configs/smoke.yaml", overrides);
}

// metrics.jsonl without the timing fields, which differ between runs.
std::vector<nlohmann::json> metrics(const std::string& run_dir) {
  std::istringstream in(core::read_text(run_dir + "/metrics.jsonl"));
  std::vector<nlohmann::json> lines;
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    j.erase("wall_s");
    j.erase("pairs_per_s");
    lines.push_back(j);
  }
  return lines;
}

// Compares the model tensors of the weights file `given` with those of the run's latest
// checkpoint: each one the run has must be equal. Returns {compared, absent from the run}.
std::pair<int, int> compare_model_tensors(const std::string& given, const std::string& run_dir) {
  const core::SafetensorsFile a = core::load_safetensors(given);
  const core::SafetensorsFile b = core::load_safetensors(latest_checkpoint(run_dir));
  int compared = 0, absent = 0;
  for (const auto& [name, tensor] : a.f32) {
    if (name.rfind("model.", 0) != 0) continue;
    const auto other = b.f32.find(name);
    if (other == b.f32.end()) {
      ++absent;
      continue;
    }
    EXPECT_TRUE(tensor.shape() == other->second.shape() &&
                std::equal(tensor.data(), tensor.data() + tensor.numel(), other->second.data()))
        << name;
    ++compared;
  }
  return {compared, absent};
}

class TrainerTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    root = dir.string();
  }
  std::string root;
};

TEST_F(TrainerTest, LossDecreasesOnSmokeConfig) {
  TrainOptions options;
  options.quiet = true;
  const TrainResult r =
      train(smoke(root, "loss",
                  {"schedule.steps=150", "schedule.log_every=30", "schedule.checkpoint_every=150"}),
            options);
  EXPECT_EQ(r.steps, 150);
  EXPECT_LT(r.last_loss, 0.9 * r.first_loss) << "first " << r.first_loss << " last " << r.last_loss;
  EXPECT_TRUE(fs::exists(r.run_dir + "/best.safetensors"));
  EXPECT_TRUE(fs::exists(r.run_dir + "/loss.svg"));
  EXPECT_TRUE(fs::exists(r.run_dir + "/config.yaml"));
}

TEST_F(TrainerTest, ResumeAfterInterruptionMatchesUninterruptedRun) {
  TrainOptions quiet;
  quiet.quiet = true;
  train(smoke(root, "whole"), quiet);

  // Interrupted after 6 steps: checkpoints exist at step 4 only, metrics were logged to step 6
  // (as after a kill -9 between checkpoints); resuming truncates to the checkpoint and replays.
  TrainOptions interrupted = quiet;
  interrupted.stop_after = 6;
  train(smoke(root, "split"), interrupted);
  TrainOptions resume = quiet;
  resume.resume_dir = root + "/split";
  const TrainResult r = train(load_run_config(root + "/split"), resume);
  EXPECT_EQ(r.steps, 20);

  const auto a = metrics(root + "/whole");
  const auto b = metrics(root + "/split");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "line " << i;
}

TEST_F(TrainerTest, DatasetFolderTrainsLikeLivePairs) {
  TrainOptions quiet;
  quiet.quiet = true;
  const std::vector<std::string> short_run = {"schedule.steps=4", "schedule.checkpoint_every=4"};
  train(smoke(root, "live", short_run), quiet);
  const core::Config config = smoke(root, "unused", short_run);
  data::make_dataset(pair_config(config, "train"), static_cast<uint64_t>(config.get_int("seed")), 8,
                     1, root + "/pairs");
  auto from_disk = short_run;
  from_disk.push_back("data.dataset=" + root + "/pairs");
  train(smoke(root, "disk", from_disk), quiet);
  EXPECT_EQ(metrics(root + "/live"), metrics(root + "/disk"));
}

// The error of training with `overrides` on a 2-pair folder made with the smoke config.
std::string refusal(const std::string& root, const std::string& override) {
  const core::Config config = smoke(root, "unused");
  data::make_dataset(pair_config(config, "train"), static_cast<uint64_t>(config.get_int("seed")), 2,
                     1, root + "/pairs");
  TrainOptions quiet;
  quiet.quiet = true;
  const auto run = smoke(root, "refused",
                         {"schedule.steps=4", "schedule.checkpoint_every=4",
                          "data.dataset=" + root + "/pairs", override});
  return testing::error_of([&] { train(run, quiet); });
}

TEST_F(TrainerTest, DatasetMadeWithOtherFrameSettingsIsRefused) {
  const std::string message = refusal(root, "frame.anchor_grid=1");
  EXPECT_NE(message.find(root + "/pairs: pair 0 has 27 anchors"), std::string::npos) << message;
  EXPECT_NE(message.find("frame.anchor_grid"), std::string::npos) << message;
}

TEST_F(TrainerTest, DatasetOfAnotherCategoryIsRefused) {
  const std::string message = refusal(root, "data.category=bowl");
  EXPECT_NE(message.find(root + "/pairs: pair 0 shows a mug"), std::string::npos) << message;
  EXPECT_NE(message.find("data.category bowl"), std::string::npos) << message;
}

// A 3-view bank of the smoke config's instances, made under root/bank.
std::string smoke_bank(const std::string& root) {
  const core::Config config = smoke(root, "unused", {"bank.views=3"});
  data::make_bank(bank_settings(config), root + "/bank", 1);
  return root + "/bank";
}

TEST_F(TrainerTest, TwoTrainingsFromOneBankAndSeedGiveTheSameWeights) {
  const std::string bank = smoke_bank(root);
  TrainOptions quiet;
  quiet.quiet = true;
  const std::vector<std::string> run = {"schedule.steps=4", "schedule.checkpoint_every=4",
                                        "data.bank=" + bank, "data.prior_jitter=0.05"};
  train(smoke(root, "a", run), quiet);
  train(smoke(root, "b", run), quiet);
  EXPECT_EQ(metrics(root + "/a"), metrics(root + "/b"));
  const auto [compared, absent] =
      compare_model_tensors(latest_checkpoint(root + "/a"), root + "/b");
  EXPECT_GT(compared, 0);
  EXPECT_EQ(absent, 0);
  auto other_seed = run;
  other_seed.push_back("seed=8");
  train(smoke(root, "c", other_seed), quiet);
  EXPECT_NE(metrics(root + "/a"), metrics(root + "/c"));
}

// Largest |a - b| over the model tensors of two runs' latest checkpoints.
float largest_weight_difference(const std::string& run_a, const std::string& run_b) {
  const core::SafetensorsFile a = core::load_safetensors(latest_checkpoint(run_a));
  const core::SafetensorsFile b = core::load_safetensors(latest_checkpoint(run_b));
  float largest = 0;
  for (const auto& [name, tensor] : a.f32) {
    if (name.rfind("model.", 0) != 0) continue;
    const core::Tensor<float>& other = b.f32.at(name);
    for (int64_t i = 0; i < tensor.numel(); ++i)
      largest = std::max(largest, std::abs(tensor.data()[i] - other.data()[i]));
  }
  return largest;
}

TEST_F(TrainerTest, ReplicasSumTheSameGradientsAndAreDeterministic) {
  TrainOptions quiet;
  quiet.quiet = true;
  const std::vector<std::string> run = {"schedule.steps=4", "schedule.checkpoint_every=4"};
  auto two = run;
  two.push_back("optim.replicas=2");
  train(smoke(root, "one", run), quiet);
  train(smoke(root, "two_a", two), quiet);
  train(smoke(root, "two_b", two), quiet);
  EXPECT_EQ(metrics(root + "/two_a"), metrics(root + "/two_b"));
  EXPECT_EQ(largest_weight_difference(root + "/two_a", root + "/two_b"), 0.0f);
  // Only the order of the gradients' sum differs from one copy's: the same step to rounding.
  const float difference = largest_weight_difference(root + "/one", root + "/two_a");
  EXPECT_LT(difference, 1e-4f);
  const auto first_loss = [&](const std::string& name) {
    return metrics(root + "/" + name)[0]["total"];
  };
  EXPECT_NEAR(first_loss("one").get<double>(), first_loss("two_a").get<double>(), 1e-6);
}

TEST_F(TrainerTest, BankOfAnotherCategoryOrResolutionIsRefused) {
  const std::string bank = smoke_bank(root);
  TrainOptions quiet;
  quiet.quiet = true;
  const auto refused = [&](const std::string& override) {
    return testing::error_of([&] {
      train(
          smoke(root, "refused",
                {"schedule.steps=4", "schedule.checkpoint_every=4", "data.bank=" + bank, override}),
          quiet);
    });
  };
  std::string message = refused("data.category=bowl");
  EXPECT_NE(message.find(bank + ": the bank shows mug instances"), std::string::npos) << message;
  message = refused("data.image.width=320");
  EXPECT_NE(message.find("rendered at 160x120"), std::string::npos) << message;
  message = refused("data.prior_jitter=0.1");
  EXPECT_NE(message.find("wider margin"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(root + "/refused/latest"));
}

TEST_F(TrainerTest, ResumeWithAnotherConfigIsRefused) {
  TrainOptions options;
  options.quiet = true;
  options.stop_after = 4;
  train(smoke(root, "run"), options);
  options.resume_dir = root + "/run";
  try {
    train(smoke(root, "run", {"optim.lr=0.5"}), options);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("was trained with config"), std::string::npos) << e.what();
  }
}

TEST_F(TrainerTest, NonFiniteLossStopsWithDiagnosticCheckpoint) {
  TrainOptions options;
  options.quiet = true;
  options.stop_after = 4;
  train(smoke(root, "diverge"), options);
  // A weight grown to the float limit (as in a divergence) in the checkpoint the run resumes
  // from: finite, so it loads, but the losses it gives overflow. A NaN weight would not load.
  const std::string checkpoint = latest_checkpoint(root + "/diverge");
  core::SafetensorsFile file = core::load_safetensors(checkpoint);
  file.f32.at("model.keypoint.fc2.bias")[0] = std::numeric_limits<float>::max();
  core::save_safetensors(checkpoint, file);
  options.resume_dir = root + "/diverge";
  try {
    train(load_run_config(root + "/diverge"), options);
    FAIL() << "expected the run to stop";
  } catch (const core::Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("is not finite at step 4"), std::string::npos) << message;
    EXPECT_NE(message.find("loss term '"), std::string::npos) << message;
  }
  EXPECT_TRUE(fs::exists(root + "/diverge/checkpoints/diagnostic_step_4.safetensors"));
}

TEST_F(TrainerTest, InitStartsFromTheGivenWeights) {
  // With a zero learning rate the run ends where it started: at the weights it was given.
  TrainOptions quiet;
  quiet.quiet = true;
  train(smoke(root, "first"), quiet);
  const std::string given = latest_checkpoint(root + "/first");
  train(smoke(root, "second", {"model.init=" + given, "optim.lr=0", "optim.schedule=constant"}),
        quiet);
  const auto [compared, missing_in_run] = compare_model_tensors(given, root + "/second");
  EXPECT_GT(compared, 10);
  EXPECT_EQ(missing_in_run, 0);
  // A missing file is an error naming it.
  const std::string missing = root + "/none.safetensors";
  const std::string message =
      testing::error_of([&] { train(smoke(root, "third", {"model.init=" + missing}), quiet); });
  EXPECT_NE(message.find(missing), std::string::npos) << message;
}

TEST_F(TrainerTest, ColourFreeRunStartsFromAColourModelWithoutItsColourPath) {
  // A model.colour=false run may start from a model with colour: it keeps every other tensor as
  // given (zero learning rate) and has none of the RGB encoder's or col1's.
  TrainOptions quiet;
  quiet.quiet = true;
  train(smoke(root, "colour"), quiet);
  const std::string given = latest_checkpoint(root + "/colour");
  train(
      smoke(root, "geometry",
            {"model.init=" + given, "model.colour=false", "optim.lr=0", "optim.schedule=constant"}),
      quiet);
  const auto [compared, absent] = compare_model_tensors(given, root + "/geometry");
  EXPECT_GT(compared, 10);
  const core::SafetensorsFile colour_model = core::load_safetensors(given);
  const auto colour_tensors =
      std::count_if(colour_model.f32.begin(), colour_model.f32.end(), [](const auto& entry) {
        return entry.first.starts_with("model.rgb.") ||
               entry.first.starts_with("model.fusion.col1.");
      });
  EXPECT_GT(colour_tensors, 2);
  EXPECT_EQ(absent, colour_tensors);  // exactly the colour path is left out
  const core::SafetensorsFile run = core::load_safetensors(latest_checkpoint(root + "/geometry"));
  for (const auto& [name, tensor] : run.f32) {
    EXPECT_EQ(name.find("rgb."), std::string::npos) << name;
    EXPECT_EQ(name.find("col1"), std::string::npos) << name;
  }
}

TEST_F(TrainerTest, ValidationSeedFixesTheValidationPairsAcrossSeeds) {
  // With a zero learning rate every run validates the same weights: runs of other seeds score
  // the same on the same validation seed, and differently on another.
  TrainOptions quiet;
  quiet.quiet = true;
  train(smoke(root, "first"), quiet);
  const std::string given = latest_checkpoint(root + "/first");
  const auto best_validation = [&](const std::string& name, int seed, int val_seed) {
    return train(smoke(root, name,
                       {"model.init=" + given, "optim.lr=0", "optim.schedule=constant",
                        "seed=" + std::to_string(seed),
                        "schedule.val_seed=" + std::to_string(val_seed)}),
                 quiet)
        .best_validation;
  };
  const double a = best_validation("a", 2, 7), b = best_validation("b", 3, 7);
  const double c = best_validation("c", 3, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(TrainerTest, StartingOverAnExistingRunIsRefused) {
  TrainOptions options;
  options.quiet = true;
  options.stop_after = 4;
  train(smoke(root, "run"), options);
  EXPECT_THROW(train(smoke(root, "run"), options), core::Error);
}

TEST(TrainConfig, FramingColourSlopeStillPairsAndCubeAxesReachTheirSettings) {
  const core::Config defaults = core::Config::defaults(train_schema(), {});
  EXPECT_DOUBLE_EQ(pair_config(defaults, "train").scene.look_jitter,
                   data::SceneSettings{}.look_jitter);
  EXPECT_EQ(net_config(defaults).colour_slope, 0.0);
  EXPECT_EQ(pair_config(defaults, "train").still_probability, 0.0);
  EXPECT_TRUE(frame_settings(defaults).cube_turns_with_prior);
  const core::Config set = core::Config::defaults(
      train_schema(), {"data.look_jitter=0.2", "model.colour_slope=0.01",
                       "data.still_probability=0.5", "frame.cube_axes=camera"});
  EXPECT_DOUBLE_EQ(pair_config(set, "val").scene.look_jitter, 0.2);
  EXPECT_DOUBLE_EQ(net_config(set).colour_slope, 0.01);
  EXPECT_DOUBLE_EQ(pair_config(set, "train").still_probability, 0.5);
  EXPECT_FALSE(frame_settings(set).cube_turns_with_prior);
  EXPECT_FALSE(pair_config(set, "train").frame.cube_turns_with_prior);
  // Validation pairs keep moving, so runs with and without still pairs score on the same set.
  EXPECT_EQ(pair_config(set, "val").still_probability, 0.0);
}

TEST(LearningRate, ConstantOrCosineFromLrToLrMin) {
  const auto lr = [](const std::vector<std::string>& overrides, int64_t step) {
    return scheduled_lr(core::Config::defaults(train_schema(), overrides), step, 101);
  };
  EXPECT_DOUBLE_EQ(lr({"optim.lr=0.001"}, 50), 0.001);
  const std::vector<std::string> cosine{"optim.lr=0.001", "optim.schedule=cosine",
                                        "optim.lr_min=0.0001"};
  EXPECT_DOUBLE_EQ(lr(cosine, 0), 0.001);
  EXPECT_NEAR(lr(cosine, 50), 0.00055, 1e-15);  // half way: the mean of the two
  EXPECT_NEAR(lr(cosine, 100), 0.0001, 1e-15);
  EXPECT_GT(lr(cosine, 25), lr(cosine, 26));
}

}  // namespace
}  // namespace sixpack::train
