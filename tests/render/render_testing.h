#pragma once
// Test meshes and their analytic ray intersections for the render tests.
#include <optional>

#include "core/camera.h"
#include "core/mesh.h"
#include "core/se3.h"

namespace sixpack::render::testing {

// 160x120 camera with fx != fy and off-centre principal point, to exercise the projection.
core::Intrinsics small_camera();

// Square in the object's z = 0 plane, normal -z (towards a camera looking down +z), uvs in OBJ
// convention: (0, 0) at object (-h, +h), i.e. the image bottom-left for an identity rotation.
core::Mesh make_plane(float half_size, const Eigen::Vector3f& color = Eigen::Vector3f::Ones());
core::Mesh make_uv_sphere(float radius, int segments, int rings);
core::Mesh make_box(const Eigen::Vector3f& half_extents);

// Largest radial gap between a sphere mesh's triangles and its circumscribed sphere (from each
// triangle's circumradius), a bound on how far inside the sphere any surface point lies.
double sphere_tessellation_gap(const core::Mesh& sphere, double radius);

// Camera z where the ray through pixel (u, v) first meets the shape (camera frame), if it does.
std::optional<double> ray_sphere_depth(const core::Intrinsics& k, int u, int v,
                                       const Eigen::Vector3d& centre, double radius);
std::optional<double> ray_plane_depth(const core::Intrinsics& k, int u, int v,
                                      const core::Pose& plane_pose, double half_size);

// Distance from an object-frame point to the surface of the box [-h, h].
double box_surface_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& half_extents);

}  // namespace sixpack::render::testing
