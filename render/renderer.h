#pragma once
// Offscreen OSMesa rendering of meshes into RGB, metric depth and instance masks.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera.h"
#include "core/mesh.h"
#include "core/se3.h"

namespace sixpack::render {

struct SceneObject {
  const core::Mesh* mesh = nullptr;  // must outlive the render call; GPU buffers cached per mesh
  core::Pose pose;                   // camera from object
  uint8_t instance_id = 0;           // written into the mask; 0 = background
};

struct Light {
  Eigen::Vector3f direction = Eigen::Vector3f(0, 0, 1);  // camera frame, towards the scene
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
};

struct Scene {
  std::vector<SceneObject> objects;
  std::vector<Light> lights;
  Eigen::Vector3f ambient = Eigen::Vector3f::Constant(0.3f);
  Eigen::Vector3f background = Eigen::Vector3f::Zero();  // RGB in [0, 1] where nothing is hit
};

struct RenderedFrame {
  cv::Mat rgb;    // CV_8UC3, RGB order
  cv::Mat depth;  // CV_32FC1, metres (camera z), 0 where nothing is hit
  cv::Mat mask;   // CV_8UC1, instance ids
};

// One OSMesa context (one per thread; not shareable across threads).
class Renderer {
 public:
  explicit Renderer(const core::Intrinsics& intrinsics);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderedFrame render(const Scene& scene);
  const core::Intrinsics& intrinsics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sixpack::render
