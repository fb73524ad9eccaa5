#include "render_testing.h"

#include <Eigen/Geometry>
#include <cmath>

namespace sixpack::render::testing {

core::Intrinsics small_camera() {
  core::Intrinsics k;
  k.fx = 150.0;
  k.fy = 140.0;
  k.cx = 81.3;
  k.cy = 58.7;
  k.width = 160;
  k.height = 120;
  return k;
}

core::Mesh make_plane(float h, const Eigen::Vector3f& color) {
  core::Mesh mesh;
  mesh.name = "test_plane";
  mesh.positions = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh.normals.assign(4, Eigen::Vector3f(0, 0, -1));
  mesh.colors.assign(4, color);
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

core::Mesh make_uv_sphere(float radius, int segments, int rings) {
  core::Mesh mesh;
  mesh.name = "test_sphere";
  for (int r = 0; r <= rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::cos(theta),
                              std::sin(theta) * std::sin(phi));
      mesh.positions.push_back(radius * n);
      mesh.normals.push_back(n);
    }
  }
  mesh.colors.assign(mesh.positions.size(), Eigen::Vector3f(0.8f, 0.6f, 0.4f));
  const auto index = [segments](int r, int s) { return r * (segments + 1) + s; };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = index(r, s), b = index(r + 1, s), c = index(r + 1, s + 1), d = index(r, s + 1);
      if (r > 0) mesh.triangles.emplace_back(a, d, b);
      if (r < rings - 1) mesh.triangles.emplace_back(b, d, c);
    }
  }
  return mesh;
}

core::Mesh make_box(const Eigen::Vector3f& h) {
  core::Mesh mesh;
  mesh.name = "test_box";
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3);
      const Eigen::Vector3f w = n.cross(u);
      const int base = static_cast<int>(mesh.positions.size());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        mesh.positions.push_back((n + a * u + b * w).cwiseProduct(h));
        mesh.normals.push_back(n);
      }
      mesh.triangles.emplace_back(base, base + 1, base + 2);
      mesh.triangles.emplace_back(base, base + 2, base + 3);
    }
  }
  mesh.colors.assign(mesh.positions.size(), Eigen::Vector3f(0.3f, 0.7f, 0.5f));
  return mesh;
}

double sphere_tessellation_gap(const core::Mesh& sphere, double radius) {
  double gap = 0;
  for (const Eigen::Vector3i& t : sphere.triangles) {
    const Eigen::Vector3d a = sphere.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = sphere.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = sphere.positions[t[2]].cast<double>();
    const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
    const double area2 = (b - a).cross(c - a).norm();  // twice the area
    if (area2 <= 0) continue;
    const double circumradius = std::min(radius, ab * bc * ca / (2 * area2));
    gap = std::max(gap, radius - std::sqrt(radius * radius - circumradius * circumradius));
  }
  return gap;
}

namespace {
Eigen::Vector3d pixel_ray(const core::Intrinsics& k, int u, int v) {
  return {(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0};  // z = 1, so ray parameter = depth
}
}  // namespace

std::optional<double> ray_sphere_depth(const core::Intrinsics& k, int u, int v,
                                       const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d d = pixel_ray(k, u, v);
  const double a = d.squaredNorm(), b = d.dot(centre), c = centre.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc < 0) return std::nullopt;
  return (b - std::sqrt(disc)) / a;
}

std::optional<double> ray_plane_depth(const core::Intrinsics& k, int u, int v,
                                      const core::Pose& plane_pose, double half_size) {
  const Eigen::Vector3d d = pixel_ray(k, u, v);
  const Eigen::Vector3d n = plane_pose.R.col(2);
  const double t = n.dot(plane_pose.t) / n.dot(d);
  const Eigen::Vector3d local = plane_pose.inverse().apply(t * d);
  if (std::abs(local.x()) > half_size || std::abs(local.y()) > half_size) return std::nullopt;
  return t;
}

double box_surface_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0 ? outside : -q.maxCoeff();
}

}  // namespace sixpack::render::testing
