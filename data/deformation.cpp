#include "data/deformation.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "core/errors.h"

namespace sixpack::data {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

struct Edge {
  int to;
  double weight;
};

// Symmetric cotangent weights w_ij = (cot a + cot b) / 2 as adjacency lists.
std::vector<std::vector<Edge>> cotangent_adjacency(const std::vector<Eigen::Vector3d>& p,
                                                   const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<std::map<int, double>> weights(p.size());
  for (const auto& t : triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      const int k = t[corner], i = t[(corner + 1) % 3], j = t[(corner + 2) % 3];
      const Eigen::Vector3d a = p[i] - p[k], b = p[j] - p[k];
      const double sine = a.cross(b).norm();
      if (sine < 1e-15 * a.squaredNorm() + 1e-300) continue;  // degenerate corner: no weight
      const double half_cot = 0.5 * a.dot(b) / sine;
      weights[i][j] += half_cot;
      weights[j][i] += half_cot;
    }
  }
  std::vector<std::vector<Edge>> adjacency(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    for (const auto& [j, w] : weights[i]) adjacency[i].push_back({j, w});
  }
  return adjacency;
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Throws when a connected component has no handle: its block of L would be singular.
void check_components_anchored(size_t vertex_count, const std::vector<Eigen::Vector3i>& triangles,
                               const std::vector<int>& handles) {
  std::vector<int> parent(vertex_count);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> used(vertex_count, false);
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c) {
      used[t[c]] = true;
      parent[find_root(parent, t[c])] = find_root(parent, t[(c + 1) % 3]);
    }
  }
  std::vector<bool> anchored(vertex_count, false);
  for (int h : handles) anchored[find_root(parent, h)] = true;
  std::vector<int> size(vertex_count, 0);
  for (size_t v = 0; v < vertex_count; ++v) {
    if (used[v]) ++size[find_root(parent, static_cast<int>(v))];
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    const int root = find_root(parent, static_cast<int>(v));
    core::check(!used[v] || anchored[root],
                "ARAP: the connected component of vertex {} ({} vertices) has no handle, so its "
                "linear system would be singular; fix at least one vertex in every component",
                v, size[root]);
  }
}

}  // namespace

struct ArapSolver::Impl {
  std::vector<Eigen::Vector3d> rest;
  std::vector<std::vector<Edge>> adjacency;
  std::vector<int> handles;
  std::vector<int> free_index;  // vertex -> row of the free block, -1 for handles / unused
  std::vector<int> free_vertices;
  SparseMatrix coupling;  // L restricted to (free rows, handle columns)
  SparseMatrix system;    // L restricted to free rows and columns
  Eigen::CholmodSupernodalLLT<SparseMatrix> cholesky;
  double residual = 0;
  int iterations = 0;

  void build() {
    Triplets a, c;
    std::vector<int> handle_column(rest.size(), -1);
    for (size_t h = 0; h < handles.size(); ++h) handle_column[handles[h]] = static_cast<int>(h);
    for (int row_vertex : free_vertices) {
      const int row = free_index[row_vertex];
      double diagonal = 0;
      for (const Edge& e : adjacency[row_vertex]) {
        diagonal += e.weight;
        if (free_index[e.to] >= 0) a.emplace_back(row, free_index[e.to], -e.weight);
        if (handle_column[e.to] >= 0) c.emplace_back(row, handle_column[e.to], -e.weight);
      }
      a.emplace_back(row, row, diagonal);
    }
    const auto n = static_cast<Eigen::Index>(free_vertices.size());
    system.resize(n, n);
    system.setFromTriplets(a.begin(), a.end());
    coupling.resize(n, static_cast<Eigen::Index>(handles.size()));
    coupling.setFromTriplets(c.begin(), c.end());
    cholesky.compute(system);
    core::check(cholesky.info() == Eigen::Success,
                "ARAP: CHOLMOD could not factorise the {}x{} Laplacian (degenerate triangles?)", n,
                n);
  }

  // Local step: R_i = argmin over rotations of sum_j w_ij |(x_i - x_j) - R (p_i - p_j)|^2.
  std::vector<Eigen::Matrix3d> fit_rotations(const std::vector<Eigen::Vector3d>& x) const {
    std::vector<Eigen::Matrix3d> rotations(rest.size(), Eigen::Matrix3d::Identity());
    for (size_t i = 0; i < rest.size(); ++i) {
      if (adjacency[i].empty()) continue;
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const Edge& e : adjacency[i]) {
        covariance += e.weight * (rest[i] - rest[e.to]) * (x[i] - x[e.to]).transpose();
      }
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                                  Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d v = svd.matrixV();
      if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(2) *= -1;  // no reflections
      rotations[i] = v * svd.matrixU().transpose();
    }
    return rotations;
  }

  // Global step: L_ff x_f = b_f - L_fh x_h, b_i = sum_j w_ij / 2 (R_i + R_j)(p_i - p_j).
  void solve_positions(const std::vector<Eigen::Matrix3d>& rotations, const Points& handle_targets,
                       std::vector<Eigen::Vector3d>& x) {
    Points rhs(static_cast<Eigen::Index>(free_vertices.size()), 3);
    for (int i : free_vertices) {
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (const Edge& e : adjacency[i]) {
        b += 0.5 * e.weight * (rotations[i] + rotations[e.to]) * (rest[i] - rest[e.to]);
      }
      rhs.row(free_index[i]) = b.transpose();
    }
    rhs -= coupling * handle_targets;
    const Points solution = cholesky.solve(rhs);
    const double rhs_norm = rhs.norm();
    residual = rhs_norm > 0 ? (system * solution - rhs).norm() / rhs_norm : 0.0;
    for (int i : free_vertices) x[i] = solution.row(free_index[i]).transpose();
  }
};

ArapSolver::ArapSolver(std::vector<Eigen::Vector3d> rest,
                       const std::vector<Eigen::Vector3i>& triangles,
                       const std::vector<int>& handle_vertices)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const int n = static_cast<int>(rest.size());
  std::vector<bool> is_handle(rest.size(), false);
  for (int h : handle_vertices) {
    core::check(h >= 0 && h < n, "ARAP: handle vertex {} outside 0..{}", h, n - 1);
    core::check(!is_handle[h], "ARAP: vertex {} given twice as a handle", h);
    is_handle[h] = true;
  }
  for (const auto& t : triangles) {
    core::check(t.minCoeff() >= 0 && t.maxCoeff() < n, "ARAP: triangle ({}, {}, {}) outside 0..{}",
                t[0], t[1], t[2], n - 1);
  }
  check_components_anchored(rest.size(), triangles, handle_vertices);
  s.rest = std::move(rest);
  s.adjacency = cotangent_adjacency(s.rest, triangles);
  s.handles = handle_vertices;
  s.free_index.assign(s.rest.size(), -1);
  for (int v = 0; v < n; ++v) {
    if (is_handle[v] || s.adjacency[v].empty()) continue;
    s.free_index[v] = static_cast<int>(s.free_vertices.size());
    s.free_vertices.push_back(v);
  }
  s.build();
}

ArapSolver::~ArapSolver() = default;

std::vector<Eigen::Vector3d> ArapSolver::solve(const std::vector<Eigen::Vector3d>& targets,
                                               const ArapOptions& options) {
  Impl& s = *impl_;
  core::check(targets.size() == s.handles.size(), "ARAP: {} targets for {} handles", targets.size(),
              s.handles.size());
  Points handle_targets(static_cast<Eigen::Index>(targets.size()), 3);
  std::vector<Eigen::Vector3d> x = s.rest;
  for (size_t h = 0; h < targets.size(); ++h) {
    handle_targets.row(static_cast<Eigen::Index>(h)) = targets[h].transpose();
    x[s.handles[h]] = targets[h];
  }
  Eigen::AlignedBox3d box;
  for (const auto& p : s.rest) box.extend(p);
  const double stop = options.tolerance * std::max(box.diagonal().norm(), 1e-12);
  // The first global step uses identity rotations (plain Laplacian editing) as the initial guess.
  std::vector<Eigen::Matrix3d> rotations(s.rest.size(), Eigen::Matrix3d::Identity());
  s.solve_positions(rotations, handle_targets, x);
  s.iterations = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    const std::vector<Eigen::Vector3d> previous = x;
    s.solve_positions(s.fit_rotations(x), handle_targets, x);
    s.iterations = it + 1;
    double largest_move = 0;
    for (int i : s.free_vertices)
      largest_move = std::max(largest_move, (x[i] - previous[i]).norm());
    if (largest_move < stop) break;
  }
  return x;
}

double ArapSolver::last_relative_residual() const { return impl_->residual; }
int ArapSolver::last_iterations() const { return impl_->iterations; }

std::vector<Eigen::Vector3d> arap_deform(const WeldedMesh& mesh, const std::vector<Handle>& handles,
                                         const ArapOptions& options) {
  std::vector<int> vertices;
  std::vector<Eigen::Vector3d> targets;
  for (const Handle& h : handles) {
    vertices.push_back(h.vertex);
    targets.push_back(h.target);
  }
  ArapSolver solver(mesh.positions, mesh.triangles, vertices);
  return solver.solve(targets, options);
}

WeldedMesh weld(const core::Mesh& mesh) {
  WeldedMesh out;
  std::map<std::array<float, 3>, int> index;
  for (const auto& p : mesh.positions) {
    const auto [it, inserted] = index.emplace(std::array<float, 3>{p.x(), p.y(), p.z()},
                                              static_cast<int>(out.positions.size()));
    if (inserted) out.positions.push_back(p.cast<double>());
    out.vertex_map.push_back(it->second);
  }
  for (const auto& t : mesh.triangles) {
    out.triangles.emplace_back(out.vertex_map[t[0]], out.vertex_map[t[1]], out.vertex_map[t[2]]);
  }
  return out;
}

void compute_normals(const WeldedMesh& welded, core::Mesh& mesh) {
  std::vector<Eigen::Vector3d> face_sum(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d n =
        (mesh.positions[t[1]].cast<double>() - a).cross(mesh.positions[t[2]].cast<double>() - a);
    for (int c = 0; c < 3; ++c) face_sum[t[c]] += n;  // |n| = 2 area: area weighting
  }
  std::vector<std::vector<int>> members(welded.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    members[welded.vertex_map[v]].push_back(static_cast<int>(v));
  }
  const double cos_crease = 0.5;  // 60 degrees
  mesh.normals.assign(mesh.positions.size(), Eigen::Vector3f::UnitY());
  for (const auto& group : members) {
    for (int v : group) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int u : group) {
        if (face_sum[u].dot(face_sum[v]) > cos_crease * face_sum[u].norm() * face_sum[v].norm()) {
          sum += face_sum[u];
        }
      }
      if (sum.norm() > 0) mesh.normals[v] = sum.normalized().cast<float>();
    }
  }
}

void apply_welded(const WeldedMesh& welded, const std::vector<Eigen::Vector3d>& positions,
                  core::Mesh& mesh) {
  core::check(welded.vertex_map.size() == mesh.positions.size() &&
                  positions.size() == welded.positions.size(),
              "apply_welded: weld map of {} vertices, {} positions, mesh of {} vertices",
              welded.vertex_map.size(), positions.size(), mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    mesh.positions[v] = positions[welded.vertex_map[v]].cast<float>();
  }
  compute_normals(welded, mesh);
}

}  // namespace sixpack::data
