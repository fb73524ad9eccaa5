#include "eval/scoring.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <set>
#include <tuple>

#include "core/errors.h"
#include "data/categories.h"

namespace sixpack::eval {
namespace {

namespace fs = std::filesystem;

struct PoseFile {
  size_t scene = 0;     // index into the readers
  size_t instance = 0;  // index into the scene's instances
  std::string path;
};

size_t instance_index(const data::SequenceReader& reader, int instance_id, const std::string& path,
                      int scene) {
  std::vector<int> ids;
  for (size_t i = 0; i < reader.instances().size(); ++i) {
    if (reader.instances()[i].instance_id == instance_id) return i;
    ids.push_back(reader.instances()[i].instance_id);
  }
  core::fail("{}: scene {} ({}) has no instance {}; its instances are {}", path, scene,
             reader.dir(), instance_id, fmt::join(ids, ", "));
}

// The pose files of `dir`, ordered by scene and instance as the evaluation orders its tracks.
std::vector<PoseFile> pose_files(const std::string& dir,
                                 const std::vector<data::SequenceReader>& readers,
                                 const std::string& root) {
  core::check(fs::is_directory(dir), "{}: not a folder of pose files", dir);
  std::vector<PoseFile> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    core::check(!entry.is_directory(),
                "{}: a folder; --poses takes one method's folder of scene_<n>_<instance id>.txt "
                "files",
                path);
    const auto name = parse_pose_file_name(entry.path().filename().string());
    core::check(name.has_value(), "{}: not a pose file's name (scene_<n>_<instance id>.txt)", path);
    const auto [scene, instance_id] = *name;
    core::check(scene <= static_cast<int>(readers.size()), "{}: no scene {}: {} holds {} scenes",
                path, scene, root, readers.size());
    const auto s = static_cast<size_t>(scene - 1);
    files.push_back({s, instance_index(readers[s], instance_id, path, scene), path});
  }
  core::check(!files.empty(), "{}: no pose files (scene_<n>_<instance id>.txt)", dir);
  std::sort(files.begin(), files.end(), [](const PoseFile& a, const PoseFile& b) {
    return std::tie(a.scene, a.instance) < std::tie(b.scene, b.instance);
  });
  return files;
}

// The last component of a folder's path, whether or not it ends in a separator.
std::string folder_name(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

std::vector<std::string> method_names(const ScoreRequest& request) {
  core::check(!request.pose_dirs.empty(), "score: no folder of pose files given");
  core::check(request.methods.empty() || request.methods.size() == request.pose_dirs.size(),
              "score: {} --method names for {} --poses folders", request.methods.size(),
              request.pose_dirs.size());
  std::vector<std::string> names = request.methods;
  if (names.empty()) {
    for (const auto& dir : request.pose_dirs) names.push_back(folder_name(dir));
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    core::check(seen.insert(names[i]).second,
                "{}: method name \"{}\" is taken by an earlier folder; name each with --method",
                request.pose_dirs[i], names[i]);
  }
  return names;
}

MethodResult score_folder(const std::string& dir, const std::string& name,
                          const std::vector<data::SequenceReader>& readers,
                          const std::vector<std::vector<int64_t>>& pixels,
                          const ScoreRequest& request) {
  MethodResult m;
  m.name = name;
  for (const PoseFile& f : pose_files(dir, readers, request.sequences)) {
    const data::SequenceReader& reader = readers[f.scene];
    const int n =
        request.max_frames > 0 ? std::min(request.max_frames, reader.size()) : reader.size();
    add_track(m, reader, static_cast<int>(f.scene) + 1, f.instance, read_poses(f.path, n),
              pixels[f.scene][f.instance]);
  }
  return m;
}

}  // namespace

std::vector<int64_t> visible_pixels(const data::SequenceFrame& frame,
                                    const std::vector<data::InstanceInfo>& instances) {
  std::vector<int64_t> pixels;
  pixels.reserve(instances.size());
  for (const auto& info : instances)
    pixels.push_back(cv::countNonZero(frame.mask == info.instance_id));
  return pixels;
}

void add_track(MethodResult& method, const data::SequenceReader& reader, int scene, size_t instance,
               const TrackPoses& poses, int64_t start_pixels) {
  const data::InstanceInfo& info = reader.instances()[instance];
  const data::Category& category = data::category_by_id(info.category_id);
  MetricAccumulator metrics;
  for (const FramePose& p : poses) {
    const data::InstanceAnnotation& gt = reader.annotations(p.frame)[instance];
    metrics.add(FrameResult{p.pose, gt.pose, gt.extents, category.symmetric});
  }
  method.by_category[category.name].merge(metrics);
  const int64_t held = metrics.sequences().empty() ? 0 : held_frames(metrics.sequences()[0]);
  method.tracks.push_back(
      {scene, info.instance_id, category.name, metrics.summary(), held, start_pixels});
  method.frames += static_cast<int64_t>(poses.size());
}

EvalResults score_pose_files(const ScoreRequest& request) {
  const std::vector<std::string> names = method_names(request);
  std::vector<data::SequenceReader> readers;
  std::vector<std::vector<int64_t>> pixels;
  for (const auto& dir : data::list_sequences(request.sequences)) {
    readers.emplace_back(dir);
    pixels.push_back(visible_pixels(readers.back().frame(0), readers.back().instances()));
  }
  EvalResults results;
  for (size_t i = 0; i < names.size(); ++i) {
    results.methods.push_back(
        score_folder(request.pose_dirs[i], names[i], readers, pixels, request));
  }
  for (const auto& category : data::categories()) {
    const auto scored = [&](const MethodResult& m) { return m.by_category.count(category.name); };
    if (std::any_of(results.methods.begin(), results.methods.end(), scored))
      results.categories.push_back(category.name);
  }
  results.sequences = static_cast<int>(readers.size());
  results.intervals = request.intervals;
  results.from_pose_files = true;
  return results;
}

}  // namespace sixpack::eval
