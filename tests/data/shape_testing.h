#pragma once
// Mesh checks shared by the shape generator and mesh export tests.
#include <Eigen/Core>
#include <vector>

#include "core/mesh.h"

namespace sixpack::data::testing {

// Connected components of the welded mesh: one list of welded vertex ids each.
struct Components {
  std::vector<Eigen::Vector3d> positions;  // welded
  std::vector<Eigen::Vector3i> triangles;  // welded
  std::vector<int> component;              // per welded vertex
  int count = 0;
};
Components components(const core::Mesh& mesh);

// Every directed edge of the welded mesh has exactly one reverse partner: closed, manifold and
// consistently oriented. Returns the number of offending edges.
int unmatched_edges(const Components& c);

// Signed volume and centroid of the vertices of one component.
double signed_volume(const Components& c, int component);
Eigen::Vector3d centroid(const Components& c, int component);

}  // namespace sixpack::data::testing
