#include "data/deformation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.h"

namespace sixpack::data {
namespace {

using Eigen::Vector3d;

// Open cylinder of radius 0.25 and height 2 around y: `rings` rings of `segments` vertices.
struct Tube {
  std::vector<Vector3d> positions;
  std::vector<Eigen::Vector3i> triangles;
  int rings, segments;
  int at(int ring, int s) const { return ring * segments + (s % segments); }
};

Tube make_tube(int rings, int segments, const Vector3d& offset = Vector3d::Zero()) {
  Tube t{{}, {}, rings, segments};
  for (int k = 0; k < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      t.positions.push_back(
          offset + Vector3d(0.25 * std::cos(a), 2.0 * k / (rings - 1), 0.25 * std::sin(a)));
    }
  }
  for (int k = 0; k + 1 < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      t.triangles.emplace_back(t.at(k, s), t.at(k + 1, s), t.at(k + 1, s + 1));
      t.triangles.emplace_back(t.at(k, s), t.at(k + 1, s + 1), t.at(k, s + 1));
    }
  }
  return t;
}

// Bottom and top rings as handles.
std::vector<int> end_rings(const Tube& t) {
  std::vector<int> handles;
  for (int s = 0; s < t.segments; ++s) {
    handles.push_back(t.at(0, s));
    handles.push_back(t.at(t.rings - 1, s));
  }
  return handles;
}

// Top ring turned by 60 degrees about z around its centre and moved to where bending the axis
// into a circular arc of the same length would put it: a near-isometric bend.
std::vector<Vector3d> bent_targets(const Tube& t, const std::vector<int>& handles) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(std::numbers::pi / 3, Vector3d::UnitZ()).matrix();
  std::vector<Vector3d> targets;
  for (int h : handles) {
    const Vector3d& p = t.positions[h];
    targets.push_back(p.y() > 1 ? Vector3d(r * (p - Vector3d(0, 2, 0)) + Vector3d(-0.955, 1.654, 0))
                                : p);
  }
  return targets;
}

// Root mean square relative change of the edge lengths.
double edge_length_distortion(const Tube& t, const std::vector<Vector3d>& x) {
  double sum = 0;
  for (const auto& tri : t.triangles) {
    for (int c = 0; c < 3; ++c) {
      const int i = tri[c], j = tri[(c + 1) % 3];
      const double rest = (t.positions[i] - t.positions[j]).norm();
      sum += std::pow(((x[i] - x[j]).norm() - rest) / rest, 2);
    }
  }
  return std::sqrt(sum / (3.0 * static_cast<double>(t.triangles.size())));
}

TEST(Deformation, HandlesLandExactlyAndGlobalSolveIsAccurate) {
  const Tube tube = make_tube(16, 24);
  const std::vector<int> handles = end_rings(tube);
  const std::vector<Vector3d> targets = bent_targets(tube, handles);
  ArapSolver solver(tube.positions, tube.triangles, handles);
  const std::vector<Vector3d> x = solver.solve(targets);
  for (size_t h = 0; h < handles.size(); ++h) EXPECT_EQ(x[handles[h]], targets[h]);
  EXPECT_LT(solver.last_relative_residual(), 1e-8);
  EXPECT_GT(solver.last_iterations(), 1);
  // Something actually moved: the middle ring follows the bend.
  EXPECT_LT(x[tube.at(6, 0)].x(), tube.positions[tube.at(6, 0)].x() - 0.1);
}

TEST(Deformation, LocalRigidityBeatsPlainLaplacianEditing) {
  const Tube tube = make_tube(16, 24);
  const std::vector<int> handles = end_rings(tube);
  const std::vector<Vector3d> targets = bent_targets(tube, handles);
  ArapSolver solver(tube.positions, tube.triangles, handles);
  const double laplacian =
      edge_length_distortion(tube, solver.solve(targets, {.max_iterations = 0}));
  const double arap = edge_length_distortion(tube, solver.solve(targets));
  EXPECT_LT(arap, 0.5 * laplacian) << arap << " vs " << laplacian;
}

TEST(Deformation, RigidMotionOfAllHandlesMovesEverythingRigidly) {
  const Tube tube = make_tube(10, 20);
  const std::vector<int> handles = end_rings(tube);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Vector3d(1, 2, 3).normalized()).matrix();
  const Vector3d t(0.3, -1.2, 2.0);
  std::vector<Vector3d> targets;
  targets.reserve(handles.size());
  for (int h : handles) targets.push_back(r * tube.positions[h] + t);
  ArapSolver solver(tube.positions, tube.triangles, handles);
  const std::vector<Vector3d> x =
      solver.solve(targets, {.max_iterations = 500, .tolerance = 1e-14});
  for (size_t v = 0; v < x.size(); ++v) {
    EXPECT_LT((x[v] - (r * tube.positions[v] + t)).norm(), 1e-6) << "vertex " << v;
  }
}

TEST(Deformation, ComponentWithoutHandleIsAnError) {
  Tube a = make_tube(4, 8);
  const Tube b = make_tube(4, 8, Vector3d(5, 0, 0));
  const int base = static_cast<int>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (const auto& tri : b.triangles) a.triangles.push_back(tri + Eigen::Vector3i::Constant(base));
  try {
    ArapSolver solver(a.positions, a.triangles, end_rings(make_tube(4, 8)));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no handle"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("vertex " + std::to_string(base)));
  }
  // One handle in the second tube is enough.
  std::vector<int> handles = end_rings(make_tube(4, 8));
  handles.push_back(base);
  EXPECT_NO_THROW(ArapSolver(a.positions, a.triangles, handles));
}

TEST(Deformation, WeldMapsSeamDuplicatesAndApplyMovesThemTogether) {
  // Two triangles of a unit square whose shared diagonal is duplicated (a uv seam).
  core::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
  const WeldedMesh welded = weld(mesh);
  ASSERT_EQ(welded.positions.size(), 4u);
  EXPECT_EQ(welded.vertex_map[0], welded.vertex_map[3]);
  EXPECT_EQ(welded.vertex_map[2], welded.vertex_map[4]);
  std::vector<Vector3d> moved = welded.positions;
  for (auto& p : moved) p.z() += 0.5 * p.x();  // tilt about y
  apply_welded(welded, moved, mesh);
  EXPECT_EQ(mesh.positions[0], mesh.positions[3]);
  EXPECT_EQ(mesh.positions[2], mesh.positions[4]);
  EXPECT_FLOAT_EQ(mesh.positions[2].z(), 0.5f);
  const Eigen::Vector3f expected = Eigen::Vector3f(-0.5f, 0, 1).normalized();
  ASSERT_EQ(mesh.normals.size(), 6u);
  for (const auto& n : mesh.normals) EXPECT_TRUE(n.isApprox(expected, 1e-5f));
}

}  // namespace
}  // namespace sixpack::data
