#pragma once
// Pose files: one track's poses, a line per frame, as `sixpack track` prints them, `sixpack eval`
// writes them (poses/<method folder>/scene_<n>_<instance id>.txt) and `sixpack score` reads them:
//
//   0 1 0 0 0 1 0 0 0 1 | 0.02 -0.05 0.6
//   1 lost
//
// The frame index, then "lost" or the pose, camera from object (x_cam = R x_obj + t): R row-major,
// then t in metres (the '|' may be left out). Every frame of the sequence, 0..N-1, once and in
// order; "lost" (the tracker gave no pose) counts as a failed frame. Blank lines and lines that
// start with '#' are skipped. A rotation is scored as written, not projected onto SO(3), and the
// writer gives each number in the shortest form that reads back as the same double, so scoring a
// written file gives the numbers of the poses it was written from.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/se3.h"

namespace sixpack::eval {

// One scored frame of a track: its index in the sequence and the tracker's pose (nullopt: lost).
struct FramePose {
  int frame = 0;
  std::optional<core::Pose> pose;
};

// A track's frames in order. A pose file holds every frame; the dropped-frames run of `sixpack
// eval` scores only the frames it kept.
using TrackPoses = std::vector<FramePose>;

// The file's text; `poses` must be frames 0..N-1. A pose the metrics would not score (a
// non-finite entry) is written "lost", as it counts.
std::string format_poses(const TrackPoses& poses);

// The poses of `text`, the file `path`, for a sequence of `frames` frames. A fault is a core::Error
// naming path:line: a frame missing, repeated or out of order, one beyond the sequence, a line
// that is neither "lost" nor 12 finite numbers, a matrix that is not a rotation; a file that ends
// early names its last line.
TrackPoses parse_poses(const std::string& text, const std::string& path, int frames);
TrackPoses read_poses(const std::string& path, int frames);

// The folder of a method's pose files: its name with each run of characters other than letters,
// digits, '-' and '.' made one '_' ("ours w/o temporal": ours_w_o_temporal).
std::string method_folder(const std::string& method);
// "scene_<scene>_<instance id>.txt"; scene is 1-based, the report's scene column.
std::string pose_file_name(int scene, int instance_id);
// (scene, instance id) of a pose file's name; nullopt when it is not one.
std::optional<std::pair<int, int>> parse_pose_file_name(const std::string& name);

}  // namespace sixpack::eval
