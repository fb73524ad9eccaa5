#pragma once
// As-rigid-as-possible surface deformation (Sorkine & Alexa 2007). The energy
//   E(p') = sum_i sum_{j in N(i)} w_ij || (p'_i - p'_j) - R_i (p_i - p_j) ||^2,
// w_ij = (cot a_ij + cot b_ij) / 2, is minimised by alternating a local step (each R_i is the
// rotation nearest to the weighted edge covariance, by SVD) and a global step (a sparse linear
// system L p' = b in the free vertices, factorised once by CHOLMOD and re-solved per iteration).
// Handles (fixed vertices) are eliminated from the system, so they land exactly on their targets.
//
// ARAP runs on a welded mesh (positions only); weld() builds it from a render mesh and
// apply_welded() writes the deformed positions back to every render vertex sharing a position.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/mesh.h"

namespace sixpack::data {

struct WeldedMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> vertex_map;  // render vertex -> welded vertex
};

// Joins render vertices with bitwise equal positions (UV, normal and colour seams).
WeldedMesh weld(const core::Mesh& mesh);
// Moves every render vertex to its welded vertex's new position and recomputes the normals.
void apply_welded(const WeldedMesh& welded, const std::vector<Eigen::Vector3d>& positions,
                  core::Mesh& mesh);

struct Handle {
  int vertex = 0;          // welded vertex index
  Eigen::Vector3d target;  // where it must end up
};

struct ArapOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;  // stop when the largest vertex move in an iteration < tolerance * size
};

class ArapSolver {
 public:
  // Builds the cotangent Laplacian and factorises its free block. Every connected component needs
  // at least one handle (else the system is singular): a core::Error says which one lacks it.
  // Vertices used by no triangle stay where they are.
  ArapSolver(std::vector<Eigen::Vector3d> rest, const std::vector<Eigen::Vector3i>& triangles,
             const std::vector<int>& handle_vertices);
  ~ArapSolver();
  ArapSolver(const ArapSolver&) = delete;
  ArapSolver& operator=(const ArapSolver&) = delete;

  // Deformed positions; `targets` in the order of the constructor's handle_vertices.
  std::vector<Eigen::Vector3d> solve(const std::vector<Eigen::Vector3d>& targets,
                                     const ArapOptions& options = {});
  // ||A x - b|| / ||b|| of the last global step (A = free block of L).
  double last_relative_residual() const;
  int last_iterations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot convenience: solver + solve.
std::vector<Eigen::Vector3d> arap_deform(const WeldedMesh& mesh, const std::vector<Handle>& handles,
                                         const ArapOptions& options = {});

// Area-weighted vertex normals that stay smooth across seams (render vertices sharing a welded
// position and a normal within 60 degrees average together) and sharp across creases.
void compute_normals(const WeldedMesh& welded, core::Mesh& mesh);

}  // namespace sixpack::data
