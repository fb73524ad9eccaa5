#pragma once
// Table-top scenes for training pairs and test sequences: object instances standing on a textured
// table inside textured walls, random lights, sometimes occluders, seen by a camera looking at
// the table. The world frame has z up with the table top at z = 0; instances keep their NOCS
// canonical frame (y up), so world_from_object rotates y to z and yaws about it.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/se3.h"
#include "data/instance_split.h"
#include "render/renderer.h"

namespace sixpack::data {

// Progress of the dataset makers (pairs, sequence frames), for the CLI's progress bar.
using Progress = std::function<void(int64_t done, int64_t total)>;

// Where scene instances come from: a manifest's mesh files (data/instance_split.h), or, without
// one, procedural instances of split_instances(master_seed, counts) generated on demand.
struct InstanceSource {
  std::string manifest;  // path of an instance manifest JSON; empty: procedural
  uint64_t master_seed = 1;
  SplitCounts counts{40, 4, 3};
};

// The instances of one category and split (core::Error when there are none).
std::vector<InstanceRecord> source_instances(const InstanceSource& source, const Category& category,
                                             Split split);
// The record's mesh file, or its procedural instance when it has none.
core::Mesh load_instance(const InstanceRecord& record);
// "<category>_<seed>", the name instances go by in meta files and mesh folders.
std::string instance_name(const InstanceRecord& record);

struct SceneSettings {
  double min_distance = 0.5, max_distance = 1.2;      // camera to the look-at point, metres
  double min_elevation = 0.26, max_elevation = 1.31;  // above the table plane, radians (15-75 deg)
  double max_roll = 0.17;                             // camera roll about its axis, radians
  double look_jitter = 0.04;          // look-at point offset from the target per axis, metres
  int max_distractors = 3;            // training scenes: 0..max other-category instances
  double placement_radius = 0.3;      // first try for the disc objects are scattered in, metres
  double occluder_probability = 0.3;  // training scenes: a box between camera and target
  int texture_size = 256;             // table and wall textures, pixels
};

struct PlacedObject {
  const core::Mesh* mesh = nullptr;
  core::Pose world_from_object;
  uint8_t instance_id = 0;  // mask value; 0 for distractors and the environment
};

// Everything in the world frame; view() turns it into a render::Scene for one camera pose.
struct Layout {
  std::vector<PlacedObject> objects;  // annotated instances first (in the order given)
  std::vector<render::Light> lights;  // directions in the world frame
  Eigen::Vector3f ambient = Eigen::Vector3f::Constant(0.3f);
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
  std::vector<std::unique_ptr<core::Mesh>> owned;  // table, walls, occluders

  render::Scene view(const core::Pose& camera_from_world) const;
  // Drops the GPU buffers of the owned meshes (call before the layout is destroyed).
  void release(render::Renderer& renderer) const;
};

// Camera (OpenCV axes) at `eye` looking at `target`, world z up, rolled about its optical axis.
core::Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double roll = 0.0);

// Eye position at `distance` from `target`, `elevation` above the horizontal, azimuth about z.
Eigen::Vector3d orbit_eye(const Eigen::Vector3d& target, double distance, double elevation,
                          double azimuth);

// Instance `mesh` standing on the table at (x, y) with yaw about the world z axis.
core::Pose stand_on_table(const core::Mesh& mesh, const Eigen::Vector2d& xy, double yaw);

// Places annotated[i] (instance id i + 1; annotated[0] at the origin) and the distractors
// (instance id 0) on the table without overlaps, and adds the table, walls and lights.
Layout make_layout(const std::vector<const core::Mesh*>& annotated,
                   const std::vector<const core::Mesh*>& distractors, const SceneSettings& settings,
                   std::mt19937_64& rng);

// A random training viewpoint of the point `target` (camera from world).
core::Pose random_viewpoint(const Eigen::Vector3d& target, const SceneSettings& settings,
                            std::mt19937_64& rng);

// A box standing on the table part-way between `eye` and `target`, offset sideways, so it hides
// part of the target from that eye.
void add_occluder(Layout& layout, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                  std::mt19937_64& rng);

// Box mesh [-half, half] with per-face normals and one colour.
core::Mesh box_mesh(const Eigen::Vector3f& half, const Eigen::Vector3f& color);

}  // namespace sixpack::data
