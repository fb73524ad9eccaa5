#include <gtest/gtest.h>

#include "core/errors.h"
#include "data/surface_sampling.h"

namespace sixpack::data {
namespace {

// Two faces of the unit cube: z = 0 (area 1) and a thin strip x = 1, y in [0, 0.25] (area 0.25).
core::Mesh two_faces() {
  core::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0},     {1, 1, 0},     {0, 1, 0},
                    {1, 0, 0}, {1, 0.25f, 0}, {1, 0.25f, 1}, {1, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};
  return mesh;
}

TEST(SurfaceSampling, PointsLieOnTheSurfaceInProportionToArea) {
  const std::vector<Eigen::Vector3f> points = sample_surface(two_faces(), 20000, 3);
  ASSERT_EQ(points.size(), 20000u);
  int on_floor = 0, in_lower_left = 0;
  for (const auto& p : points) {
    const bool floor = p.z() == 0 && p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1;
    const bool strip =
        std::abs(p.x() - 1) < 1e-6f && p.y() >= 0 && p.y() <= 0.25f && p.z() >= 0 && p.z() <= 1;
    ASSERT_TRUE(floor || strip) << p.transpose();
    on_floor += floor;
    in_lower_left += floor && p.x() < 0.5f && p.y() < 0.5f;
  }
  // Binomial standard deviations: floor share 0.8 (sd 0.003), quarter of the floor 0.2 (sd 0.003).
  EXPECT_NEAR(on_floor / 20000.0, 0.8, 0.015);
  EXPECT_NEAR(in_lower_left / 20000.0, 0.2, 0.015);
}

TEST(SurfaceSampling, SameSeedSamePoints) {
  EXPECT_EQ(sample_surface(two_faces(), 100, 9), sample_surface(two_faces(), 100, 9));
  EXPECT_NE(sample_surface(two_faces(), 100, 9), sample_surface(two_faces(), 100, 10));
}

TEST(SurfaceSampling, NoAreaIsAnError) {
  core::Mesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(sample_surface(flat, 10, 1), core::Error);
}

}  // namespace
}  // namespace sixpack::data
