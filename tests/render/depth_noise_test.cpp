#include "render/depth_noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"

namespace sixpack::render {
namespace {

// Depth map of the plane {X : n . X = d} seen by the default NOCS camera.
cv::Mat plane_depth(const core::Intrinsics& k, const Eigen::Vector3d& n, double d) {
  cv::Mat depth(k.height, k.width, CV_32FC1);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      depth.at<float>(v, u) = static_cast<float>(d / n.dot(ray));
    }
  }
  return depth;
}

DepthNoiseOptions only_axial() {
  DepthNoiseOptions o;
  o.lateral_sigma_px = 0;
  o.baseline = 0;
  o.edge_dropout = 0;
  o.grazing_dropout = 0;
  return o;
}

DepthNoiseOptions nothing_but(void (*enable)(DepthNoiseOptions&)) {
  DepthNoiseOptions o = only_axial();
  o.axial_base = o.axial_quadratic = 0;
  enable(o);
  return o;
}

struct Stats {
  double mean = 0, std = 0;
  int valid = 0;
};

Stats error_stats(const cv::Mat& noisy, const cv::Mat& clean) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < static_cast<int>(clean.total()); ++i) {
    const float z = noisy.at<float>(i);
    if (z <= 0) continue;
    const double e = z - clean.at<float>(i);
    sum += e;
    sum2 += e * e;
    ++s.valid;
  }
  s.mean = sum / s.valid;
  s.std = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

TEST(DepthNoise, AxialSigmaFollowsNguyen) {
  const DepthNoiseOptions o;
  EXPECT_DOUBLE_EQ(axial_sigma(o, 0.4), 0.0012);
  EXPECT_NEAR(axial_sigma(o, 1.0), 0.0012 + 0.0019 * 0.36, 1e-12);
}

TEST(DepthNoise, DisabledLeavesDepthUntouched) {
  const core::Intrinsics k;
  const cv::Mat clean = plane_depth(k, Eigen::Vector3d(0.2, 0.1, -1).normalized(), -1.0);
  DepthNoiseOptions o;
  o.enabled = false;
  EXPECT_EQ(cv::norm(add_depth_noise(clean, k, o, 3), clean, cv::NORM_INF), 0);
}

TEST(DepthNoise, SameSeedSameNoiseOtherSeedOtherNoise) {
  const core::Intrinsics k;
  const cv::Mat clean = plane_depth(k, Eigen::Vector3d(0.3, 0.1, -1).normalized(), -0.9);
  const DepthNoiseOptions o;
  const cv::Mat a = add_depth_noise(clean, k, o, 42);
  EXPECT_EQ(cv::norm(a, add_depth_noise(clean, k, o, 42), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, add_depth_noise(clean, k, o, 43), cv::NORM_INF), 1e-4);
}

TEST(DepthNoise, AxialNoiseOnAPlaneAtOneMetreHasSigmaZ) {
  const core::Intrinsics k;
  const cv::Mat clean(k.height, k.width, CV_32FC1, cv::Scalar(1.0));
  const Stats s = error_stats(add_depth_noise(clean, k, only_axial(), 7), clean);
  EXPECT_EQ(s.valid, k.width * k.height);
  EXPECT_NEAR(s.mean, 0.0, 2e-5);
  EXPECT_NEAR(s.std, axial_sigma(only_axial(), 1.0), 0.02 * axial_sigma(only_axial(), 1.0));
}

TEST(DepthNoise, FullModelNoiseOnAPlaneAtOneMetreIsWithinTwentyPercentOfSigmaZ) {
  const core::Intrinsics k;
  const cv::Mat clean(k.height, k.width, CV_32FC1, cv::Scalar(1.0));
  const DepthNoiseOptions o;
  const Stats s = error_stats(add_depth_noise(clean, k, o, 8), clean);
  EXPECT_GT(s.valid, 0.99 * k.width * k.height);  // a fronto-parallel plane has no edges
  EXPECT_NEAR(s.std, axial_sigma(o, 1.0), 0.2 * axial_sigma(o, 1.0));
}

TEST(DepthNoise, ARegionGetsReadingsAndTheRestOfTheImageNone) {
  const core::Intrinsics k;
  const cv::Mat clean(k.height, k.width, CV_32FC1, cv::Scalar(1.0));
  const cv::Rect region(100, 50, 80, 60);
  const cv::Mat noisy = add_depth_noise(clean, k, only_axial(), 9, region);
  cv::Mat outside = noisy.clone();
  outside(region).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  const Stats s = error_stats(noisy(region).clone(), clean(region).clone());
  EXPECT_EQ(s.valid, region.area());
  EXPECT_NEAR(s.std, axial_sigma(only_axial(), 1.0), 0.1 * axial_sigma(only_axial(), 1.0));
  // A region reaching past the image is clipped to it.
  const cv::Mat corner =
      add_depth_noise(clean, k, only_axial(), 9, cv::Rect(k.width - 10, -5, 40, 20));
  EXPECT_EQ(cv::countNonZero(corner), 10 * 15);
}

TEST(DepthNoise, QuantisationSnapsToDisparitySteps) {
  const core::Intrinsics k;
  const cv::Mat clean = plane_depth(k, Eigen::Vector3d(0.4, 0.0, -1).normalized(), -0.8);
  const DepthNoiseOptions o = nothing_but([](DepthNoiseOptions& o) { o.baseline = 0.075; });
  const cv::Mat noisy = add_depth_noise(clean, k, o, 1);
  const double scale = 8 * k.fx * 0.075;
  for (int i = 0; i < static_cast<int>(clean.total()); i += 97) {
    const double z = clean.at<float>(i);
    EXPECT_NEAR(noisy.at<float>(i), scale / std::round(scale / z), 1e-6 * z);
  }
}

TEST(DepthNoise, LateralJitterMovesAboutAThirdOfThePixelsSideways) {
  core::Intrinsics k;
  cv::Mat ramp(k.height, k.width, CV_32FC1);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) ramp.at<float>(v, u) = 1.0f + 1e-4f * u;  // varies in u
  }
  const DepthNoiseOptions o = nothing_but([](DepthNoiseOptions& o) { o.lateral_sigma_px = 0.5; });
  const cv::Mat noisy = add_depth_noise(ramp, k, o, 5);
  int moved = 0, total = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 2; u < k.width - 2; ++u) {
      moved += noisy.at<float>(v, u) != ramp.at<float>(v, u);
      ++total;
    }
  }
  // P(round(N(0, 0.5)) != 0) = P(|N(0, 1)| > 1) = 0.3173.
  EXPECT_NEAR(static_cast<double>(moved) / total, 0.3173, 0.01);
}

TEST(DepthNoise, EdgeDropoutHitsOnlyPixelsBesideADepthJumpAndKeepsHoles) {
  const core::Intrinsics k;
  cv::Mat step(k.height, k.width, CV_32FC1, cv::Scalar(0.8));
  step.colRange(k.width / 2, k.width).setTo(1.2);
  step.rowRange(0, 10).setTo(0);  // a hole strip
  const DepthNoiseOptions always = nothing_but([](DepthNoiseOptions& o) { o.edge_dropout = 1; });
  const cv::Mat noisy = add_depth_noise(step, k, always, 2);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const bool beside_jump = u == k.width / 2 - 1 || u == k.width / 2 || v == 10;
      const float expected = v < 10 || beside_jump ? 0.0f : step.at<float>(v, u);
      ASSERT_EQ(noisy.at<float>(v, u), expected) << u << ", " << v;
    }
  }
  const DepthNoiseOptions half = nothing_but([](DepthNoiseOptions& o) { o.edge_dropout = 0.5; });
  const cv::Mat column = add_depth_noise(step, k, half, 2).col(k.width / 2).rowRange(11, k.height);
  EXPECT_NEAR(static_cast<double>(cv::countNonZero(column == 0)) / column.rows, 0.5, 0.1);
}

TEST(DepthNoise, GrazingDropoutFollowsTheViewAngle) {
  const core::Intrinsics k;
  const DepthNoiseOptions o = nothing_but([](DepthNoiseOptions& o) { o.grazing_dropout = 1; });
  for (double tilt_deg : {30.0, 82.0}) {
    const double tilt = tilt_deg * M_PI / 180;
    const Eigen::Vector3d n(std::sin(tilt), 0, -std::cos(tilt));
    const cv::Mat clean = plane_depth(k, n, -std::cos(tilt));
    const cv::Mat noisy = add_depth_noise(clean, k, o, 4);
    int dropped = 0;
    for (int v = 1; v + 1 < k.height; ++v) {
      for (int u = 1; u + 1 < k.width; ++u) {
        // Depth varies with u only; past the horizon the synthetic plane has no valid depth.
        const bool seen = clean.at<float>(v, u - 1) > 0 && clean.at<float>(v, u + 1) > 0 &&
                          clean.at<float>(v, u + 1) < 5;
        if (!seen) continue;
        const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const double angle = std::acos(std::abs(n.dot(ray.normalized())));
        if (std::abs(angle - o.grazing_angle) < 0.01) continue;  // finite-difference slack
        ASSERT_EQ(noisy.at<float>(v, u) == 0, angle > o.grazing_angle) << tilt_deg << ": " << u;
        dropped += noisy.at<float>(v, u) == 0;
      }
    }
    if (tilt_deg > 80) {
      EXPECT_GT(dropped, 50 * k.height);  // columns from ~u = 300 to the horizon
    }
  }
}

TEST(DepthNoise, RejectsBadInput) {
  const core::Intrinsics k;
  DepthNoiseOptions o;
  EXPECT_THROW(add_depth_noise(cv::Mat(k.height, k.width, CV_16UC1), k, o, 0), core::Error);
  EXPECT_THROW(add_depth_noise(cv::Mat(10, 10, CV_32FC1), k, o, 0), core::Error);
  o.edge_dropout = 1.5;
  EXPECT_THROW(add_depth_noise(cv::Mat(k.height, k.width, CV_32FC1), k, o, 0), core::Error);
}

}  // namespace
}  // namespace sixpack::render
