#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "core/errors.h"
#include "core/io.h"
#include "data/instance_split.h"
#include "data/mesh_io.h"
#include "data/shape_generator.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<uint64_t> seeds(const InstanceManifest& m, const std::string& category, Split split) {
  std::vector<uint64_t> out;
  for (const auto& r : m.select(category, split)) out.push_back(r.seed);
  return out;
}

TEST(InstanceSplit, CountsAreMetAndSplitsAreDisjointAndDeterministic) {
  const InstanceManifest a = split_instances(42, {.train = 20, .val = 5, .test = 7});
  EXPECT_EQ(a.instances.size(), 6u * 32u);
  for (const Category& c : categories()) {
    EXPECT_EQ(seeds(a, c.name, Split::kTrain).size(), 20u);
    EXPECT_EQ(seeds(a, c.name, Split::kVal).size(), 5u);
    EXPECT_EQ(seeds(a, c.name, Split::kTest).size(), 7u);
    std::set<uint64_t> all;
    for (Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
      for (uint64_t seed : seeds(a, c.name, s)) {
        EXPECT_TRUE(all.insert(seed).second) << c.name << " seed " << seed << " twice";
        EXPECT_LT(seed, uint64_t{1} << 53);
      }
    }
  }
  const InstanceManifest b = split_instances(42, {.train = 20, .val = 5, .test = 7});
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (size_t i = 0; i < a.instances.size(); ++i)
    EXPECT_EQ(a.instances[i].seed, b.instances[i].seed);
  EXPECT_NE(seeds(split_instances(43, {.train = 20}), "mug", Split::kTrain),
            seeds(a, "mug", Split::kTrain));
}

TEST(InstanceSplit, GrowingOneSplitLeavesTheOthersAlone) {
  const InstanceManifest small = split_instances(7, {.train = 10, .val = 3, .test = 3});
  const InstanceManifest large = split_instances(7, {.train = 50, .val = 3, .test = 3});
  for (const Category& c : categories()) {
    EXPECT_EQ(seeds(small, c.name, Split::kVal), seeds(large, c.name, Split::kVal));
    EXPECT_EQ(seeds(small, c.name, Split::kTest), seeds(large, c.name, Split::kTest));
    const auto big = seeds(large, c.name, Split::kTrain);
    EXPECT_EQ(seeds(small, c.name, Split::kTrain),
              std::vector<uint64_t>(big.begin(), big.begin() + 10));
  }
}

TEST(InstanceSplit, SplitNamesRoundTripAndUnknownIsAnError) {
  for (Split s : {Split::kTrain, Split::kVal, Split::kTest})
    EXPECT_EQ(split_from_name(split_name(s)), s);
  EXPECT_THAT([] { split_from_name("validation"); },
              ::testing::ThrowsMessage<core::Error>(HasSubstr("validation")));
}

using Manifest = testing::TempDirTest;

TEST_F(Manifest, BuiltInstancesAreWrittenAndTheManifestRoundTrips) {
  const std::vector<Category> two = {category_by_name("camera"), category_by_name("laptop")};
  const InstanceManifest built =
      build_instance_set(5, {.train = 2, .val = 1, .test = 1}, path("meshes"), two);
  ASSERT_EQ(built.instances.size(), 8u);
  for (const auto& r : built.instances) {
    ASSERT_TRUE(fs::exists(r.mesh_path)) << r.mesh_path;
    const Eigen::Vector3d expected =
        generate_instance(category_by_name(r.category), r.seed).bounds().sizes().cast<double>();
    EXPECT_TRUE(r.extents.isApprox(expected, 1e-6)) << r.extents.transpose();
  }
  write_manifest(built, path("manifest.json"));
  // Paths are stored relative to the manifest, so the folder can move.
  EXPECT_THAT(core::read_text(path("manifest.json")), HasSubstr("\"meshes/camera/camera_"));
  const InstanceManifest read = read_manifest(path("manifest.json"));
  EXPECT_EQ(read.master_seed, 5u);
  ASSERT_EQ(read.instances.size(), built.instances.size());
  for (size_t i = 0; i < read.instances.size(); ++i) {
    const InstanceRecord &a = built.instances[i], &b = read.instances[i];
    EXPECT_EQ(a.category, b.category);
    EXPECT_EQ(a.split, b.split);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_TRUE(fs::equivalent(a.mesh_path, b.mesh_path));
    EXPECT_EQ(a.extents, b.extents);
  }
}

TEST_F(Manifest, BadEntriesAreErrorsNamingFileAndEntry) {
  const auto expect_error = [&](const std::string& json, const std::string& detail) {
    core::write_text_atomic(path("bad.json"), json);
    EXPECT_THAT([&] { read_manifest(path("bad.json")); },
                ::testing::ThrowsMessage<core::Error>(
                    ::testing::AllOf(HasSubstr(path("bad.json")), HasSubstr(detail))))
        << json;
  };
  const std::string ok =
      R"({"category": "mug", "split": "train", "seed": 3, "mesh": "", "extents": [1, 1, 1]})";
  const std::string spoon =
      R"({"category": "spoon", "split": "val", "seed": 4, "mesh": "", "extents": [1, 1, 1]})";
  const std::string no_extents = R"({"category": "mug", "split": "train", "seed": 3, "mesh": ""})";
  const auto manifest = [](const std::string& entries) {
    return R"({"master_seed": 1, "instances": [)" + entries + "]}";
  };
  expect_error(manifest(ok + "," + spoon), "instances[1]: unknown category 'spoon'");
  expect_error(manifest(ok + "," + ok), "listed twice");
  expect_error(manifest(no_extents), "extents");
  expect_error(R"({"master_seed": 1, "instances": )", "not an instance manifest");
  expect_error(R"({"instances": []})", "master_seed");
}

}  // namespace
}  // namespace sixpack::data
