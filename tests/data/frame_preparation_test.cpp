#include "data/frame_preparation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "core/errors.h"

namespace sixpack::data {
namespace {

// Depth of a sphere (centre c, radius r, camera frame) in front of a far wall, computed per pixel
// centre by ray casting: the analytic ground truth for the sampled points.
cv::Mat sphere_depth(const core::Intrinsics& k, const Eigen::Vector3d& c, double r,
                     double wall = 3.0) {
  cv::Mat depth(k.height, k.width, CV_32FC1, cv::Scalar(wall));
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = k.back_project(u, v, 1.0);
      // |z ray - c|^2 = r^2  ->  a z^2 - 2 b z + (|c|^2 - r^2) = 0, nearest root.
      const double a = ray.squaredNorm(), b = ray.dot(c),
                   disc = b * b - a * (c.squaredNorm() - r * r);
      if (disc >= 0) depth.at<float>(v, u) = static_cast<float>((b - std::sqrt(disc)) / a);
    }
  return depth;
}

// Colour-coded image: R = u, G = v (the crops in these tests stay inside [0, 255]).
cv::Mat coordinate_image(const core::Intrinsics& k) {
  cv::Mat rgb(k.height, k.width, CV_8UC3);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(u % 256, v % 256, 77);
  return rgb;
}

struct SphereFixture : ::testing::Test {
  core::Intrinsics k;
  Eigen::Vector3d centre{-0.17, -0.04, 0.7};  // projects near pixel (180, 210)
  double radius = 0.05;
  core::Pose prior = core::Pose::from_euler({0.3, -0.2, 0.5}, centre);
  Eigen::Vector3d extents = Eigen::Vector3d::Constant(2 * radius);
  FrameSettings settings;
  std::mt19937_64 rng{7};
};

TEST_F(SphereFixture, PointsLieOnTheNormalisedSphere) {
  const auto frame = prepare_frame(coordinate_image(k), sphere_depth(k, centre, radius), k, prior,
                                   extents, settings, rng);
  ASSERT_TRUE(frame.has_value());
  EXPECT_DOUBLE_EQ(frame->scale, 0.5 * 1.3 * 2 * radius);
  ASSERT_EQ(frame->points.shape(), (core::Shape{500, 3}));
  EXPECT_GT(frame->observed_points, 500);
  std::set<std::tuple<float, float, float>> distinct;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p = frame->points.matrix().row(i).transpose().cast<double>();
    EXPECT_LE(p.cwiseAbs().maxCoeff(), 1.0);
    // The prior sits at the sphere's centre, so |p| = r / scale = 1 / 1.3 in any orientation.
    EXPECT_NEAR(p.norm(), 1.0 / 1.3, 1e-5);
    // Back in the camera frame the point lies on the sphere's visible side (normal facing us).
    const Eigen::Vector3d x = frame->to_camera(p);
    EXPECT_NEAR((x - centre).norm(), radius, 1e-6);
    EXPECT_LT((x - centre).dot(x), 0.0);
    distinct.insert({float(p.x()), float(p.y()), float(p.z())});
  }
  EXPECT_EQ(distinct.size(), 500u);  // sampled without replacement
}

TEST_F(SphereFixture, CubeWithTheCamerasAxesIgnoresThePriorsTurn) {
  settings.cube_turns_with_prior = false;
  const cv::Mat rgb = coordinate_image(k);
  const cv::Mat depth = sphere_depth(k, centre, radius);
  const core::Pose turned_other_way = core::Pose::from_euler({-0.6, 0.4, 1.1}, centre);
  std::mt19937_64 same_rng = rng;
  const auto a = prepare_frame(rgb, depth, k, prior, extents, settings, rng);
  const auto b = prepare_frame(rgb, depth, k, turned_other_way, extents, settings, same_rng);
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_TRUE(a->prior.R.isIdentity(0.0));
  EXPECT_EQ(a->prior.t, centre);
  EXPECT_EQ(a->points.matrix(), b->points.matrix());
  EXPECT_EQ(a->pixel_index, b->pixel_index);
  // It is the paper's cube at the prior's centre with the camera's axes.
  FrameSettings paper = settings;
  paper.cube_turns_with_prior = true;
  std::mt19937_64 third_rng{7};
  const auto c = prepare_frame(rgb, depth, k, core::Pose{Eigen::Matrix3d::Identity(), centre},
                               extents, paper, third_rng);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(a->points.matrix(), c->points.matrix());
}

TEST_F(SphereFixture, PixelIndicesPointAtTheSampledPixels) {
  settings.num_points = 300;
  const cv::Mat depth = sphere_depth(k, centre, radius);
  const auto frame = prepare_frame(coordinate_image(k), depth, k, prior, extents, settings, rng);
  ASSERT_TRUE(frame.has_value());
  const cv::Mat crop = denormalise_crop(frame->rgb);
  ASSERT_EQ(crop.rows, 64);
  // The crop spans under 2 * 1.3 * r * sqrt(3) * f / (z - 1.3 r sqrt(3)) ~ 230 px, so a crop
  // pixel's centre is within ~1.8 px of any image pixel it covers, plus interpolation rounding.
  const double tolerance = 0.5 * 230.0 / 64 + 1.0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d x =
        frame->to_camera(frame->points.matrix().row(i).transpose().cast<double>());
    const Eigen::Vector2d uv = k.project(x);  // the pixel centre the point came from
    const int64_t index = frame->pixel_index[i];
    ASSERT_GE(index, 0);
    ASSERT_LT(index, 64 * 64);
    const cv::Vec3b& colour =
        crop.at<cv::Vec3b>(static_cast<int>(index / 64), static_cast<int>(index % 64));
    EXPECT_NEAR(colour[0], uv.x(), tolerance);
    EXPECT_NEAR(colour[1], uv.y(), tolerance);
    EXPECT_EQ(colour[2], 77);
  }
}

TEST_F(SphereFixture, FewerObservedPointsAreRepeated) {
  settings.num_points = 10000;  // more than the sphere's ~6500 visible pixels
  const auto frame = prepare_frame(coordinate_image(k), sphere_depth(k, centre, radius), k, prior,
                                   extents, settings, rng);
  ASSERT_TRUE(frame.has_value());
  ASSERT_LT(frame->observed_points, 10000);
  std::set<std::tuple<float, float, float>> distinct;
  for (int i = 0; i < 10000; ++i)
    distinct.insert({frame->points.at({i, 0}), frame->points.at({i, 1}), frame->points.at({i, 2})});
  EXPECT_EQ(distinct.size(), static_cast<size_t>(frame->observed_points));  // every one kept
}

TEST_F(SphereFixture, TooFewPointsIsReportedNotThrown) {
  const cv::Mat rgb = coordinate_image(k);
  const cv::Mat depth = sphere_depth(k, centre, radius);
  const core::Pose away = core::Pose::from_euler({0, 0, 0}, centre + Eigen::Vector3d(0.5, 0, 0));
  EXPECT_FALSE(prepare_frame(rgb, depth, k, away, extents, settings, rng).has_value());
  const core::Pose behind = core::Pose::from_euler({0, 0, 0}, {0, 0, -1});
  EXPECT_FALSE(prepare_frame(rgb, depth, k, behind, extents, settings, rng).has_value());
  const cv::Mat tiny = sphere_depth(k, centre, 0.004);  // ~35 pixels
  EXPECT_FALSE(prepare_frame(rgb, tiny, k, prior, extents, settings, rng).has_value());
  settings.min_points = 10;
  EXPECT_TRUE(prepare_frame(rgb, tiny, k, prior, extents, settings, rng).has_value());
}

TEST_F(SphereFixture, SearchCropHoldsEveryPixelTheFrameReads) {
  const cv::Rect crop = search_crop(k, prior, extents, settings);
  ASSERT_FALSE(crop.empty());
  EXPECT_TRUE(crop.contains({180, 210}));
  // Depth wiped outside the crop gives the same frame: nothing outside it is read.
  const cv::Mat depth = sphere_depth(k, centre, radius);
  cv::Mat cropped(depth.size(), CV_32FC1, cv::Scalar(0));
  depth(crop).copyTo(cropped(crop));
  std::mt19937_64 other_rng{7};
  const auto full = prepare_frame(coordinate_image(k), depth, k, prior, extents, settings, rng);
  const auto part =
      prepare_frame(coordinate_image(k), cropped, k, prior, extents, settings, other_rng);
  ASSERT_TRUE(full && part);
  EXPECT_EQ(full->observed_points, part->observed_points);
  EXPECT_TRUE(full->points.matrix() == part->points.matrix());
  const core::Pose behind = core::Pose::from_euler({0, 0, 0}, {0, 0, -1});
  EXPECT_TRUE(search_crop(k, behind, extents, settings).empty());
}

TEST_F(SphereFixture, PointNoiseHasTheRequestedSpread) {
  settings.point_noise = 0.003;
  const auto frame = prepare_frame(coordinate_image(k), sphere_depth(k, centre, radius), k, prior,
                                   extents, settings, rng);
  ASSERT_TRUE(frame.has_value());
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p = frame->points.matrix().row(i).transpose().cast<double>();
    const double radial = (frame->to_camera(p) - centre).norm() - radius;  // ~ the radial noise
    sum += radial;
    sum_sq += radial * radial;
  }
  const double mean = sum / 500, sd = std::sqrt(sum_sq / 500 - mean * mean);
  EXPECT_NEAR(sd, 0.003, 0.0005);
  EXPECT_NEAR(mean, 0.0, 0.0005);
}

// Mean and spread (RMS distance to the mean) of the sampled points' centroid over 200 frames.
std::pair<Eigen::Vector3d, double> centroid_statistics(const SphereFixture& f,
                                                       const FrameSettings& settings) {
  const cv::Mat rgb = coordinate_image(f.k), depth = sphere_depth(f.k, f.centre, f.radius);
  std::vector<Eigen::Vector3d> centroids;
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200; ++i) {
    const auto frame = prepare_frame(rgb, depth, f.k, f.prior, f.extents, settings, rng);
    centroids.push_back(frame.value().points.matrix().colwise().mean().transpose().cast<double>());
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : centroids) mean += c / 200.0;
  double spread = 0;
  for (const auto& c : centroids) spread += (c - mean).squaredNorm() / 200.0;
  return {mean, std::sqrt(spread)};
}

TEST_F(SphereFixture, StratifiedSamplingIsUnbiasedAndSteadier) {
  // Both samplings pick every pixel with probability M / n, so the centroids agree on average;
  // systematic sampling spreads the points evenly, so its centroid varies several times less.
  const auto [random_mean, random_spread] = centroid_statistics(*this, settings);
  FrameSettings stratified = settings;
  stratified.stratified = true;
  const auto [stratified_mean, stratified_spread] = centroid_statistics(*this, stratified);
  EXPECT_LT((stratified_mean - random_mean).norm(), 3 * random_spread / std::sqrt(200.0));
  EXPECT_LT(stratified_spread, 0.3 * random_spread);
  const auto frame = prepare_frame(coordinate_image(k), sphere_depth(k, centre, radius), k, prior,
                                   extents, stratified, rng);
  ASSERT_TRUE(frame.has_value());
  std::set<std::tuple<float, float, float>> distinct;
  for (int i = 0; i < 500; ++i) {
    const auto p = frame->points.matrix().row(i);
    distinct.insert({p.x(), p.y(), p.z()});
  }
  EXPECT_EQ(distinct.size(), 500u);  // without replacement
}

TEST_F(SphereFixture, SameSeedSameFrame) {
  const cv::Mat rgb = coordinate_image(k), depth = sphere_depth(k, centre, radius);
  settings.point_noise = 0.003;
  std::mt19937_64 a(3), b(3);
  const auto fa = prepare_frame(rgb, depth, k, prior, extents, settings, a);
  const auto fb = prepare_frame(rgb, depth, k, prior, extents, settings, b);
  ASSERT_TRUE(fa && fb);
  EXPECT_EQ(fa->points.values(), fb->points.values());
  EXPECT_EQ(fa->pixel_index, fb->pixel_index);
  EXPECT_EQ(fa->rgb.values(), fb->rgb.values());
}

TEST_F(SphereFixture, WrongImageTypesAreErrors) {
  const cv::Mat rgb = coordinate_image(k);
  const cv::Mat depth8(k.height, k.width, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(prepare_frame(rgb, depth8, k, prior, extents, settings, rng), core::Error);
  const cv::Mat small(10, 10, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(prepare_frame(rgb, small, k, prior, extents, settings, rng), core::Error);
}

TEST(AnchorGrid, FiveCubedOverTheCube) {
  const core::Tensor<float> a = anchor_grid(5);
  ASSERT_EQ(a.shape(), (core::Shape{125, 3}));
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy)
      for (int iz = 0; iz < 5; ++iz) {
        const int64_t row = (ix * 5 + iy) * 5 + iz;
        EXPECT_FLOAT_EQ(a.at({row, 0}), -1.0f + 0.5f * ix);
        EXPECT_FLOAT_EQ(a.at({row, 1}), -1.0f + 0.5f * iy);
        EXPECT_FLOAT_EQ(a.at({row, 2}), -1.0f + 0.5f * iz);
      }
  const core::Tensor<float> centre = anchor_grid(1);
  ASSERT_EQ(centre.shape(), (core::Shape{1, 3}));
  EXPECT_EQ(centre.values(), std::vector<float>(3, 0.0f));
}

TEST(NormaliseCrop, ImageNetStatisticsAndExactInverse) {
  cv::Mat crop(2, 3, CV_8UC3);
  for (int i = 0; i < 6; ++i)
    crop.at<cv::Vec3b>(i / 3, i % 3) = cv::Vec3b(40 * i, 255 - 40 * i, 3 * i);
  const core::Tensor<float> t = normalise_crop(crop);
  ASSERT_EQ(t.shape(), (core::Shape{3, 2, 3}));
  EXPECT_NEAR(t.at({0, 1, 2}), (200 / 255.0 - 0.485) / 0.229, 1e-5);  // R of pixel (v=1, u=2)
  EXPECT_NEAR(t.at({1, 0, 1}), (215 / 255.0 - 0.456) / 0.224, 1e-5);
  EXPECT_NEAR(t.at({2, 1, 0}), (9 / 255.0 - 0.406) / 0.225, 1e-5);
  const cv::Mat back = denormalise_crop(t);
  EXPECT_EQ(cv::norm(back, crop, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace sixpack::data
