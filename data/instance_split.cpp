#include "data/instance_split.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "core/errors.h"
#include "core/io.h"
#include "core/json.h"
#include "data/mesh_io.h"
#include "data/shape_generator.h"

namespace sixpack::data {

namespace fs = std::filesystem;

namespace {

constexpr Split kSplits[] = {Split::kTrain, Split::kVal, Split::kTest};

// SplitMix64 finaliser: decorrelates the streams of neighbouring (master, category, split).
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t stream_seed(uint64_t master, int category_id, Split split) {
  return mix(mix(mix(master) ^ static_cast<uint64_t>(category_id)) ^ static_cast<uint64_t>(split));
}

}  // namespace

std::string split_name(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  core::fail("split_name: invalid split {}", static_cast<int>(split));
}

Split split_from_name(const std::string& name) {
  for (Split s : kSplits) {
    if (split_name(s) == name) return s;
  }
  core::fail("unknown split '{}' (expected train, val or test)", name);
}

int SplitCounts::of(Split split) const {
  return split == Split::kTrain ? train : split == Split::kVal ? val : test;
}

std::vector<InstanceRecord> InstanceManifest::select(const std::string& category,
                                                     Split split) const {
  std::vector<InstanceRecord> out;
  for (const auto& r : instances) {
    if (r.category == category && r.split == split) out.push_back(r);
  }
  return out;
}

InstanceManifest split_instances(uint64_t master_seed, const SplitCounts& counts,
                                 const std::vector<Category>& which) {
  for (Split s : kSplits) {
    core::check(counts.of(s) >= 0, "split_instances: negative {} count {}", split_name(s),
                counts.of(s));
  }
  InstanceManifest manifest{master_seed, {}};
  for (const Category& category : which) {
    // Test first, then val, then train: a (vanishingly rare) collision is resolved in favour of
    // the evaluation splits, which therefore never change when the training set grows.
    std::set<uint64_t> used;
    std::vector<InstanceRecord> records[3];
    for (Split split : {Split::kTest, Split::kVal, Split::kTrain}) {
      std::mt19937_64 rng(stream_seed(master_seed, category.id, split));
      std::uniform_int_distribution<uint64_t> draw(0, (uint64_t{1} << 53) - 1);
      while (static_cast<int>(records[static_cast<int>(split)].size()) < counts.of(split)) {
        const uint64_t seed = draw(rng);
        if (used.insert(seed).second) {
          records[static_cast<int>(split)].push_back({category.name, split, seed, "", {}});
        }
      }
    }
    for (const auto& list : records) {
      manifest.instances.insert(manifest.instances.end(), list.begin(), list.end());
    }
  }
  return manifest;
}

InstanceManifest build_instance_set(uint64_t master_seed, const SplitCounts& counts,
                                    const std::string& directory,
                                    const std::vector<Category>& which) {
  InstanceManifest manifest = split_instances(master_seed, counts, which);
  for (InstanceRecord& r : manifest.instances) {
    const std::string folder = (fs::path(directory) / r.category).string();
    r.mesh_path = fs::absolute(write_instance(category_by_name(r.category), r.seed, folder));
    r.extents = load_mesh(r.mesh_path).bounds().sizes().cast<double>();
  }
  return manifest;
}

void write_manifest(const InstanceManifest& manifest, const std::string& path) {
  const fs::path folder = fs::absolute(path).parent_path();
  nlohmann::json instances = nlohmann::json::array();
  for (const auto& r : manifest.instances) {
    const std::string mesh =
        r.mesh_path.empty() ? "" : fs::path(r.mesh_path).lexically_proximate(folder).string();
    instances.push_back({{"category", r.category},
                         {"split", split_name(r.split)},
                         {"seed", r.seed},
                         {"mesh", mesh},
                         {"extents", {r.extents.x(), r.extents.y(), r.extents.z()}}});
  }
  const nlohmann::json json = {{"master_seed", manifest.master_seed}, {"instances", instances}};
  core::write_text_atomic(path, json.dump(2) + "\n");
}

namespace {

InstanceRecord parse_record(const nlohmann::json& j, const fs::path& folder) {
  InstanceRecord r;
  r.category = category_by_name(j.at("category").get<std::string>()).name;
  r.split = split_from_name(j.at("split").get<std::string>());
  r.seed = j.at("seed").get<uint64_t>();
  const std::string mesh = j.at("mesh").get<std::string>();
  r.mesh_path = mesh.empty() || fs::path(mesh).is_absolute() ? mesh : (folder / mesh).string();
  const auto extents = j.at("extents").get<std::vector<double>>();
  core::check(extents.size() == 3, "extents has {} numbers, expected 3", extents.size());
  r.extents = Eigen::Vector3d(extents[0], extents[1], extents[2]);
  core::check((r.extents.array() >= 0).all(), "negative extents");
  return r;
}

}  // namespace

InstanceManifest read_manifest(const std::string& path) {
  const std::string text = core::read_text(path, core::limits::kJsonBytes);
  core::check_json_depth(text, path);
  const fs::path folder = fs::absolute(path).parent_path();
  InstanceManifest manifest;
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
    manifest.master_seed = json.at("master_seed").get<uint64_t>();
    core::check(json.at("instances").is_array(), "{}: 'instances' is not a list", path);
  } catch (const nlohmann::json::exception& e) {
    core::fail("{}: not an instance manifest: {}", path, e.what());
  }
  std::set<std::pair<std::string, uint64_t>> seen;
  for (size_t i = 0; i < json["instances"].size(); ++i) {
    try {
      manifest.instances.push_back(parse_record(json["instances"][i], folder));
    } catch (const std::exception& e) {  // json type / key errors and our own checks
      core::fail("{}: instances[{}]: {}", path, i, e.what());
    }
    const InstanceRecord& r = manifest.instances.back();
    core::check(seen.emplace(r.category, r.seed).second,
                "{}: instances[{}]: {} seed {} listed twice (splits must be disjoint)", path, i,
                r.category, r.seed);
  }
  return manifest;
}

}  // namespace sixpack::data
