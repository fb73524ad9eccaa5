// The sixpack command as a user meets it: bad configs exit 2 with a message naming the file, line
// and key, and write nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io.h"
#include "tests/testing/temp_dir.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& args) {
  const std::string command = std::string(SIXPACK_EXE) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  Outcome o;
  std::array<char, 4096> buffer{};
  while (pipe && std::fgets(buffer.data(), buffer.size(), pipe)) o.output += buffer.data();
  const int status = pipe ? ::pclose(pipe) : -1;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

class CliTest : public sixpack::testing::TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    std::string path = this->path(name);
    sixpack::core::write_text_atomic(path, text);
    return path;
  }
};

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

}  // namespace
