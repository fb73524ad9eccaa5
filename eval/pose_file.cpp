#include "eval/pose_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

#include "core/errors.h"
#include "core/io.h"
#include "eval/metrics.h"

namespace sixpack::eval {
namespace {

// The frame index that starts a line; a core::Error naming `where` when it is not one.
int frame_index(const std::string& token, const std::string& where) {
  const bool digits =
      !token.empty() && token.size() <= 9 &&
      std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
  core::check(digits,
              "{}: '{}' is not a frame index (a line is the frame, then \"lost\" or 12 numbers)",
              where, token);
  return std::stoi(token);
}

// The pose of a line after its frame index: 12 finite numbers, R row-major then t.
core::Pose line_pose(std::string rest, const std::string& where) {
  std::replace(rest.begin(), rest.end(), '|', ' ');
  const std::vector<double> v = core::parse_numbers(rest, where);
  core::check(v.size() == 12,
              "{}: expected \"lost\" or 12 numbers (R row-major | t), got {} numbers", where,
              v.size());
  for (const double x : v) core::check(std::isfinite(x), "{}: a non-finite number ({})", where, x);
  core::Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = v[static_cast<size_t>(3 * r + c)];
    p.t(r) = v[static_cast<size_t>(9 + r)];
  }
  core::check_rotation(p.R, where);
  return p;
}

void check_frame(int frame, int expected, int frames, const std::string& where) {
  core::check(frame < frames, "{}: frame {}, but the sequence has {} frames (0..{})", where, frame,
              frames, frames - 1);
  core::check(frame == expected,
              "{}: frame {} where frame {} was expected (a file lists every frame once, in order)",
              where, frame, expected);
}

}  // namespace

std::string format_poses(const TrackPoses& poses) {
  std::string text;
  for (size_t i = 0; i < poses.size(); ++i) {
    const FramePose& p = poses[i];
    core::check(p.frame == static_cast<int>(i),
                "pose file: frame {} in place {}: a file lists every frame once, in order", p.frame,
                i);
    text +=
        fmt::format("{} {}\n", p.frame, usable_pose(p.pose) ? core::format_pose(*p.pose) : "lost");
  }
  return text;
}

TrackPoses parse_poses(const std::string& text, const std::string& path, int frames) {
  TrackPoses poses;
  std::istringstream in(text);
  std::string line;
  int number = 0, last = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream fields(line);
    std::string token;
    if (!(fields >> token) || token[0] == '#') continue;
    const std::string where = fmt::format("{}:{}", path, number);
    const int frame = frame_index(token, where);
    check_frame(frame, static_cast<int>(poses.size()), frames, where);
    std::string rest;
    std::getline(fields, rest);
    std::istringstream word(rest);
    std::string first, more;
    const bool lost = word >> first && first == "lost" && !(word >> more);
    poses.push_back({frame, lost ? std::nullopt : std::optional(line_pose(rest, where))});
    last = number;
  }
  core::check(!poses.empty(), "{}: no pose lines; the sequence has {} frames", path, frames);
  core::check(static_cast<int>(poses.size()) == frames,
              "{}:{}: the file ends at frame {}, but the sequence has {} frames (0..{})", path,
              last, poses.size() - 1, frames, frames - 1);
  return poses;
}

TrackPoses read_poses(const std::string& path, int frames) {
  return parse_poses(core::read_text(path), path, frames);
}

std::string method_folder(const std::string& method) {
  static const std::regex kOther(R"([^A-Za-z0-9.\-]+)");
  const std::string folder = std::regex_replace(method, kOther, "_");
  const auto first = folder.find_first_not_of('_');
  core::check(first != std::string::npos, "method \"{}\": its name needs a letter or digit",
              method);
  return folder.substr(first, folder.find_last_not_of('_') + 1 - first);
}

std::string pose_file_name(int scene, int instance_id) {
  return fmt::format("scene_{}_{}.txt", scene, instance_id);
}

std::optional<std::pair<int, int>> parse_pose_file_name(const std::string& name) {
  static const std::regex kName(R"(scene_([1-9]\d{0,8})_([1-9]\d{0,8})\.txt)");
  std::smatch m;
  if (!std::regex_match(name, m, kName)) return std::nullopt;
  return std::pair{std::stoi(m.str(1)), std::stoi(m.str(2))};
}

}  // namespace sixpack::eval
