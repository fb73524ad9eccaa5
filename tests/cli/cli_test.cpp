// The sixpack command as a user meets it: bad configs exit 2 with a message naming the file, line
// and key, and write nothing; `track` reads a NOCS-layout scene or a plain RGB-D recording, and
// `score` scores pose files, its own or written by hand, against the scene's GT.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io.h"
#include "tests/cli/cli_testing.h"

namespace {

namespace fs = std::filesystem;
using sixpack::testing::CliTest;
using sixpack::testing::Outcome;
using sixpack::testing::run;
using sixpack::testing::TrackTest;

TEST_F(CliTest, UnknownKeyExitsTwoNamingFileLineAndKey) {
  const std::string path =
      write("bad.yaml", "run:\n  root: " + dir.string() + "\noptim:\n  lrr: 0.1\n");
  const Outcome o = run("train " + path);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find(path + ":4:3: optim.lrr:"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("optim.lr"), std::string::npos) << o.output;
  // Nothing may be written for a bad config: the folder holds the config alone.
  std::vector<std::string> written;
  for (const auto& entry : fs::directory_iterator(dir)) written.push_back(entry.path().filename());
  EXPECT_EQ(written, std::vector<std::string>{"bad.yaml"});
}

TEST_F(CliTest, DataBankMakesABankAndRefusesAFolderOfOtherSettings) {
  const std::string bank = path("bank");
  const std::string tiny = " data.instances.train=1 data.instances.val=1 bank.views=2";
  const Outcome made = run("data bank configs/smoke.yaml --out " + bank + tiny);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  EXPECT_NE(made.output.find("2 instances x 2 views of mug, 160x120"), std::string::npos)
      << made.output;
  const std::string meta = sixpack::core::read_text(bank + "/bank.json");
  const Outcome other = run("data bank configs/smoke.yaml --out " + bank + tiny + " bank.seed=2");
  EXPECT_EQ(other.exit_code, 1) << other.output;
  EXPECT_NE(other.output.find(bank + "/bank.json: the bank there was made with other settings"),
            std::string::npos)
      << other.output;
  EXPECT_EQ(sixpack::core::read_text(bank + "/bank.json"), meta);
  const Outcome wrong = run("train configs/smoke.yaml run.root=" + path("runs") +
                            " data.category=bowl data.bank=" + bank);
  EXPECT_EQ(wrong.exit_code, 1) << wrong.output;
  EXPECT_NE(wrong.output.find("the bank shows mug instances"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(path("runs")));  // a refused bank leaves no run folder behind
}

TEST_F(CliTest, WrongTypeExitsTwo) {
  const std::string path = write("bad.yaml", "schedule:\n  steps: many\n");
  const Outcome o = run("train " + path);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find(path + ":2:10: schedule.steps: expected"), std::string::npos) << o.output;
}

TEST_F(CliTest, UnknownOverrideExitsTwo) {
  const Outcome o = run("train configs/smoke.yaml train.lr=3e-4");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("override 'train.lr=3e-4'"), std::string::npos) << o.output;
}

TEST_F(CliTest, PrintConfigShowsResolvedOverride) {
  const Outcome o = run("train configs/smoke.yaml optim.lr=0.25 --print-config");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("lr: 0.25"), std::string::npos) << o.output;
}

TEST_F(CliTest, MissingMeshIsAnErrorNamingIt) {
  const Outcome o = run("render --mesh " + (dir / "nope.obj").string() +
                        " --pose '1 0 0 0 1 0 0 0 1 | 0 0 1' --out " + (dir / "out").string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("nope.obj"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliTest, SensitivityNamesAMissingCheckpoint) {
  const Outcome o = run("sensitivity --checkpoint " + (dir / "none.safetensors").string() +
                        " --sequences " + dir.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("none.safetensors"), std::string::npos) << o.output;
}

TEST_F(CliTest, CompareTablesTwoReportsAndNamesABadOne) {
  const std::string report =
      write("report.json",
            R"({"categories": ["mug"], "methods": [{"name": "ours", "tracks": [{"scene": 1,
      "instance_id": 6, "category": "mug", "frames": 4, "5deg5cm": 50.0, "frames_iou25": 4}]}]})");
  const Outcome same = run("compare " + report + " " + dir.string());
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("| mug | 5°5cm | 1 | 50.0 | 50.0 | +0.0 [+0.0, +0.0] | no |"),
            std::string::npos)
      << same.output;
  const std::string bad = write("bad.json", "[1, 2");
  const Outcome o = run("compare " + report + " " + bad);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find(bad + ": not valid JSON"), std::string::npos) << o.output;
}

TEST_F(TrackTest, RgbdRecordingTracksAsTheSameSceneInTheNocsLayout) {
  record(false);
  const Outcome plain = track(std::string(kStart) + " --out " + path("plain.txt"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(plain.output.find("tracked 3 frames at"), std::string::npos) << plain.output;
  const std::string poses = sixpack::core::read_text(path("plain.txt"));
  EXPECT_EQ(std::count(poses.begin(), poses.end(), '\n'), kFrames) << poses;
  EXPECT_EQ(poses.find("nan"), std::string::npos) << poses;

  record(true);  // the same images with their annotations: GT of frame 0 is the start given above
  const Outcome nocs = track("--out " + path("nocs.txt"));
  ASSERT_EQ(nocs.exit_code, 0) << nocs.output;
  EXPECT_EQ(sixpack::core::read_text(path("nocs.txt")), poses);
}

TEST_F(TrackTest, RgbdRecordingNeedsTheStartAndTheBox) {
  record(false);
  for (const std::string& args :
       {std::string("--extents '1 1 1'"), std::string("--init-pose '1 0 0 0 1 0 0 0 1 | 0 0 4'"),
        std::string(kStart) + " --instance 1"}) {
    const Outcome o = track(args + " --out " + path("poses.txt"));
    EXPECT_EQ(o.exit_code, 1) << args;
    EXPECT_NE(o.output.find("rec: no 0000_meta.txt, so it is read as an RGB-D recording"),
              std::string::npos)
        << o.output;
    EXPECT_FALSE(fs::exists(path("poses.txt")));
  }
  const Outcome flat = track("--init-pose '1 0 0 0 1 0 0 0 1 | 0 0 4' --extents '1 0 1'");
  EXPECT_EQ(flat.exit_code, 1);
  EXPECT_NE(flat.output.find("--extents \"1 0 1\": the sides must be positive"), std::string::npos)
      << flat.output;
}

TEST_F(TrackTest, NocsSceneNamesAnInstanceOfAnotherCategory) {
  record(true, 1);  // a bottle
  const Outcome o = track("");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("no instance of the model's category mug"), std::string::npos)
      << o.output;
  const Outcome named = track("--instance 1");
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_NE(named.output.find("instance 1 is a bottle; the model models/pretrained/mug_cut tracks "
                              "the mug category"),
            std::string::npos)
      << named.output;
}

// Pose files of the recorded cube (TrackTest::record): its GT, and the GT turned by 6° about x.
class ScoreTest : public TrackTest {
 protected:
  void write_poses(const std::string& folder, double degrees, int frames = kFrames) {
    const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
    std::string lines = "# frame, R row-major | t\n";
    for (int i = 0; i < frames; ++i)
      lines += fmt::format("{} 1 0 0 0 {} {} 0 {} {} | {} 0 4\n", i, c, -s, s, c, 0.01 * i);
    write(folder + "/scene_1_1.txt", lines);
  }
  Outcome score(const std::string& args) {
    return run("score --sequences " + dir.string() + " --resamples 50 " + args);
  }
};

TEST_F(ScoreTest, GtScoresFullMarksAndGtTurnedSixDegreesNone) {
  record(true);
  write_poses("gt", 0);
  write_poses("turned", 6);
  const Outcome o =
      score("--poses " + path("gt") + " --poses " + path("turned") + " --out " + path("report"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::string md = sixpack::core::read_text(path("report/report.md"));
  EXPECT_NE(md.find("| category | metric | gt | turned |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mug | 5°5cm (%) | 100.0 | 0.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mug | R_err all (°) | 0.0 | 6.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | mug | "), std::string::npos) << md;  // the track's row
  EXPECT_EQ(md.find("## Speed"), std::string::npos) << md;      // nothing was timed
  // The report pairs up with `sixpack compare`, track by track.
  const Outcome compared =
      run("compare " + path("report") + " " + path("report") + " --method gt --new-method turned");
  ASSERT_EQ(compared.exit_code, 0) << compared.output;
  EXPECT_NE(compared.output.find("| mug | 5°5cm | 1 | 100.0 | 0.0 | -100.0"), std::string::npos)
      << compared.output;
  // Without --out, report.md goes to stdout.
  const Outcome printed = score("--poses " + path("gt") + " --method mine");
  ASSERT_EQ(printed.exit_code, 0) << printed.output;
  EXPECT_NE(printed.output.find("| category | metric | mine |"), std::string::npos)
      << printed.output;
}

TEST_F(ScoreTest, ABadPoseFileIsNamedWithItsLineAndNothingIsWritten) {
  record(true);
  write_poses("gt", 0);
  write_poses("short", 0, kFrames - 1);
  const Outcome o =
      score("--poses " + path("gt") + " --poses " + path("short") + " --out " + path("report"));
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find(path("short/scene_1_1.txt") +
                          ":3: the file ends at frame 1, but the sequence has 3 frames (0..2)"),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(path("report")));
}

TEST_F(ScoreTest, WhatTrackWritesScores) {
  record(true);
  const Outcome tracked = track("--out " + path("poses/scene_1_1.txt"));
  ASSERT_EQ(tracked.exit_code, 0) << tracked.output;
  const Outcome o = score("--poses " + path("poses"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("| mug | 5°5cm (%) | "), std::string::npos) << o.output;
}

}  // namespace
