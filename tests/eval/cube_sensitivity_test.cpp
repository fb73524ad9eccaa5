// cube_sensitivity against detectors whose answer is known: keypoints fixed on the object
// (follow 0, no error), keypoints fixed in the search cube (follow 1, error = the perturbation).
#include "eval/cube_sensitivity.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace sixpack::eval
