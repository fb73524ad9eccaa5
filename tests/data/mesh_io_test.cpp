#include "data/mesh_io.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "core/io.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string asset(const std::string& name) {
  return std::string(SIXPACK_TEST_DATA_DIR) + "/" + name;
}

void expect_unit_normals(const core::Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const auto& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.f, 1e-5f);
}

// Signed volume of a closed, outward-oriented mesh (divergence theorem).
double signed_volume(const core::Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    v += mesh.positions[t[0]].cast<double>().dot(
             mesh.positions[t[1]].cast<double>().cross(mesh.positions[t[2]].cast<double>())) /
         6.0;
  }
  return v;
}

TEST(MeshIo, ObjQuadsAreTriangulatedWithMaterialColourAndNormals) {
  const core::Mesh mesh = load_mesh(asset("cube.obj"));
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(mesh), 1.0, 1e-6);  // winding kept outward
  expect_unit_normals(mesh);
  // Smooth normals of a cube corner point along the corner's diagonal, away from the centre.
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3f out = (mesh.positions[i] - Eigen::Vector3f::Constant(0.5f)).normalized();
    EXPECT_GT(mesh.normals[i].dot(out), 0.9f);
  }
  ASSERT_EQ(mesh.colors.size(), mesh.vertex_count());  // empty colours would read as white
  for (const auto& c : mesh.colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.8f, 0.2f, 0.1f)));
  EXPECT_TRUE(mesh.texture.empty());
  EXPECT_TRUE(mesh.uvs.empty());
}

TEST(MeshIo, OffMatchesObj) {
  const core::Mesh mesh = load_mesh(asset("cube.off"));
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(mesh), 1.0, 1e-6);
  expect_unit_normals(mesh);
}

TEST(MeshIo, PlyKeepsVertexColours) {
  const core::Mesh mesh = load_mesh(asset("tetra.ply"));
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_NEAR(signed_volume(mesh), 1.0 / 6.0, 1e-6);
  expect_unit_normals(mesh);
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3f& p = mesh.positions[i];
    const Eigen::Vector3f expected = p.isZero()  ? Eigen::Vector3f(1, 0, 0)
                                     : p.x() > 0 ? Eigen::Vector3f(0, 1, 0)
                                     : p.y() > 0 ? Eigen::Vector3f(0, 0, 1)
                                                 : Eigen::Vector3f(1, 1, 1);
    EXPECT_TRUE(mesh.colors[i].isApprox(expected)) << "vertex " << i;
  }
}

TEST(MeshIo, StlKeepsFacetNormals) {
  const core::Mesh mesh = load_mesh(asset("tetra.stl"));
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(mesh.vertex_count(), 12u);  // facet normals keep the corners apart
  EXPECT_NEAR(signed_volume(mesh), 1.0 / 6.0, 1e-6);
  expect_unit_normals(mesh);
}

TEST(MeshIo, WeldJoinsPositionsAcrossNormalSeams) {
  const core::Mesh mesh = load_mesh(asset("tetra.stl"), {.weld = true});
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_NEAR(signed_volume(mesh), 1.0 / 6.0, 1e-6);
  expect_unit_normals(mesh);
}

TEST(MeshIo, GltfAppliesNodeTransformAndBaseColour) {
  const core::Mesh mesh = load_mesh(asset("triangle.gltf"));
  ASSERT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(mesh.triangles.size(), 1u);
  const Eigen::AlignedBox3f box = mesh.bounds();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f(1, 2, 3)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(2, 3, 3)));
  ASSERT_EQ(mesh.normals.size(), mesh.vertex_count());
  ASSERT_EQ(mesh.colors.size(), mesh.vertex_count());
  for (const auto& n : mesh.normals) EXPECT_NEAR(n.z(), 1.f, 1e-5f);
  for (const auto& c : mesh.colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.25f, 0.5f, 0.75f)));
}

TEST(MeshIo, TextureIsLoadedAsRgbWithImageOrientedUvs) {
  const core::Mesh mesh = load_mesh(asset("quad.obj"));
  ASSERT_EQ(mesh.texture.rows, 2);
  ASSERT_EQ(mesh.texture.cols, 2);
  ASSERT_EQ(mesh.texture.type(), CV_8UC3);
  EXPECT_EQ(mesh.texture.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));  // red first, RGB order
  EXPECT_EQ(mesh.texture.at<cv::Vec3b>(1, 0), cv::Vec3b(0, 0, 255));
  ASSERT_EQ(mesh.uvs.size(), mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    // OBJ vt (0, 0) is the bottom-left corner of the image, i.e. v = 1 in image order.
    EXPECT_FLOAT_EQ(mesh.uvs[i].x(), mesh.positions[i].x());
    EXPECT_FLOAT_EQ(mesh.uvs[i].y(), 1.f - mesh.positions[i].y());
  }
}

TEST(MeshIo, MixedMaterialsBakeTheTextureIntoVertexColours) {
  const core::Mesh mesh = load_mesh(asset("mixed.obj"));
  EXPECT_TRUE(mesh.texture.empty());
  EXPECT_TRUE(mesh.uvs.empty());
  ASSERT_EQ(mesh.triangles.size(), 2u);
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3f& p = mesh.positions[i];
    // OBJ v = 0.25 is the lower image row (blue, white); v = 0.75 the upper one (red, green).
    const Eigen::Vector3f expected = p.x() >= 2  ? Eigen::Vector3f(0.8f, 0.2f, 0.1f)
                                     : p.y() > 0 ? Eigen::Vector3f(1, 0, 0)
                                     : p.x() > 0 ? Eigen::Vector3f(1, 1, 1)
                                                 : Eigen::Vector3f(0, 0, 1);
    EXPECT_TRUE(mesh.colors[i].isApprox(expected))
        << "vertex " << i << ": " << mesh.colors[i].transpose();
  }
}

TEST(MeshIo, MissingTextureIsAWarningAndKeepsMaterialColour) {
  std::ostringstream log;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  const core::Mesh mesh = load_mesh(asset("missing_texture.obj"));
  spdlog::set_default_logger(previous);
  EXPECT_THAT(log.str(), HasSubstr("no_such_texture.png"));
  EXPECT_THAT(log.str(), HasSubstr("warning"));
  EXPECT_TRUE(mesh.texture.empty());
  EXPECT_EQ(mesh.triangles.size(), 1u);
  ASSERT_EQ(mesh.colors.size(), mesh.vertex_count());
  for (const auto& c : mesh.colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.1f, 0.5f, 0.9f)));
}

TEST(MeshIo, KeepsMillimetreTrianglesAndDropsDegenerateOnes) {
  const core::Mesh mesh = load_mesh(asset("small_triangles.obj"));
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_NEAR(mesh.bounds().sizes().x(), 0.001f, 1e-9f);
}

void expect_error_naming(const std::string& path, const std::string& detail) {
  try {
    load_mesh(path);
    FAIL() << "no error for " << path;
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr(detail));
  }
}

TEST(MeshIo, ErrorsNameTheFile) {
  expect_error_naming(asset("does_not_exist.obj"), "no such mesh file");
  expect_error_naming(asset("no_faces.obj"), "no faces");  // assimp's validation
  expect_error_naming(asset("nan_vertex.obj"), "vertex 1: element 0: expected a finite number");
}

// A file written into the test's temporary folder.
class MeshFileTest : public sixpack::testing::TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string file = path(name);
    core::write_text_atomic(file, bytes);
    return file;
  }
};

// assimp allocates what a header declares: such files must fail before it sees them, at once.
TEST_F(MeshFileTest, HeadersDeclaringMoreThanTheFileHoldsAreRefused) {
  const std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n"
      "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
  expect_error_naming(write("bomb.ply", fmt::format(fmt::runtime(ply_header), 1000000000)),
                      "declares 1000000000 vertices, more than the 50000000 a mesh may have");
  expect_error_naming(write("short.ply", fmt::format(fmt::runtime(ply_header), 1000) + "0 0 0\n"),
                      "declares 1000 vertices and 0 faces, which take at least 6000 bytes");
  expect_error_naming(write("binary.ply",
                            "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty "
                            "double x\nend_header\n" +
                                std::string(799, '\0')),
                      "at least 800 bytes, but it has");
  expect_error_naming(write("bomb.off", "OFF\n# a comment\n100000 10 0\n0 0 0\n"),
                      "declares 100000 vertices and 10 faces, which take at least 600020 bytes");
  expect_error_naming(write("counts.off", "OFF 3 x 0\n"),
                      "the face count 'x' is not a whole number");
  std::string stl(80, '\0');
  stl += std::string("\xff\xff\xff\x0f", 4);
  expect_error_naming(write("bomb.stl", stl), "declares 268435455 faces, more than the 100000000");
  stl.replace(80, 4, std::string("\x02\0\0\0", 4));
  expect_error_naming(write("short.stl", stl + std::string(50, '\0')),
                      "declares 0 vertices and 2 faces, which take at least 100 bytes");
}

TEST_F(MeshFileTest, ObjNamingAMissingMtlIsAnError) {
  expect_error_naming(
      write("a.obj", "# no colours\nmtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
      "a.obj:2: its material file 'gone.mtl' is missing");
  write("my colours.mtl", "newmtl m\nKd 1 0 0\n");
  const core::Mesh mesh = load_mesh(
      write("b.obj", "mtllib my colours.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(mesh.colors.front(), Eigen::Vector3f(1, 0, 0));
}

TEST(MeshIo, AssimpFailureCarriesItsMessage) {
  const fs::path bad = fs::temp_directory_path() / "sixpack_mesh_io_bad.ply";
  {
    std::ofstream out(bad);
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n3\n";
  }
  expect_error_naming(bad.string(), "assimp");
  fs::remove(bad);
}

}  // namespace
}  // namespace sixpack::data
