#pragma once
// Uniform random points on a mesh surface (area-weighted triangle choice, uniform barycentrics),
// e.g. the instance surface samples of the silhouette loss.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/mesh.h"

namespace sixpack::data {

// `count` points, deterministic in `seed`. A mesh with no area is a core::Error.
std::vector<Eigen::Vector3f> sample_surface(const core::Mesh& mesh, int count, uint64_t seed);

}  // namespace sixpack::data
