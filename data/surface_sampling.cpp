#include "data/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/errors.h"

namespace sixpack::data {

std::vector<Eigen::Vector3f> sample_surface(const core::Mesh& mesh, int count, uint64_t seed) {
  core::check(count >= 0, "sample_surface: negative count {}", count);
  std::vector<double> cumulative_area;
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions.at(t[0]).cast<double>();
    total += 0.5 * (mesh.positions.at(t[1]).cast<double>() - a)
                       .cross(mesh.positions.at(t[2]).cast<double>() - a)
                       .norm();
    cumulative_area.push_back(total);
  }
  core::check(total > 0, "sample_surface: mesh '{}' has no surface area ({} triangles)", mesh.name,
              mesh.triangles.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3f> points;
  points.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double pick = uniform(rng) * total;
    const size_t f =
        std::min<size_t>(std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) -
                             cumulative_area.begin(),
                         cumulative_area.size() - 1);
    // sqrt warps (r1, r2) so the barycentric point is uniform over the triangle's area.
    const double r1 = std::sqrt(uniform(rng)), r2 = uniform(rng);
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d p = (1 - r1) * mesh.positions[t[0]].cast<double>() +
                              r1 * (1 - r2) * mesh.positions[t[1]].cast<double>() +
                              r1 * r2 * mesh.positions[t[2]].cast<double>();
    points.push_back(p.cast<float>());
  }
  return points;
}

}  // namespace sixpack::data
