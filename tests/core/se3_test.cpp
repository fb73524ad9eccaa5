// core::interpolate: the endpoints, and a point part way along the geodesic; parse_pose refuses
// what is not a pose.
#include "core/se3.h"

#include <gtest/gtest.h>

#include "tests/testing/error_of.h"

namespace sixpack::core {
namespace {

TEST(InterpolateTest, EndpointsAreTheTwoPoses) {
  const Pose a = Pose::from_euler({0.3, -0.2, 0.1}, {0.1, 0.2, 0.8});
  const Pose b = Pose::from_euler({-0.5, 0.4, 1.2}, {-0.1, 0.0, 1.1});
  EXPECT_TRUE(interpolate(a, b, 0.0).R.isApprox(a.R, 1e-12));
  EXPECT_TRUE(interpolate(a, b, 0.0).t.isApprox(a.t, 1e-12));
  EXPECT_TRUE(interpolate(a, b, 1.0).R.isApprox(b.R, 1e-12));
  EXPECT_TRUE(interpolate(a, b, 1.0).t.isApprox(b.t, 1e-12));
}

TEST(InterpolateTest, PartWayTurnsAboutTheSameAxis) {
  // From identity to 90 degrees about z, a quarter of the way is 22.5 degrees about z; the
  // translation is a quarter of the way along the segment.
  const Pose a;
  const Pose b = Pose::from_euler({0.0, 0.0, M_PI / 2}, {0.4, 0.0, -0.8});
  const Pose q = interpolate(a, b, 0.25);
  const Pose expected = Pose::from_euler({0.0, 0.0, M_PI / 8}, {0.1, 0.0, -0.2});
  EXPECT_TRUE(q.R.isApprox(expected.R, 1e-12));
  EXPECT_TRUE(q.t.isApprox(expected.t, 1e-12));
  EXPECT_NEAR(rotation_angle(a.R, q.R) + rotation_angle(q.R, b.R), M_PI / 2, 1e-12);
}

TEST(InterpolateTest, IdenticalPosesStayPut) {
  const Pose a = Pose::from_euler({0.3, -0.2, 0.1}, {0.1, 0.2, 0.8});
  const Pose q = interpolate(a, a, 0.5);
  EXPECT_TRUE(q.R.allFinite());
  EXPECT_TRUE(q.R.isApprox(a.R, 1e-12));
}

TEST(WithoutTwistTest, DropsTheTurnAboutTheAxisOnly) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2).normalized();
  const Eigen::Matrix3d twist = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  // A turn about an axis normal to `axis` is all swing.
  const Eigen::Matrix3d swing =
      Eigen::AngleAxisd(0.4, axis.cross(Eigen::Vector3d::UnitX()).normalized()).toRotationMatrix();
  EXPECT_TRUE(without_twist(twist, axis).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(without_twist(swing, axis).isApprox(swing, 1e-12));
  EXPECT_TRUE(without_twist(swing * twist, axis).isApprox(swing, 1e-12));
  EXPECT_TRUE(without_twist(Eigen::Matrix3d::Identity(), axis).isIdentity(1e-12));
}

TEST(ParsePoseTest, RefusesWhatIsNotAPoseADepthImageCouldShow) {
  EXPECT_TRUE(
      parse_pose("1 0 0 0 0 1 0 0 0 0 1 4 0 0 0 1", "--pose").t.isApprox(Eigen::Vector3d(0, 0, 4)));
  EXPECT_EQ(
      sixpack::testing::error_of([] { parse_pose("1 0 0 0 0 1 0 0 0 0 1 4 0 0 1 1", "--pose"); }),
      "--pose: the bottom row of a 4x4 pose must be 0 0 0 1, got 0 0 1 1");
  EXPECT_EQ(
      sixpack::testing::error_of([] { parse_pose("1 0 0 0 1 0 0 0 1 | 0 0 1e30", "--pose"); }),
      "--pose: the translation: (0, 0, 1e+30) m is beyond the 65.535 m a depth image can see");
  EXPECT_EQ(sixpack::testing::error_of([] { parse_pose("1 0 0 0 1 0 0 0 1 | 0 inf 1", "--pose"); }),
            "--pose: pose: element 10: expected a finite number, got inf");
}

}  // namespace
}  // namespace sixpack::core
