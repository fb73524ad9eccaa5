#pragma once
// The sixpack executable run as a user would, each test in a fresh folder.
#include <filesystem>
#include <map>
#include <string>

#include "tests/testing/temp_dir.h"

namespace sixpack::testing {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// `sixpack ARGS` through the shell.
Outcome run(const std::string& args);

// Every file under `dir` with its bytes, by path relative to it: what a failed command must leave
// as it was.
std::map<std::string, std::string> snapshot(const std::filesystem::path& dir);

class CliTest : public TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text);
};

// An RGB-D recording of the unit cube (tests/data/data/cube.obj) 4 m away, moving 1 cm a frame
// in x, rendered by `sixpack render` at 160x120; `with_annotations` adds the NOCS layout's masks
// (from the render), meta files naming it instance 1 of `category_id`, and its GT poses.
class TrackTest : public CliTest {
 protected:
  static constexpr int kFrames = 3;
  static constexpr const char* kStart = "--init-pose '1 0 0 0 1 0 0 0 1 | 0 0 4' --extents '1 1 1'";

  void record(bool with_annotations, int category_id = 6);
  // `sixpack track` of the recording with the published mug model.
  Outcome track(const std::string& more);
};

}  // namespace sixpack::testing
