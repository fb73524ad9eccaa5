#pragma once
// Which procedural instances (category + seed) belong to train / val / test, and the JSON
// manifest that records them with their mesh files and sizes. Seeds are drawn per category and
// split from the master seed, so each split depends only on the master seed and its own count
// (growing the training set leaves val and test alone); the three are disjoint per category.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "data/categories.h"

namespace sixpack::data {

enum class Split { kTrain, kVal, kTest };
std::string split_name(Split split);             // "train", "val", "test"
Split split_from_name(const std::string& name);  // core::Error for anything else

struct SplitCounts {  // instances per category
  int train = 0, val = 0, test = 0;
  int of(Split split) const;
};

struct InstanceRecord {
  std::string category;  // Category::name
  Split split = Split::kTrain;
  uint64_t seed = 0;      // < 2^53, so any JSON reader keeps it exact
  std::string mesh_path;  // absolute in memory; relative to the manifest's folder in the file
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // tight box size of the mesh, metres
};

struct InstanceManifest {
  uint64_t master_seed = 0;
  std::vector<InstanceRecord> instances;  // category order, then train, val, test

  std::vector<InstanceRecord> select(const std::string& category, Split split) const;
};

// Seeds only (no mesh paths, zero extents), for every category in `which`.
InstanceManifest split_instances(uint64_t master_seed, const SplitCounts& counts,
                                 const std::vector<Category>& which = categories());

// split_instances, then every instance written by write_instance to <directory>/<category>/ and
// read back with load_mesh for its extents.
InstanceManifest build_instance_set(uint64_t master_seed, const SplitCounts& counts,
                                    const std::string& directory,
                                    const std::vector<Category>& which = categories());

// Atomic JSON write; read checks every field (core::Error naming the file, entry and key),
// known categories and splits, and that no (category, seed) appears twice.
void write_manifest(const InstanceManifest& manifest, const std::string& path);
InstanceManifest read_manifest(const std::string& path);

}  // namespace sixpack::data
