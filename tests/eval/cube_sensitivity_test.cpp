// cube_sensitivity against detectors whose answer is known: keypoints fixed on the object
// (follow 0, no error), keypoints fixed in the search cube (follow 1, error = the perturbation).
// view_change likewise: keypoints on the object measure the whole turn, keypoints that keep the
// camera's axes measure none of it.
#include "eval/cube_sensitivity.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <string>

namespace sixpack::eval {
namespace {

Keypoints object_points() {
  Keypoints k(4, 3);
  k << 0.05, 0, 0, 0, 0.04, 0, 0, 0, 0.03, 0.02, -0.03, 0.01;
  return k;
}

Keypoints mapped(const core::Pose& pose) {
  Keypoints k = object_points();
  for (int i = 0; i < k.rows(); ++i) k.row(i) = pose.apply(k.row(i).transpose()).transpose();
  return k;
}

// Views without images: the test detectors read only the poses.
std::vector<GtView> views() {
  std::vector<GtView> v(2);
  v[0].pose = core::Pose::from_euler({0.3, -0.2, 0.1}, {0.05, 0, 0.7});
  v[1].pose = core::Pose::from_euler({-1.0, 0.5, 2.0}, {-0.1, 0.05, 0.9});
  return v;
}

// The object's pose as the test's views give it, whatever the cube.
KeypointDetector on_the_object(const core::Pose& truth) {
  return [truth](const cv::Mat&, const cv::Mat&, const core::Pose&, const Eigen::Vector3d&,
                 bool) -> std::optional<Keypoints> { return mapped(truth); };
}

// Where the cube is, whatever the object.
KeypointDetector in_the_cube() {
  return [](const cv::Mat&, const cv::Mat&, const core::Pose& cube, const Eigen::Vector3d&,
            bool) -> std::optional<Keypoints> { return mapped(cube); };
}

TEST(CubeSensitivity, KeypointsOnTheObjectIgnoreTheCube) {
  for (const GtView& view : views()) {
    const auto rows = cube_sensitivity(on_the_object(view.pose), {view}, {});
    ASSERT_EQ(rows.size(), CubeProbe{}.turns_deg.size() + CubeProbe{}.shifts_cm.size());
    for (const SensitivityRow& r : rows) {
      EXPECT_NEAR(r.follow, 0, 1e-9);
      EXPECT_NEAR(r.rotation_error_deg, 0, 1e-5);
      EXPECT_NEAR(r.translation_error_cm, 0, 1e-9);
      EXPECT_EQ(r.samples, CubeProbe{}.directions);
    }
  }
}

TEST(CubeSensitivity, KeypointsInTheCubeFollowItAll) {
  const auto rows = cube_sensitivity(in_the_cube(), views(), {});
  for (const SensitivityRow& r : rows) {
    if (r.size == 0) continue;
    EXPECT_NEAR(r.follow, 1, 1e-9) << r.size;
    EXPECT_EQ(r.samples, 2 * CubeProbe{}.directions);
    if (r.shift) {
      EXPECT_NEAR(r.translation_error_cm, r.size, 1e-9);
      EXPECT_NEAR(r.rotation_error_deg, 0, 1e-5);
    } else {
      EXPECT_NEAR(r.rotation_error_deg, r.size, 1e-6);
      // A turn about the object's centre, which is the cube's: the centre stays.
      EXPECT_NEAR(r.translation_error_cm, 0, 1e-9);
    }
  }
}

TEST(CubeSensitivity, SymmetricObjectsCountOnlyTheSwingOfTheirAxis) {
  // A turn of the cube about the object's own y axis cannot show on a symmetric body: the cube
  // follower's error is then only the swing its turns give the y axis, below the turn itself.
  CubeProbe probe;
  probe.symmetric = true;
  probe.turns_deg = {30};
  probe.shifts_cm = {};
  probe.directions = 16;
  const auto rows = cube_sensitivity(in_the_cube(), views(), probe);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].follow, 1, 1e-9);
  EXPECT_LT(rows[0].rotation_error_deg, 30 - 1e-3);
  EXPECT_GT(rows[0].rotation_error_deg, 0);
}

TEST(CubeSensitivity, EmptyCubesAreSkippedAndTheTableNamesEveryRow) {
  const KeypointDetector nothing = [](const cv::Mat&, const cv::Mat&, const core::Pose&,
                                      const Eigen::Vector3d&,
                                      bool) -> std::optional<Keypoints> { return std::nullopt; };
  const auto rows = cube_sensitivity(nothing, views(), {});
  for (const SensitivityRow& r : rows) EXPECT_EQ(r.samples, 0);
  const std::string table = format_sensitivity(cube_sensitivity(in_the_cube(), views(), {}));
  EXPECT_NE(table.find("| turned 18 ° | 1.00 | 18.00 | 0.00 | 8 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| shifted 2 cm | 1.00 | 0.00 | 2.00 | 8 |"), std::string::npos) << table;
}

// The start's view with the object turned by `apart` degrees about a camera axis (x for even
// tracks, y for odd ones) and moved 1 mm per frame; nothing past frame 100.
std::optional<GtView> turned_later(const GtView& start, int apart) {
  if (start.frame + apart > 100) return std::nullopt;
  GtView later = start;
  const Eigen::Vector3d axis =
      start.track % 2 == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  later.pose.R = Eigen::AngleAxisd(apart * std::numbers::pi / 180, axis) * start.pose.R;
  later.pose.t += Eigen::Vector3d(0.001 * apart, 0, 0);
  later.frame += apart;
  return later;
}

std::vector<GtView> tracked_views() {
  std::vector<GtView> v = views();
  v[1].track = 1;
  v[1].frame = 80;  // 30 frames apart runs past the end of its track
  return v;
}

// Keypoints at the cube's centre in the camera's axes: they keep to the view.
KeypointDetector in_camera_axes() {
  return [](const cv::Mat&, const cv::Mat&, const core::Pose& cube, const Eigen::Vector3d&,
            bool) -> std::optional<Keypoints> {
    return mapped(core::Pose{Eigen::Matrix3d::Identity(), cube.t});
  };
}

TEST(ViewChange, KeypointsOnTheObjectMeasureTheWholeTurn) {
  // With the cube at GT, keypoints fixed in the cube are fixed on the object.
  const auto rows =
      view_change(in_the_cube(), tracked_views(), turned_later, {.frames_apart = {5, 30}});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].samples, 2);
  EXPECT_EQ(rows[1].samples, 1);
  EXPECT_NEAR(rows[0].object_turn_deg, 5, 1e-9);
  EXPECT_NEAR(rows[1].object_turn_deg, 30, 1e-9);
  for (const ViewChangeRow& r : rows) {
    EXPECT_NEAR(r.measured_share, 1, 1e-9);
    EXPECT_NEAR(r.rotation_error_deg, 0, 1e-5);
    EXPECT_NEAR(r.translation_error_cm, 0, 1e-9);
  }
}

TEST(ViewChange, KeypointsThatKeepToTheViewMeasureNoTurn) {
  const auto rows =
      view_change(in_camera_axes(), tracked_views(), turned_later, {.frames_apart = {5, 30}});
  for (const ViewChangeRow& r : rows) {
    EXPECT_NEAR(r.measured_share, 0, 1e-9);
    EXPECT_NEAR(r.rotation_error_deg, r.object_turn_deg, 1e-6);
    EXPECT_NEAR(r.translation_error_cm, 0, 1e-9);  // the centre is still found
  }
  const std::string table = format_view_change(rows);
  EXPECT_NE(table.find("| 30 frames | 30.00 | 0.00 | 30.00 | 0.00 | 1 |"), std::string::npos)
      << table;
}

TEST(ViewChange, SymmetricObjectsCountOnlyTheSwingOfTheirAxis) {
  // A turn about the object's own y axis shows nothing on a symmetric body, whatever is measured.
  const auto about_own_axis = [](const GtView& start, int apart) -> std::optional<GtView> {
    GtView later = start;
    later.pose.R =
        start.pose.R * Eigen::AngleAxisd(apart * std::numbers::pi / 180, Eigen::Vector3d::UnitY());
    return later;
  };
  const auto rows = view_change(in_camera_axes(), views(), about_own_axis,
                                {.frames_apart = {30}, .symmetric = true});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].samples, 2);
  EXPECT_NEAR(rows[0].object_turn_deg, 0, 1e-6);
  EXPECT_NEAR(rows[0].rotation_error_deg, 0, 1e-5);
}

}  // namespace
}  // namespace sixpack::eval
