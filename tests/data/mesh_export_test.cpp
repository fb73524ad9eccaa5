#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/errors.h"
#include "core/io.h"
#include "data/mesh_io.h"
#include "data/shape_generator.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;

using MeshExport = testing::TempDirTest;

// Every vertex of `loaded` matches a vertex of `original` in position, uv and normal.
void expect_same_vertices(const core::Mesh& original, const core::Mesh& loaded) {
  int unmatched = 0;
  for (size_t i = 0; i < loaded.vertex_count(); ++i) {
    bool found = false;
    for (size_t j = 0; j < original.vertex_count() && !found; ++j) {
      found = (loaded.positions[i] - original.positions[j]).norm() < 1e-6f &&
              (original.uvs.empty() || (loaded.uvs[i] - original.uvs[j]).norm() < 1e-6f) &&
              (loaded.normals[i] - original.normals[j]).norm() < 1e-4f &&
              (loaded.colors[i] - original.colors[j]).norm() < 1e-6f;
    }
    unmatched += !found;
  }
  EXPECT_EQ(unmatched, 0);
}

TEST_F(MeshExport, GeneratedInstancesSurviveTheObjRoundTrip) {
  for (const Category& category : categories()) {
    SCOPED_TRACE(category.name);
    const core::Mesh original = generate_instance(category, 11);
    const std::string path = write_instance(category, 11, dir.string());
    EXPECT_EQ(fs::path(path).filename(), category.name + "_11.obj");
    const core::Mesh loaded = load_mesh(path);
    EXPECT_EQ(loaded.triangles.size(), original.triangles.size());
    EXPECT_TRUE(loaded.bounds().isApprox(original.bounds(), 1e-6f));
    ASSERT_EQ(loaded.uvs.size(), loaded.vertex_count());
    expect_same_vertices(original, loaded);
    ASSERT_EQ(loaded.texture.size(), original.texture.size());
    EXPECT_EQ(cv::norm(loaded.texture, original.texture, cv::NORM_INF), 0);
  }
}

TEST_F(MeshExport, VaryingVertexColoursAreWrittenPerVertex) {
  const core::Mesh original = load_mesh(std::string(SIXPACK_TEST_DATA_DIR) + "/tetra.ply");
  const std::string path = (dir / "tetra.obj").string();
  save_mesh_obj(original, path);
  const core::Mesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.triangles.size(), 4u);
  EXPECT_TRUE(loaded.texture.empty());
  expect_same_vertices(original, loaded);
}

TEST_F(MeshExport, WritesAtomicallyWithMatchingMtlAndNoLeftovers) {
  const Category& can = category_by_name("can");
  const std::string path = (dir / "nested" / "my can.obj").string();
  save_mesh_obj(generate_instance(can, 1), path);
  save_mesh_obj(generate_instance(can, 2), path);  // replaces the first
  const std::string obj = core::read_text(path);
  EXPECT_THAT(obj, ::testing::HasSubstr("mtllib my can.mtl"));
  EXPECT_THAT(core::read_text((dir / "nested" / "my can.mtl").string()),
              ::testing::HasSubstr("map_Kd my can.png"));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir / "nested")) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("my can.obj", "my can.mtl", "my can.png"));
  EXPECT_TRUE(load_mesh(path).bounds().isApprox(generate_instance(can, 2).bounds(), 1e-6f));
}

TEST_F(MeshExport, EmptyMeshIsAnErrorNamingThePath) {
  const std::string path = (dir / "empty.obj").string();
  EXPECT_THAT([&] { save_mesh_obj(core::Mesh{}, path); },
              ::testing::ThrowsMessage<core::Error>(::testing::HasSubstr(path)));
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace sixpack::data
