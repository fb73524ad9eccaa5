#include "tests/cli/cli_testing.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <vector>

#include "core/io.h"

namespace sixpack::testing {

namespace fs = std::filesystem;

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

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), dir).string()] = core::read_text(entry.path().string());
  }
  return files;
}

std::string CliTest::write(const std::string& name, const std::string& text) {
  std::string file = path(name);
  core::write_text_atomic(file, text);
  return file;
}

void TrackTest::record(bool with_annotations, int category_id) {
  const std::string k =
      write("rec/intrinsics.txt", "# fx fy cx cy width height\n150 150 80 60 160 120\n");
  for (int i = 0; i < kFrames; ++i) {
    const fs::path tmp = dir / fmt::format("render_{}", i);
    const Outcome o = run(fmt::format(
        "render --mesh tests/data/data/cube.obj --pose '1 0 0 0 1 0 0 0 1 | {} -0.5 3.5' "
        "--intrinsics {} --out {}",
        -0.5 + 0.01 * i, k, tmp.string()));
    ASSERT_EQ(o.exit_code, 0) << o.output;
    std::vector<std::string> kept = {"color.png", "depth.png"};
    if (with_annotations) kept.emplace_back("mask.png");
    for (const auto& suffix : kept)
      fs::rename(tmp / ("0000_" + suffix), dir / "rec" / fmt::format("{:04d}_{}", i, suffix));
    if (!with_annotations) continue;
    write(fmt::format("rec/{:04d}_meta.txt", i), fmt::format("1 {} cube\n", category_id));
    write(fmt::format("rec/{:04d}_pose.json", i),
          fmt::format(R"({{"instances": [{{"instance_id": 1, "pose": [1, 0, 0, {}, 0, 1, 0, 0,
            0, 0, 1, 4, 0, 0, 0, 1], "extents": [1, 1, 1]}}]}})",
                      0.01 * i));
  }
}

Outcome TrackTest::track(const std::string& more) {
  return run("track --checkpoint models/pretrained/mug_cut --sequence " + path("rec") +
             " --threads 1 " + more);
}

}  // namespace sixpack::testing
