#pragma once
// Test sequences in the NOCS REAL275 layout (ours from data/sequences, or a converted REAL275):
//
//   <scene>/intrinsics.txt          "fx fy cx cy width height" (core::load_intrinsics)
//   <scene>/NNNN_color.png          8-bit RGB
//   <scene>/NNNN_depth.png          16-bit grey, millimetres (0 = missing)
//   <scene>/NNNN_mask.png           8-bit grey, instance ids (0 or 255 = background)
//   <scene>/NNNN_meta.txt           one line per instance: "instance_id category_id instance_name"
//   <scene>/NNNN_pose.json          {"instances": [{"instance_id": 1, "pose": [16 numbers,
//   row-major
//                                    4x4 camera from object], "extents": [x, y, z]}, ...]}
//   <scene>/scene.json (optional)   {"fps": 30, "instances": [{"instance_id": 1, "mesh":
//                                    "meshes/x.obj"}]}: meshes relative to the scene folder
//
// Frames are numbered 0000..N-1 without gaps; every instance appears in every frame.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/se3.h"

namespace sixpack::data {

struct InstanceInfo {
  int instance_id = 0;  // as in the mask
  int category_id = 0;  // NOCS id 1..6 (data/categories.h)
  std::string name;
  std::string mesh_path;  // absolute, or empty when the scene ships no meshes
};

struct InstanceAnnotation {
  int instance_id = 0;
  core::Pose pose;                                    // camera from object
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // tight box, object frame, metres
};

struct SequenceFrame {
  int index = 0;
  cv::Mat rgb;    // CV_8UC3 RGB
  cv::Mat depth;  // CV_32FC1 metres, 0 = missing
  cv::Mat mask;   // CV_8UC1 instance ids, 0 = background (NOCS's 255 is mapped to 0)
  std::vector<InstanceAnnotation> instances;  // in the order of SequenceReader::instances()
};

// File names of frame `index` in `dir`, e.g. frame_path(dir, 3, "depth.png") = dir/0003_depth.png.
std::string frame_path(const std::string& dir, int index, const std::string& suffix);

// JSON text of one frame's annotations and the meta.txt lines; the writer's half of the layout.
std::string format_pose_json(const std::vector<InstanceAnnotation>& annotations);
std::string format_meta(const std::vector<InstanceInfo>& instances);

// The text parsers behind SequenceReader: a meta.txt's instances, and one pose.json's annotations
// in the order of `instances` (each exactly once). `where` (the file) prefixes every error.
std::vector<InstanceInfo> parse_meta(const std::string& text, const std::string& where);
std::vector<InstanceAnnotation> parse_pose_json(const std::string& text, const std::string& where,
                                                const std::vector<InstanceInfo>& instances);

class SequenceReader {
 public:
  // Validates the whole folder up front (file set, PNG headers, meta lines, JSON, instance sets)
  // and parses every annotation; errors are core::Error naming the file (and line).
  explicit SequenceReader(const std::string& dir);

  const std::string& dir() const { return dir_; }
  int size() const { return static_cast<int>(annotations_.size()); }
  double fps() const { return fps_; }
  const core::Intrinsics& intrinsics() const { return intrinsics_; }
  const std::vector<InstanceInfo>& instances() const { return instances_; }
  const std::vector<InstanceAnnotation>& annotations(int index) const;
  // Decodes the frame's images (and re-checks their types).
  SequenceFrame frame(int index) const;

 private:
  std::string dir_;
  double fps_ = 30.0;
  core::Intrinsics intrinsics_;
  std::vector<InstanceInfo> instances_;
  std::vector<std::vector<InstanceAnnotation>> annotations_;
};

// An RGB-D recording without annotations, for tracking one's own video:
//
//   <dir>/intrinsics.txt            as above
//   <dir>/NNNN_color.png            8-bit RGB
//   <dir>/NNNN_depth.png            16-bit grey, millimetres (0 = missing)
//
// Other files are ignored, so a scene in the NOCS layout reads as one too.
class RgbdReader {
 public:
  // Validates every frame's PNG headers against intrinsics.txt up front; errors are core::Error
  // naming the file.
  explicit RgbdReader(const std::string& dir);

  const std::string& dir() const { return dir_; }
  int size() const { return size_; }
  const core::Intrinsics& intrinsics() const { return intrinsics_; }
  // Decodes the frame's colour and depth (no mask, no instances).
  SequenceFrame frame(int index) const;

 private:
  std::string dir_;
  int size_ = 0;
  core::Intrinsics intrinsics_;
};

// The scene folders under `root` that contain an intrinsics.txt, sorted by the number in their
// name (scene_2 before scene_10). An error when there is none.
std::vector<std::string> list_sequences(const std::string& root);

}  // namespace sixpack::data
