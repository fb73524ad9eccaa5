#include "data/sequence_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <span>
#include <sstream>

#include "core/errors.h"
#include "core/finite.h"
#include "core/io.h"
#include "core/json.h"
#include "core/limits.h"
#include "core/text.h"
#include "data/categories.h"
#include "data/limits.h"
#include "render/frame_io.h"

namespace sixpack::data {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 5> kFrameFiles = {"color.png", "depth.png", "mask.png",
                                                    "meta.txt", "pose.json"};
constexpr std::array<const char*, 2> kRgbdFiles = {"color.png", "depth.png"};

// Bit depth and colour type from the IHDR chunk, which the PNG format puts first: enough to
// validate hundreds of frames without decoding them.
struct PngHeader {
  int width = 0, height = 0, bit_depth = 0, colour_type = 0;
};

PngHeader read_png_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 26> b{};
  in.read(reinterpret_cast<char*>(b.data()), b.size());
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  core::check(in.gcount() == static_cast<std::streamsize>(b.size()) &&
                  std::equal(kSignature, kSignature + 8, b.begin()) &&
                  std::string(b.begin() + 12, b.begin() + 16) == "IHDR",
              "{}: not a PNG file", path);
  const auto be32 = [&](int at) {
    return static_cast<int>((b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3]);
  };
  return {be32(16), be32(20), b[24], b[25]};
}

void check_png(const std::string& path, int bit_depth, int colour_type, const char* what,
               const core::Intrinsics& k) {
  static const std::map<int, std::string> kTypes = {
      {0, "grey"}, {2, "RGB"}, {3, "palette"}, {4, "grey+alpha"}, {6, "RGBA"}};
  const PngHeader h = read_png_header(path);
  const auto type_name = [](int c) {
    return kTypes.count(c) ? kTypes.at(c) : fmt::format("type {}", c);
  };
  core::check(h.bit_depth == bit_depth && h.colour_type == colour_type,
              "{}: {} must be a {}-bit {} PNG, got {}-bit {}", path, what, bit_depth,
              type_name(colour_type), h.bit_depth, type_name(h.colour_type));
  core::check(h.width == k.width && h.height == k.height,
              "{}: image is {}x{}, intrinsics.txt says {}x{}", path, h.width, h.height, k.width,
              k.height);
}

int parse_int(const std::string& token, const std::string& where) {
  int value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  core::check(error == std::errc() && end == token.data() + token.size(),
              "{}: '{}' is not an integer", where, token);
  return value;
}

}  // namespace

std::vector<InstanceInfo> parse_meta(const std::string& text, const std::string& path) {
  std::istringstream lines(text);
  std::vector<InstanceInfo> out;
  std::string line;
  for (int line_no = 1; std::getline(lines, line); ++line_no) {
    const std::vector<std::string> tokens = core::split_words(line);
    if (tokens.empty()) continue;
    const std::string where = fmt::format("{}:{}", path, line_no);
    core::check(tokens.size() == 3,
                "{}: expected 'instance_id category_id instance_name', got '{}'", where, line);
    InstanceInfo info{parse_int(tokens[0], where), parse_int(tokens[1], where), tokens[2], ""};
    try {
      category_by_id(info.category_id);
    } catch (const core::Error& e) {
      core::fail("{}: {}", where, e.what());
    }
    for (const auto& seen : out)
      core::check(seen.instance_id != info.instance_id, "{}: instance id {} listed twice", where,
                  info.instance_id);
    out.push_back(info);
  }
  core::check(!out.empty(), "{}: no instances listed", path);
  return out;
}

namespace {

std::vector<double> numbers(const json& value, size_t count, const std::string& where) {
  core::check(value.is_array() && value.size() == count, "{}: expected an array of {} numbers",
              where, count);
  std::vector<double> out;
  for (const auto& v : value) {
    core::check(v.is_number(), "{}: expected an array of {} numbers", where, count);
    out.push_back(v.get<double>());
  }
  return out;
}

InstanceAnnotation parse_annotation(const json& entry, const std::string& where) {
  core::check(entry.is_object() && entry.contains("instance_id") &&
                  entry["instance_id"].is_number_integer(),
              "{}: missing integer 'instance_id'", where);
  InstanceAnnotation a;
  a.instance_id = entry["instance_id"].get<int>();
  const std::string here = fmt::format("{} instance {}", where, a.instance_id);
  const std::vector<double> m = numbers(entry.value("pose", json()), 16, here + " 'pose'");
  const Eigen::Matrix4d matrix =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m.data());
  core::check(matrix.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) &&
                  (matrix.topLeftCorner<3, 3>().transpose() * matrix.topLeftCorner<3, 3>())
                      .isApprox(Eigen::Matrix3d::Identity(), 1e-6) &&
                  matrix.topLeftCorner<3, 3>().determinant() > 0,
              "{} 'pose': not a rigid transform", here);
  a.pose = core::Pose::from_matrix(matrix);
  core::check_in_scene(a.pose.t, here + " 'pose' translation");
  const std::vector<double> e = numbers(entry.value("extents", json()), 3, here + " 'extents'");
  a.extents = Eigen::Vector3d(e[0], e[1], e[2]);
  core::check(a.extents.minCoeff() > 0, "{} 'extents': must be positive", here);
  core::check_in_scene(a.extents, here + " 'extents'");
  return a;
}

}  // namespace

std::vector<InstanceAnnotation> parse_pose_json(const std::string& text, const std::string& path,
                                                const std::vector<InstanceInfo>& instances) {
  const json root = core::parse_json(text, path);
  core::check(root.is_object() && root.contains("instances") && root["instances"].is_array(),
              "{}: expected an object with an 'instances' array", path);
  std::map<int, InstanceAnnotation> by_id;
  for (const auto& entry : root["instances"]) {
    InstanceAnnotation a = parse_annotation(entry, path);
    core::check(by_id.emplace(a.instance_id, a).second, "{}: instance {} listed twice", path,
                a.instance_id);
  }
  std::vector<InstanceAnnotation> out;
  for (const auto& info : instances) {
    const auto it = by_id.find(info.instance_id);
    core::check(it != by_id.end(), "{}: no pose for instance {} of the meta file", path,
                info.instance_id);
    out.push_back(it->second);
  }
  core::check(by_id.size() == instances.size(), "{}: {} poses for {} instances of the meta file",
              path, by_id.size(), instances.size());
  return out;
}

namespace {

// Frame count after checking that 0..N-1 each have every file of `suffixes`; N is one past the
// highest-numbered frame with any of them, other files are ignored.
int count_frames(const std::string& dir, std::span<const char* const> suffixes) {
  static const std::regex kName(R"((\d{4,})_(.+))");
  std::map<int, std::set<std::string>> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, kName)) continue;
    const auto wanted = [&](const char* suffix) { return m.str(2) == suffix; };
    if (!std::any_of(suffixes.begin(), suffixes.end(), wanted)) continue;
    const std::string number = m.str(1);
    int index = 0;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), index);
    core::check(error == std::errc() && index < limits::kSequenceFrames,
                "{}: frame number {} is beyond the {} frames a sequence may have",
                entry.path().string(), number, limits::kSequenceFrames);
    files[index].insert(m[2]);
  }
  core::check(!files.empty(), "{}: no frames (expected 0000_{}, ...)", dir, suffixes.front());
  const int n = files.rbegin()->first + 1;
  for (int i = 0; i < n; ++i) {
    const auto it = files.find(i);
    core::check(it != files.end(), "{}: frame {} missing (frames must be numbered 0..{})",
                frame_path(dir, i, "*"), i, n - 1);
    for (const char* suffix : suffixes)
      core::check(it->second.count(suffix) > 0, "{}: missing", frame_path(dir, i, suffix));
  }
  return n;
}

void check_rgbd_pngs(const std::string& dir, int i, const core::Intrinsics& k) {
  check_png(frame_path(dir, i, "color.png"), 8, 2, "colour", k);
  check_png(frame_path(dir, i, "depth.png"), 16, 0, "depth", k);
}

SequenceFrame read_rgbd(const std::string& dir, int index) {
  SequenceFrame f;
  f.index = index;
  f.rgb = render::load_color_png(frame_path(dir, index, "color.png"));
  f.depth = render::load_depth_png(frame_path(dir, index, "depth.png"));
  return f;
}

bool same_instances(const std::vector<InstanceInfo>& a, const std::vector<InstanceInfo>& b) {
  const auto key = [](const std::vector<InstanceInfo>& v) {
    std::set<std::tuple<int, int, std::string>> s;
    for (const auto& i : v) s.insert({i.instance_id, i.category_id, i.name});
    return s;
  };
  return key(a) == key(b);
}

// Reads scene.json at `path`: returns its fps (else `fps`) and sets the mesh paths of `instances`,
// relative to the scene folder `dir`.
double read_scene_json(const std::string& path, const std::string& dir, double fps,
                       std::vector<InstanceInfo>& instances) {
  const json scene = core::read_json(path);
  core::check(scene.is_object(), "{}: expected an object with 'fps' and 'instances', got {}", path,
              scene.type_name());
  if (scene.contains("fps")) {
    const json& given = scene["fps"];
    fps = given.is_number() ? given.get<double>() : 0.0;
    core::check(std::isfinite(fps) && fps > 0, "{}: 'fps': expected a positive number, got {}",
                path, given.is_primitive() ? given.dump() : given.type_name());
  }
  const json entries = scene.value("instances", json::array());
  core::check(entries.is_array(), "{}: 'instances': expected an array, got {}", path,
              entries.type_name());
  for (size_t i = 0; i < entries.size(); ++i) {
    const json& entry = entries[i];
    const std::string where = fmt::format("{}: instances[{}]", path, i);
    core::check(entry.is_object() && entry.contains("instance_id") &&
                    entry["instance_id"].is_number_integer() && entry.contains("mesh") &&
                    entry["mesh"].is_string(),
                "{}: expected an object with an integer 'instance_id' and a string 'mesh'", where);
    const int id = entry["instance_id"].get<int>();
    const auto it = std::find_if(instances.begin(), instances.end(),
                                 [id](const InstanceInfo& info) { return info.instance_id == id; });
    core::check(it != instances.end(), "{}: instance {} is not in the meta files", where, id);
    const fs::path mesh = fs::path(dir) / entry["mesh"].get<std::string>();
    core::check(fs::is_regular_file(mesh), "{}: mesh of instance {} not found: {}", where, id,
                mesh.string());
    it->mesh_path = fs::absolute(mesh).lexically_normal().string();
  }
  return fps;
}

}  // namespace

std::string frame_path(const std::string& dir, int index, const std::string& suffix) {
  return (fs::path(dir) / fmt::format("{:04d}_{}", index, suffix)).string();
}

std::string format_pose_json(const std::vector<InstanceAnnotation>& annotations) {
  json list = json::array();
  for (const auto& a : annotations) {
    const Eigen::Matrix4d m = a.pose.matrix();
    std::vector<double> pose;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) pose.push_back(m(r, c));
    list.push_back({{"instance_id", a.instance_id},
                    {"pose", pose},
                    {"extents", {a.extents.x(), a.extents.y(), a.extents.z()}}});
  }
  return json{{"instances", list}}.dump(1) + "\n";
}

std::string format_meta(const std::vector<InstanceInfo>& instances) {
  std::string out;
  for (const auto& i : instances)
    out += fmt::format("{} {} {}\n", i.instance_id, i.category_id, i.name);
  return out;
}

SequenceReader::SequenceReader(const std::string& dir) : dir_(dir) {
  core::check(fs::is_directory(dir), "{}: not a directory", dir);
  intrinsics_ = core::load_intrinsics((fs::path(dir) / "intrinsics.txt").string());
  const int n = count_frames(dir, kFrameFiles);
  for (int i = 0; i < n; ++i) {
    check_rgbd_pngs(dir, i, intrinsics_);
    check_png(frame_path(dir, i, "mask.png"), 8, 0, "mask", intrinsics_);
    const std::string meta_path = frame_path(dir, i, "meta.txt");
    std::vector<InstanceInfo> meta = parse_meta(core::read_text(meta_path), meta_path);
    if (i == 0) instances_ = meta;
    core::check(same_instances(meta, instances_), "{}: instances differ from those of frame 0 ({})",
                meta_path, frame_path(dir, 0, "meta.txt"));
    const std::string pose_path = frame_path(dir, i, "pose.json");
    annotations_.push_back(parse_pose_json(core::read_text(pose_path, core::limits::kJsonBytes),
                                           pose_path, instances_));
  }

  const fs::path scene_json = fs::path(dir) / "scene.json";
  if (fs::exists(scene_json)) fps_ = read_scene_json(scene_json.string(), dir, fps_, instances_);
}

const std::vector<InstanceAnnotation>& SequenceReader::annotations(int index) const {
  core::check(index >= 0 && index < size(), "{}: frame {} out of range 0..{}", dir_, index,
              size() - 1);
  return annotations_[static_cast<size_t>(index)];
}

SequenceFrame SequenceReader::frame(int index) const {
  const auto& instances = annotations(index);
  SequenceFrame f = read_rgbd(dir_, index);
  f.instances = instances;
  f.mask = render::load_mask_png(frame_path(dir_, index, "mask.png"));
  f.mask.setTo(0, f.mask == 255);
  return f;
}

RgbdReader::RgbdReader(const std::string& dir) : dir_(dir) {
  core::check(fs::is_directory(dir), "{}: not a directory", dir);
  intrinsics_ = core::load_intrinsics((fs::path(dir) / "intrinsics.txt").string());
  size_ = count_frames(dir, kRgbdFiles);
  for (int i = 0; i < size_; ++i) check_rgbd_pngs(dir, i, intrinsics_);
}

SequenceFrame RgbdReader::frame(int index) const {
  core::check(index >= 0 && index < size_, "{}: frame {} out of range 0..{}", dir_, index,
              size_ - 1);
  return read_rgbd(dir_, index);
}

std::vector<std::string> list_sequences(const std::string& root) {
  core::check(fs::is_directory(root), "{}: not a directory", root);
  std::vector<std::pair<std::string, std::string>> scenes;  // (zero-padded number, path)
  static const std::regex kDigits(R"(\d+)");
  for (const auto& entry : fs::directory_iterator(root)) {
    if (!entry.is_directory() || !fs::exists(entry.path() / "intrinsics.txt")) continue;
    const std::string name = entry.path().filename().string();
    std::smatch m;
    const std::string number = std::regex_search(name, m, kDigits) ? m.str() : "";
    scenes.push_back({fmt::format("{:0>20}|{}", number, name), entry.path().string()});
  }
  core::check(!scenes.empty(), "{}: no scene folders (with an intrinsics.txt)", root);
  std::sort(scenes.begin(), scenes.end());
  std::vector<std::string> out;
  out.reserve(scenes.size());
  for (const auto& s : scenes) out.push_back(s.second);
  return out;
}

}  // namespace sixpack::data
