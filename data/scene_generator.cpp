#include "data/scene_generator.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "data/mesh_io.h"
#include "data/shape_generator.h"

namespace sixpack::data {

namespace {

using Uniform = std::uniform_real_distribution<double>;

Eigen::Vector3f random_colour(std::mt19937_64& rng, double lo = 0.1, double hi = 0.9) {
  Uniform c(lo, hi);
  return Eigen::Vector3d(c(rng), c(rng), c(rng)).cast<float>();
}

// Two-colour procedural pattern (checker, stripes, blotches or wood grain) plus pixel noise.
cv::Mat random_texture(int size, std::mt19937_64& rng) {
  const Eigen::Vector3f a = random_colour(rng), b = random_colour(rng);
  cv::Mat blend(size, size, CV_32FC1);
  const int pattern = std::uniform_int_distribution<int>(0, 3)(rng);
  const double frequency = Uniform(2, 16)(rng), angle = Uniform(0, std::numbers::pi)(rng);
  cv::Mat blotches(8, 8, CV_32FC1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 64; ++i) blotches.at<float>(i / 8, i % 8) = unit(rng);
  cv::resize(blotches, blotches, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const double x = double(u) / size, y = double(v) / size;
      const double along = x * std::cos(angle) + y * std::sin(angle);
      float& t = blend.at<float>(v, u);
      switch (pattern) {
        case 0:
          t = (int(x * frequency) + int(y * frequency)) % 2;
          break;
        case 1:
          t = std::sin(2 * std::numbers::pi * frequency * along) > 0;
          break;
        case 2:
          t = blotches.at<float>(v, u);
          break;
        default:
          t = 0.5 + 0.5 * std::sin(2 * std::numbers::pi * frequency *
                                   (along + 0.2 * blotches.at<float>(v, u)));
      }
    }
  cv::Mat texture(size, size, CV_8UC3);
  std::uniform_int_distribution<int> grain(-8, 8);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const float t = std::clamp(blend.at<float>(v, u), 0.0f, 1.0f);
      const Eigen::Vector3f c = 255.0f * (a + t * (b - a));
      for (int k = 0; k < 3; ++k)
        texture.at<cv::Vec3b>(v, u)[k] = cv::saturate_cast<uint8_t>(c[k] + grain(rng));
    }
  return texture;
}

// Textured quad through corner, spanned by edges e1, e2 (normal e1 x e2).
std::unique_ptr<core::Mesh> textured_quad(const Eigen::Vector3f& corner, const Eigen::Vector3f& e1,
                                          const Eigen::Vector3f& e2, cv::Mat texture,
                                          const char* name) {
  auto mesh = std::make_unique<core::Mesh>();
  mesh->positions = {corner, corner + e1, corner + e1 + e2, corner + e2};
  mesh->normals.assign(4, e1.cross(e2).normalized());
  mesh->colors.assign(4, Eigen::Vector3f::Ones());
  mesh->uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh->triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh->texture = std::move(texture);
  mesh->name = name;
  return mesh;
}

// Floor-to-ceiling table top and four walls at a random distance.
void add_room(Layout& layout, const SceneSettings& settings, std::mt19937_64& rng) {
  const float d = static_cast<float>(Uniform(1.6, 2.5)(rng)), height = 2.5f;
  const int size = settings.texture_size;
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(),
                        z = Eigen::Vector3f::UnitZ();
  layout.owned.push_back(
      textured_quad({-d, -d, 0}, 2 * d * x, 2 * d * y, random_texture(size, rng), "table"));
  const cv::Mat wall = random_texture(size, rng);  // one paint for the room, normals inwards
  layout.owned.push_back(textured_quad({-d, -d, -0.5f}, 2 * d * y, height * z, wall, "wall"));
  layout.owned.push_back(textured_quad({d, d, -0.5f}, -2 * d * y, height * z, wall, "wall"));
  layout.owned.push_back(textured_quad({d, -d, -0.5f}, -2 * d * x, height * z, wall, "wall"));
  layout.owned.push_back(textured_quad({-d, d, -0.5f}, 2 * d * x, height * z, wall, "wall"));
  for (size_t i = layout.owned.size() - 5; i < layout.owned.size(); ++i)
    layout.objects.push_back({layout.owned[i].get(), core::Pose::identity(), 0});
}

void add_lights(Layout& layout, std::mt19937_64& rng) {
  const int count = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int i = 0; i < count; ++i) {
    const double elevation = Uniform(0.5, 1.5)(rng),
                 azimuth = Uniform(0, 2 * std::numbers::pi)(rng);
    const Eigen::Vector3d from(std::cos(elevation) * std::cos(azimuth),
                               std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const float intensity = static_cast<float>(Uniform(0.35, 0.85)(rng));
    const Eigen::Vector3f tint = random_colour(rng, 0.9, 1.1);
    layout.lights.push_back({(-from).cast<float>(), intensity * tint});
  }
  layout.ambient = Eigen::Vector3f::Constant(static_cast<float>(Uniform(0.2, 0.45)(rng)));
  layout.background = random_colour(rng);
}

// Radius of the mesh's footprint on the table (object x-z plane), metres.
double footprint(const core::Mesh& mesh) {
  const Eigen::Vector3f e = mesh.bounds().sizes();
  return 0.5 * std::hypot(e.x(), e.z());
}

}  // namespace

std::vector<InstanceRecord> source_instances(const InstanceSource& source, const Category& category,
                                             Split split) {
  const InstanceManifest manifest =
      source.manifest.empty() ? split_instances(source.master_seed, source.counts, {category})
                              : read_manifest(source.manifest);
  std::vector<InstanceRecord> out = manifest.select(category.name, split);
  core::check(!out.empty(), "{}: no {} instances of '{}'",
              source.manifest.empty() ? "procedural instance split" : source.manifest,
              split_name(split), category.name);
  return out;
}

core::Mesh load_instance(const InstanceRecord& record) {
  core::Mesh mesh = record.mesh_path.empty()
                        ? generate_instance(category_by_name(record.category), record.seed)
                        : load_mesh(record.mesh_path);
  mesh.name = instance_name(record);
  return mesh;
}

std::string instance_name(const InstanceRecord& record) {
  return fmt::format("{}_{}", record.category, record.seed);
}

render::Scene Layout::view(const core::Pose& camera_from_world) const {
  render::Scene scene;
  for (const auto& o : objects)
    scene.objects.push_back({o.mesh, camera_from_world * o.world_from_object, o.instance_id});
  for (const auto& l : lights)
    scene.lights.push_back({(camera_from_world.R.cast<float>() * l.direction), l.color});
  scene.ambient = ambient;
  scene.background = background;
  return scene;
}

void Layout::release(render::Renderer& renderer) const {
  for (const auto& mesh : owned) renderer.forget(mesh.get());
}

core::Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double roll) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  core::check(right.norm() > 1e-9, "look_at: viewing direction is vertical");
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d world_from_camera;
  world_from_camera << right, down, forward;
  world_from_camera = world_from_camera * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
  core::Pose camera_from_world;
  camera_from_world.R = world_from_camera.transpose();
  camera_from_world.t = -camera_from_world.R * eye;
  return camera_from_world;
}

Eigen::Vector3d orbit_eye(const Eigen::Vector3d& target, double distance, double elevation,
                          double azimuth) {
  return target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                             std::cos(elevation) * std::sin(azimuth),
                                             std::sin(elevation));
}

core::Pose stand_on_table(const core::Mesh& mesh, const Eigen::Vector2d& xy, double yaw) {
  // Object y (up) -> world z, then yaw about world z; the lowest point touches z = 0.
  core::Pose pose;
  pose.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
           Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.t = Eigen::Vector3d(xy.x(), xy.y(), -mesh.bounds().min().y());
  return pose;
}

Layout make_layout(const std::vector<const core::Mesh*>& annotated,
                   const std::vector<const core::Mesh*>& distractors, const SceneSettings& settings,
                   std::mt19937_64& rng) {
  core::check(annotated.size() <= 254, "make_layout: at most 254 annotated instances");
  Layout layout;
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // centre, footprint radius
  double radius = settings.placement_radius;
  const auto place = [&](const core::Mesh* mesh, uint8_t id) {
    const double r = footprint(*mesh);
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    for (int attempt = 0; !placed.empty(); ++attempt) {
      if (attempt > 0 && attempt % 100 == 0) radius *= 1.25;  // crowded: widen the disc
      const double rho = radius * std::sqrt(Uniform(0, 1)(rng)),
                   phi = Uniform(0, 2 * std::numbers::pi)(rng);
      xy = {rho * std::cos(phi), rho * std::sin(phi)};
      bool free = true;
      for (const auto& [c, rc] : placed) free = free && (xy - c).norm() > r + rc + 0.01;
      if (free) break;
    }
    placed.push_back({xy, r});
    layout.objects.push_back(
        {mesh, stand_on_table(*mesh, xy, Uniform(0, 2 * std::numbers::pi)(rng)), id});
  };
  for (size_t i = 0; i < annotated.size(); ++i) place(annotated[i], static_cast<uint8_t>(i + 1));
  for (const core::Mesh* mesh : distractors) place(mesh, 0);
  add_room(layout, settings, rng);
  add_lights(layout, rng);
  return layout;
}

core::Pose random_viewpoint(const Eigen::Vector3d& target, const SceneSettings& settings,
                            std::mt19937_64& rng) {
  Uniform jitter(-settings.look_jitter, settings.look_jitter);
  const Eigen::Vector3d look = target + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  const double distance = Uniform(settings.min_distance, settings.max_distance)(rng);
  const double elevation = Uniform(settings.min_elevation, settings.max_elevation)(rng);
  const double azimuth = Uniform(0, 2 * std::numbers::pi)(rng);
  const double roll = Uniform(-settings.max_roll, settings.max_roll)(rng);
  return look_at(orbit_eye(look, distance, elevation, azimuth), look, roll);
}

void add_occluder(Layout& layout, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                  std::mt19937_64& rng) {
  const Eigen::Vector2d towards = (eye - target).head<2>();
  const Eigen::Vector2d side = Eigen::Vector2d(-towards.y(), towards.x()).normalized();
  const Eigen::Vector2d xy =
      target.head<2>() + Uniform(0.25, 0.5)(rng) * towards + Uniform(-0.08, 0.08)(rng) * side;
  const Eigen::Vector3f half(static_cast<float>(Uniform(0.02, 0.06)(rng)),
                             static_cast<float>(Uniform(0.02, 0.06)(rng)),
                             static_cast<float>(Uniform(0.05, 0.15)(rng)));
  layout.owned.push_back(std::make_unique<core::Mesh>(box_mesh(half, random_colour(rng))));
  core::Pose pose;
  pose.R = Eigen::AngleAxisd(Uniform(0, std::numbers::pi)(rng), Eigen::Vector3d::UnitZ())
               .toRotationMatrix();
  pose.t = Eigen::Vector3d(xy.x(), xy.y(), half.z());
  layout.objects.push_back({layout.owned.back().get(), pose, 0});
}

core::Mesh box_mesh(const Eigen::Vector3f& half, const Eigen::Vector3f& color) {
  core::Mesh mesh;
  mesh.name = "box";
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      // Face corners counter-clockwise seen from outside: u x v = n.
      Eigen::Vector3f u = Eigen::Vector3f::Zero(), v = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1;
      v[(axis + 2) % 3] = sign;
      const int base = static_cast<int>(mesh.positions.size());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        mesh.positions.push_back((n + a * u + b * v).cwiseProduct(half));
        mesh.normals.push_back(n);
        mesh.colors.push_back(color);
      }
      mesh.triangles.push_back({base, base + 1, base + 2});
      mesh.triangles.push_back({base, base + 2, base + 3});
    }
  return mesh;
}

}  // namespace sixpack::data
