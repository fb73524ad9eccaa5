#include "shape_testing.h"

#include <map>
#include <numeric>

#include "data/deformation.h"

namespace sixpack::data::testing {

Components components(const core::Mesh& mesh) {
  const WeldedMesh welded = weld(mesh);
  Components c{welded.positions, welded.triangles, {}, 0};
  std::vector<int> parent(welded.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : c.triangles) {
    parent[root(t[0])] = root(t[1]);
    parent[root(t[1])] = root(t[2]);
  }
  std::map<int, int> ids;
  for (size_t v = 0; v < parent.size(); ++v) {
    const auto [it, inserted] = ids.emplace(root(static_cast<int>(v)), c.count);
    if (inserted) ++c.count;
    c.component.push_back(it->second);
  }
  return c;
}

int unmatched_edges(const Components& c) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : c.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

double signed_volume(const Components& c, int component) {
  double v = 0;
  for (const auto& t : c.triangles) {
    if (c.component[t[0]] != component) continue;
    v += c.positions[t[0]].dot(c.positions[t[1]].cross(c.positions[t[2]])) / 6;
  }
  return v;
}

Eigen::Vector3d centroid(const Components& c, int component) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t v = 0; v < c.positions.size(); ++v) {
    if (c.component[v] == component) sum += c.positions[v], ++n;
  }
  return sum / n;
}

}  // namespace sixpack::data::testing
