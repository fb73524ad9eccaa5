#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "data/scene_generator.h"
#include "data/sequences.h"
#include "render/renderer.h"

namespace sixpack::data {
namespace {

TEST(LookAt, TargetAtImageCentreAndWorldUpIsImageUp) {
  const core::Intrinsics k;
  const Eigen::Vector3d eye(0.7, -0.4, 0.5), target(0.05, 0.1, 0.02);
  for (double roll : {0.0, 0.3}) {
    const core::Pose camera = look_at(eye, target, roll);
    EXPECT_NEAR((camera.R.transpose() * camera.R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(camera.R.determinant(), 1, 1e-12);
    const Eigen::Vector3d t = camera.apply(target);
    EXPECT_NEAR(t.x(), 0, 1e-12);
    EXPECT_NEAR(t.y(), 0, 1e-12);
    EXPECT_NEAR(t.z(), (target - eye).norm(), 1e-12);
    EXPECT_NEAR(camera.apply(eye).norm(), 0, 1e-12);
    // A point above the target appears above it (smaller v); roll turns that direction.
    const Eigen::Vector2d up = k.project(camera.apply(target + Eigen::Vector3d(0, 0, 0.01))) -
                               k.project(camera.apply(target));
    EXPECT_LT(up.y(), 0);
    EXPECT_NEAR(std::atan2(-up.x(), -up.y()), roll, 1e-2);
  }
}

TEST(OrbitEye, DistanceAndElevation) {
  const Eigen::Vector3d target(0.1, 0.2, 0.0);
  const Eigen::Vector3d eye = orbit_eye(target, 0.8, 0.5, 2.0);
  EXPECT_NEAR((eye - target).norm(), 0.8, 1e-12);
  EXPECT_NEAR(std::asin((eye - target).z() / 0.8), 0.5, 1e-12);
}

TEST(StandOnTable, ObjectUpIsWorldUpAndTheBottomTouches) {
  const core::Mesh box = box_mesh({0.03f, 0.05f, 0.02f}, {1, 0, 0});
  const core::Pose pose = stand_on_table(box, {0.2, -0.1}, 0.7);
  EXPECT_NEAR((pose.R * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  double lowest = 1e9;
  for (const auto& p : box.positions) lowest = std::min(lowest, pose.apply(p.cast<double>()).z());
  EXPECT_NEAR(lowest, 0, 1e-7);
  EXPECT_NEAR(pose.t.x(), 0.2, 1e-12);
  EXPECT_NEAR(pose.t.y(), -0.1, 1e-12);
}

TEST(BoxMesh, OutwardCounterClockwiseFaces) {
  const core::Mesh box = box_mesh({0.1f, 0.2f, 0.3f}, {0, 1, 0});
  ASSERT_EQ(box.triangles.size(), 12u);
  double volume = 0;  // divergence theorem: positive only if every face winds outward
  for (const auto& t : box.triangles) {
    const Eigen::Vector3f a = box.positions[t[0]], b = box.positions[t[1]], c = box.positions[t[2]];
    volume += a.dot(b.cross(c)) / 6.0;
    EXPECT_GT((b - a).cross(c - a).dot(box.normals[t[0]]), 0);
  }
  EXPECT_NEAR(volume, 0.2 * 0.4 * 0.6, 1e-6);
}

TEST(MakeLayout, ObjectsDoNotOverlapAndCarryTheirIds) {
  std::vector<core::Mesh> meshes;
  meshes.reserve(8);
  for (int i = 0; i < 8; ++i) meshes.push_back(box_mesh({0.05f, 0.05f, 0.05f}, {1, 1, 1}));
  std::vector<const core::Mesh*> annotated, distractors;
  for (int i = 0; i < 8; ++i) (i < 5 ? annotated : distractors).push_back(&meshes[i]);
  std::mt19937_64 rng(11);
  const Layout layout = make_layout(annotated, distractors, SceneSettings{}, rng);
  ASSERT_GE(layout.objects.size(), 8u + 5u);  // + table and four walls
  EXPECT_GE(layout.lights.size(), 1u);
  const double footprint = 0.05 * std::sqrt(2.0);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(layout.objects[i].instance_id, i < 5 ? i + 1 : 0);
    EXPECT_EQ(layout.objects[i].mesh, &meshes[i]);
    for (int j = 0; j < i; ++j)
      EXPECT_GT((layout.objects[i].world_from_object.t - layout.objects[j].world_from_object.t)
                    .head<2>()
                    .norm(),
                2 * footprint);
  }
  EXPECT_NEAR(layout.objects[0].world_from_object.t.head<2>().norm(), 0, 1e-12);
}

TEST(MakeLayout, RenderedTargetIsSeenWhereItIs) {
  const core::Intrinsics k{300, 300, 79.5, 59.5, 160, 120};
  render::Renderer renderer(k);
  const core::Mesh box = box_mesh({0.05f, 0.05f, 0.05f}, {1, 0, 0});
  std::mt19937_64 rng(3);
  const Layout layout = make_layout({&box}, {}, SceneSettings{}, rng);
  const Eigen::Vector3d centre = layout.objects[0].world_from_object.t;
  const core::Pose camera = look_at(orbit_eye(centre, 0.8, 0.6, 1.0), centre);
  const render::RenderedFrame frame = renderer.render(layout.view(camera));
  EXPECT_EQ(frame.mask.at<uint8_t>(60, 80), 1);
  EXPECT_EQ(frame.mask.at<uint8_t>(2, 2), 0);    // table or wall
  EXPECT_GT(frame.depth.at<float>(2, 2), 0.0f);  // the room closes the background
  // The box surface at the centre ray is in front of the centre, by at most its half diagonal.
  const float d = frame.depth.at<float>(60, 80);
  EXPECT_LT(d, 0.8);
  EXPECT_GT(d, 0.8 - 0.05 * std::sqrt(3.0));
  layout.release(renderer);
}

TEST(RandomViewpoint, WithinTheConfiguredRanges) {
  const SceneSettings s;
  std::mt19937_64 rng(2);
  const Eigen::Vector3d target(0, 0, 0.05);
  double nearest = 1e9, farthest = 0, min_azimuth = 1e9, max_azimuth = -1e9;
  for (int i = 0; i < 50; ++i) {
    const core::Pose camera = random_viewpoint(target, s, rng);
    const Eigen::Vector3d eye = camera.inverse().t;
    nearest = std::min(nearest, (eye - target).norm());
    farthest = std::max(farthest, (eye - target).norm());
    min_azimuth = std::min(min_azimuth, std::atan2(eye.y(), eye.x()));
    max_azimuth = std::max(max_azimuth, std::atan2(eye.y(), eye.x()));
    const double jitter = std::sqrt(3.0) * s.look_jitter;
    EXPECT_GT((eye - target).norm(), s.min_distance - jitter);
    EXPECT_LT((eye - target).norm(), s.max_distance + jitter);
    EXPECT_GT(eye.z(), target.z() + s.min_distance * std::sin(s.min_elevation) - jitter);
    EXPECT_LT(camera.apply(target).head<2>().norm() / camera.apply(target).z(), 0.15);
  }
  // The viewpoints vary: distance over much of its range, azimuth around the object.
  EXPECT_GT(farthest - nearest, 0.5 * (s.max_distance - s.min_distance));
  EXPECT_GT(max_azimuth - min_azimuth, 3.0);
}

TEST(CameraTrajectory, SmoothHandHeldOrbitDeterministicPerSeed) {
  SequenceSettings s;
  s.frames = 300;
  const Eigen::Vector3d centre(0, 0, 0.05);
  std::mt19937_64 a(9), b(9);
  const std::vector<core::Pose> poses = camera_trajectory(s, centre, a);
  ASSERT_EQ(poses.size(), 300u);
  double path = 0, max_step = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d eye = poses[i].inverse().t;
    const double margin = s.look_wander + 5 * s.shake;
    EXPECT_GT((eye - centre).norm(), s.min_distance - margin);
    EXPECT_LT((eye - centre).norm(), s.max_distance + margin);
    EXPECT_GT(eye.z(), 0.1);
    // The centre stays roughly in view.
    const Eigen::Vector3d c = poses[i].apply(centre);
    EXPECT_LT(c.head<2>().norm() / c.z(), 0.35);
    if (i == 0) continue;
    const double step = (eye - poses[i - 1].inverse().t).norm();
    path += step;
    max_step = std::max(max_step, step);
    EXPECT_LT(core::rotation_angle(poses[i].R, poses[i - 1].R), 0.05);  // < 3 deg per frame
  }
  EXPECT_LT(max_step, 0.05);  // < 1.5 m/s
  EXPECT_GT(path, 0.5);       // it does orbit
  const std::vector<core::Pose> again = camera_trajectory(s, centre, b);
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(poses[i].matrix(), again[i].matrix());
}

}  // namespace
}  // namespace sixpack::data
