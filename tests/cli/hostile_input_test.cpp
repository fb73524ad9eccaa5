// The sixpack command given what a hostile user would give it: every bad input is one clear error
// (exit 1, or 2 for a config) naming the file, key or line, and nothing that existed before is
// written or changed. Four kinds: inputs that crashed or hung, inputs taken silently, commands
// that lost or mixed a run's data, and messages that named nothing.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "core/io.h"
#include "core/run_dir.h"
#include "core/safetensors.h"
#include "tests/cli/cli_testing.h"

namespace {

namespace fs = std::filesystem;
using sixpack::testing::CliTest;
using sixpack::testing::Outcome;
using sixpack::testing::run;
using sixpack::testing::snapshot;
using sixpack::testing::TrackTest;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kPose = "--pose '1 0 0 0 1 0 0 0 1 | 0 0 4'";

// A two-step training of configs/smoke.yaml (a second or so) into ROOT/NAME, checkpointed.
std::string train_tiny(const std::string& root, const std::string& name) {
  const Outcome o =
      run(fmt::format("train configs/smoke.yaml run.root={} run.name={} schedule.steps=2 "
                      "schedule.checkpoint_every=2 schedule.val_every=2 schedule.val_pairs=1 "
                      "data.instances.train=1 --quiet --threads 1",
                      root, name));
  EXPECT_EQ(o.exit_code, 0) << o.output;
  return root + "/" + name;
}

// A one-scene, two-frame evaluation of the published mug with ours alone (a second or so).
Outcome eval_tiny(const std::string& root, const std::string& more = "") {
  return run(fmt::format(
      "eval configs/eval.yaml run.root={0} sequences.root={0}/sequences sequences.scenes=1 "
      "sequences.frames=2 sequences.width=64 sequences.height=48 "
      "models.mug=models/pretrained/mug_cut methods.icp=false methods.no_anchor=false "
      "methods.ours_no_temporal=false methods.ours_centre_anchor=false robustness.seeds=0 "
      "robustness.drop_fraction=0 report.sample_frames=0 report.solo_frames=0 report.resamples=0 "
      "threads=1 {1}",
      root, more));
}

// The published mug model with `change` applied to its weights file, as DIR/NAME.
std::string edited_model(const fs::path& dir, const std::string& name,
                         const std::function<void(sixpack::core::SafetensorsFile&)>& change) {
  const fs::path model = dir / name;
  fs::create_directories(model);
  fs::copy_file("models/pretrained/mug_cut/config.yaml", model / "config.yaml");
  auto weights = sixpack::core::load_safetensors("models/pretrained/mug_cut/weights.safetensors");
  change(weights);
  sixpack::core::save_safetensors((model / "weights.safetensors").string(), weights);
  return model.string();
}

// The pid of a process that has ended.
int dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

// ---- Inputs that crashed or hung -----------------------------------------------------------

TEST_F(CliTest, LongScalarsAndAliasBombsAreConfigErrorsNotCrashes) {
  const std::string long_seed = write("long.yaml", "seed: " + std::string(50000, '1') + "\n");
  Outcome o = run("train " + long_seed + " --print-config");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr(long_seed + ":1:7: seed: expected a scalar of at most 4096"));
  o = run("train configs/smoke.yaml seed=" + std::string(60000, '1') + " --print-config");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("(60005 characters)': seed: expected a scalar of at most 4096"));
  o = run("train configs/smoke.yaml " + std::string(60000, 'k') + "=1 --print-config");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("expected a key of at most 4096 characters, got 60000"));

  std::string laughs = "+k0: &k0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i < 6; ++i)
    laughs += fmt::format(
        "+k{0}: &k{0} [*k{1}, *k{1}, *k{1}, *k{1}, *k{1}, *k{1}, *k{1}, *k{1}, "
        "*k{1}, *k{1}]\n",
        i, i - 1);
  const std::string file = write("bomb.yaml", laughs);
  o = run("train " + file + " --print-config");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr(file + ":"));
  EXPECT_THAT(o.output, HasSubstr(": expected at most 100000 YAML nodes with aliases expanded"));
}

TEST_F(CliTest, MeshDeclaringMoreThanItHoldsIsRefusedBeforeLoading) {
  const std::string ply =
      write("bomb.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1000000000\n"
            "property list uchar int vertex_indices\nend_header\n" +
                std::string(32, '\0'));
  const Outcome o = run("render --mesh " + ply + " " + kPose + " --out " + path("out"));
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(ply + ": declares 1000000000 vertices, more than the"));
  EXPECT_FALSE(fs::exists(path("out")));
}

// ---- Inputs taken silently -----------------------------------------------------------------

TEST_F(TrackTest, NonFiniteWeightsAreRefusedNamingTheTensor) {
  record(false);
  const std::string model = edited_model(
      dir, "nan_model", [](auto& weights) { weights.f32.begin()->second.data()[3] = NAN; });
  const Outcome o = run("track --checkpoint " + model + " --sequence " + path("rec") + " " +
                        kStart + " --out " + path("poses.txt"));
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output,
              HasSubstr(model + "/weights.safetensors: tensor 'model.attention.fc1.bias': "
                                "element 3: expected a finite number, got nan"));
  EXPECT_FALSE(fs::exists(path("poses.txt")));
  const Outcome evaluated = eval_tiny(path("eval"), "models.mug=" + model);
  EXPECT_EQ(evaluated.exit_code, 1) << evaluated.output;
  EXPECT_THAT(evaluated.output, HasSubstr("expected a finite number, got nan"));
}

TEST_F(CliTest, CheckpointMetadataIsCheckedBeforeAnythingIsWritten) {
  const std::string run_dir = train_tiny(path("runs"), "r");
  const std::string checkpoint = run_dir + "/checkpoints/step_2.safetensors";
  auto file = sixpack::core::load_safetensors(checkpoint);
  for (const auto& [key, value, named] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"step", "-4", "__metadata__ 'step' is '-4', expected a whole number >= 0"},
           {"step", "99999999999999999999", "__metadata__ 'step' is '99999999999999999999'"},
           {"best_validation", "lots", "__metadata__ 'best_validation' is 'lots'"}}) {
    auto edited = file;
    edited.metadata[key] = value;
    sixpack::core::save_safetensors(checkpoint, edited);
    const auto before = snapshot(run_dir);
    const Outcome o = run("train --resume " + run_dir + " --quiet");
    EXPECT_EQ(o.exit_code, 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr(checkpoint + ": " + named));
    EXPECT_EQ(snapshot(run_dir), before);
  }
}

TEST_F(CliTest, ConfigMustBeOneYamlDocumentInAFile) {
  Outcome o = run("train " + dir.string() + " --print-config");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr(dir.string() + ": is a directory, expected a file"));
  const std::string two = write("two.yaml", "seed: 3\n---\nseed: 4\n");
  o = run("train " + two + " --print-config");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr(two + ":3:1: (root): expected one YAML document, got more"));
}

TEST_F(CliTest, EmptyRunNameWouldWriteIntoTheRootAndIsRefused) {
  const std::string root = path("runs");
  Outcome o = run("train configs/smoke.yaml run.root=" + root + " run.name= --quiet");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr("run.name: expected a folder name under " + root));
  o = eval_tiny(root, "run.name=..");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr("run.name: expected a folder name under " + root));
  EXPECT_FALSE(fs::exists(root));
}

TEST_F(CliTest, IntrinsicsPosesAndMaterialsAreCheckedWhole) {
  const auto render = [&](const std::string& args) {
    return run("render --mesh tests/data/data/cube.obj " + args + " --out " + path("out"));
  };
  const std::string nan_k = write("nan.txt", "150 150 nan 60 160 120\n");
  const std::string wide_k = write("wide.txt", "150 150 80 60 160.5 120\n");
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {std::string(kPose) + " --intrinsics " + nan_k,
            nan_k + ": cx: expected a finite number, got nan"},
           {std::string(kPose) + " --intrinsics " + wide_k,
            wide_k + ": width must be a whole number of pixels"},
           {"--pose '1 0 0 0 0 1 0 0 0 0 1 4 0 0 1 1'",
            "--pose: the bottom row of a 4x4 pose must be 0 0 0 1, got 0 0 1 1"},
           {"--pose '1 0 0 0 1 0 0 0 1 | 0 0 1e30'", "beyond the 65.535 m a depth image can see"},
           {std::string(kPose) + " --backdrop nan",
            "--backdrop: expected a number in [0, 65.535]"}}) {
    const Outcome o = render(args);
    EXPECT_NE(o.exit_code, 0) << args;
    EXPECT_THAT(o.output, HasSubstr(named)) << args;
  }
  const std::string obj =
      write("no_mtl.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Outcome o = run("render --mesh " + obj + " " + kPose + " --out " + path("out"));
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(obj + ":1: its material file 'gone.mtl' is missing"));
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(TrackTest, BoxesAndOptionsBeyondReasonAreRefused) {
  record(false);
  Outcome o = track("--init-pose '1 0 0 0 1 0 0 0 1 | 0 0 4' --extents '1e30 1 1'");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output,
              HasSubstr("--extents \"1e30 1 1\": (1e+30, 1, 1) m is beyond the 65.535 m"));
  o = track(std::string(kStart) + " --velocity-gain nan");
  EXPECT_NE(o.exit_code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("--velocity-gain: expected a number in [0, 1], got nan"));
}

// ---- Commands that lost or mixed a run's data ----------------------------------------------

TEST_F(CliTest, FailedResumeLeavesTheRunAsItWas) {
  const std::string run_dir = train_tiny(path("runs"), "r");
  const auto before = snapshot(run_dir);
  // The override after --resume is an override, not a config file; it changes the config.
  const Outcome o = run("train --resume " + run_dir + " schedule.steps=60 --quiet");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr("the checkpoint was trained with config"));
  EXPECT_EQ(snapshot(run_dir), before);
  const Outcome resumed = run("train --resume " + run_dir + " --quiet");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

TEST_F(CliTest, SecondWriterOfARunIsRefused) {
  const std::string run_dir = train_tiny(path("runs"), "r");
  fs::create_directories(path("runs/eval"));
  {
    const sixpack::core::DirectoryLock training(run_dir), evaluating(path("runs/eval"));
    const auto before = snapshot(path("runs"));
    Outcome o = run("train --resume " + run_dir + " --quiet");
    EXPECT_EQ(o.exit_code, 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr(run_dir + ": another sixpack process is writing here"));
    o = eval_tiny(path("runs"));
    EXPECT_EQ(o.exit_code, 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr(path("runs/eval") + ": another sixpack process is writing"));
    EXPECT_EQ(snapshot(path("runs")), before);
  }
}

TEST_F(CliTest, FailedEvalKeepsTheEarlierReport) {
  const Outcome first = eval_tiny(path("runs"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string out = path("runs/eval");
  const auto before = snapshot(out);
  const auto has = [&](const std::string& prefix) {
    return std::any_of(before.begin(), before.end(),
                       [&](const auto& file) { return file.first.starts_with(prefix); });
  };
  ASSERT_TRUE(has("report.md") && has("config.yaml") && has("poses/ours/scene_1_"));
  const Outcome failed = eval_tiny(path("runs"), "seed=2 models.mug=" + path("none"));
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_EQ(snapshot(out), before);
  const Outcome again = eval_tiny(path("runs"), "seed=2");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(sixpack::core::read_text(out + "/config.yaml"), HasSubstr("seed: 2"));
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp.")));
}

// Chosen over starting again: the folder may hold a diagnostic checkpoint worth keeping.
TEST_F(CliTest, RunStoppedBeforeItsFirstCheckpointIsRefusedFreshOrResumed) {
  const std::string run_dir = path("runs/smoke");
  write("runs/smoke/config.yaml", sixpack::core::read_text("configs/smoke.yaml"));
  write("runs/smoke/metrics.jsonl", "{\"step\": 2, \"total\": 1.5}\n");
  const auto before = snapshot(run_dir);
  Outcome o = run("train configs/smoke.yaml run.root=" + path("runs") + " --quiet");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(run_dir + ": a run was started here but stopped before its "
                                            "first checkpoint, so it cannot be resumed"));
  o = run("train --resume " + run_dir + " --quiet");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(run_dir + ": the run stopped before its first checkpoint"));
  EXPECT_EQ(snapshot(run_dir), before);
}

TEST_F(CliTest, DebrisOfKilledProcessesIsClearedOnResume) {
  const std::string run_dir = train_tiny(path("runs"), "r");
  const std::string metrics = sixpack::core::read_text(run_dir + "/metrics.jsonl");
  write("runs/r/metrics.jsonl", metrics + "{\"step\": \"two\"}\n[1]\n{\"step\": 2, \"tot");
  const int dead = dead_pid();
  const std::string stale =
      write(fmt::format("runs/r/checkpoints/step_4.safetensors.tmp.{}.123", dead), "half a file");
  const std::string live = write(fmt::format("runs/r/notes.txt.tmp.{}.1", ::getpid()), "mine");
  const Outcome o = run("train --resume " + run_dir + " --quiet");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));  // its process still runs
  EXPECT_EQ(sixpack::core::read_text(run_dir + "/metrics.jsonl"), metrics);
}

// ---- Messages that named nothing -----------------------------------------------------------

TEST_F(TrackTest, StrayFilesAndMissingFoldersAreNamed) {
  record(false);
  fs::copy_file(path("rec/0000_color.png"), path("rec/99999999999_color.png"));
  Outcome o = track(kStart);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(path("rec/99999999999_color.png") + ": frame number"));
  o = run("track --checkpoint models/pretrained/mug_cut --sequence " + path("none") + " " + kStart);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(path("none") + ": no such folder (--sequence)"));
}

TEST_F(TrackTest, BadSceneJsonIsNamedWithItsKey) {
  record(true);
  write("rec/scene.json", R"({"fps": 30, "instances": {"instance_id": 1}})");
  const Outcome o = track("");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output,
              HasSubstr(path("rec/scene.json") + ": 'instances': expected an array, got object"));
}

TEST_F(TrackTest, WeightsOfAnotherDtypeAreNamed) {
  record(false);
  const std::string model = edited_model(dir, "f64_model", [](auto& weights) {
    const auto& [name, value] = *weights.f32.begin();
    sixpack::core::Tensor<double> wide(value.shape());
    for (int64_t i = 0; i < value.numel(); ++i) wide.data()[i] = value.data()[i];
    weights.f64.emplace(name, wide);
    weights.f32.erase(name);
  });
  const Outcome o =
      run("track --checkpoint " + model + " --sequence " + path("rec") + " " + kStart);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr("tensor 'model.attention.fc1.bias' is F64, but weights are F32"));
}

}  // namespace
