#pragma once
// A triangle mesh in metres, in the object's canonical (NOCS) frame. Produced by data/ (assimp
// loader, procedural generator), consumed by render/ and the losses' surface samples.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace sixpack::core {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;    // per vertex, unit length
  std::vector<Eigen::Vector3f> colors;     // per vertex diffuse RGB in [0, 1]
  std::vector<Eigen::Vector2f> uvs;        // per vertex, empty when untextured
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise seen from outside
  cv::Mat texture;                         // CV_8UC3 RGB, empty when untextured
  std::string name;

  Eigen::AlignedBox3f bounds() const;
  size_t vertex_count() const { return positions.size(); }
};

}  // namespace sixpack::core
