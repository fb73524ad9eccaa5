#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/errors.h"
#include "core/io.h"
#include "data/categories.h"
#include "data/pair_queue.h"
#include "data/training_pairs.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;

// Small renders keep the suite fast; the geometry does not depend on the image
// size.
PairConfig small_config(int category_id) {
  PairConfig config;
  config.category_id = category_id;
  config.intrinsics = core::Intrinsics{295.5, 295.1, 160.0, 120.0, 320, 240};
  config.surface_samples = 300;
  return config;
}

std::vector<uint8_t> pair_bytes(const core::TrainingPair& pair, const std::string& path) {
  write_pair(pair, path);
  return core::read_bytes(path);
}

std::string temp_dir(const std::string& what) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("sixpack_{}_{}", what, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// XYZ Euler angles of R = Rz Ry Rx (core::Pose::from_euler's convention).
Eigen::Vector3d euler_xyz(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), -std::asin(r(2, 0)), std::atan2(r(1, 0), r(0, 0))};
}

TEST(RelativeMotion, RotatesAboutTheObjectOriginThenTranslates) {
  const core::Pose p0 = core::Pose::from_euler({0.1, 0.2, 0.3}, {0.1, 0, 0.8});
  const core::Pose d = core::Pose::from_euler({0.2, -0.1, 0.05}, {0.01, 0.02, -0.03});
  const core::Pose p1 = apply_relative_motion(p0, d);
  EXPECT_NEAR((p1.t - p0.t - d.t).norm(), 0, 1e-15);
  EXPECT_NEAR((euler_xyz(p1.R * p0.R.transpose()) - Eigen::Vector3d(0.2, -0.1, 0.05)).norm(), 0,
              1e-12);
}

TEST(ColourJitter, ZeroRangesAreTheIdentityAndGainsScaleAboutTheMean) {
  cv::Mat rgb(4, 4, CV_8UC3, cv::Scalar(100, 150, 200));
  rgb.at<cv::Vec3b>(0, 0) = {0, 50, 250};
  const cv::Mat original = rgb.clone();
  std::mt19937_64 rng(1);
  jitter_colours(rgb, ColourJitter{0, 0, 0}, rng);
  EXPECT_EQ(cv::norm(rgb, original, cv::NORM_INF), 0.0);
  jitter_colours(rgb, ColourJitter{0.2, 0.3, 0.1}, rng);
  EXPECT_GT(cv::norm(rgb, original, cv::NORM_INF), 0.0);
  // Order of the pixels within a channel is kept (a positive gain per channel).
  EXPECT_LT(rgb.at<cv::Vec3b>(0, 0)[0], rgb.at<cv::Vec3b>(1, 1)[0]);
  EXPECT_GT(rgb.at<cv::Vec3b>(0, 0)[2], rgb.at<cv::Vec3b>(1, 1)[2]);
}

class PairGeneratorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer = new render::Renderer(small_config(6).intrinsics);
    generator = new PairGenerator(small_config(6), *renderer);
    for (int i = 0; i < 3; ++i) pairs.push_back(generator->make(42, i));
  }
  static void TearDownTestSuite() {
    delete generator;
    delete renderer;
    pairs.clear();
  }
  static render::Renderer* renderer;
  static PairGenerator* generator;
  static std::vector<core::TrainingPair> pairs;
};
render::Renderer* PairGeneratorTest::renderer = nullptr;
PairGenerator* PairGeneratorTest::generator = nullptr;
std::vector<core::TrainingPair> PairGeneratorTest::pairs;

TEST_F(PairGeneratorTest, LabelsAndShapes) {
  const PairConfig config = small_config(6);
  for (const auto& pair : pairs) {
    EXPECT_EQ(pair.category, category_by_name("mug").index());
    EXPECT_FALSE(pair.symmetric);
    EXPECT_GT(pair.extents.minCoeff(), 0.02);
    EXPECT_LT(pair.extents.maxCoeff(), 0.3);
    ASSERT_EQ(pair.surface_samples.size(), 300u);
    for (const auto& s : pair.surface_samples)
      EXPECT_TRUE(((s.cast<double>().cwiseAbs() - pair.extents / 2).array() < 1e-5).all());
    for (const auto& f : pair.frames) {
      EXPECT_EQ(f.points.shape(), (core::Shape{500, 3}));
      EXPECT_EQ(f.rgb.shape(), (core::Shape{3, 64, 64}));
      EXPECT_EQ(f.anchors.shape(), (core::Shape{125, 3}));
      EXPECT_GE(f.observed_points, config.frame.min_points);
      EXPECT_DOUBLE_EQ(f.scale, 0.5 * 1.3 * pair.extents.maxCoeff());
    }
  }
}

TEST_F(PairGeneratorTest, MotionAndPriorsWithinTheConfiguredRanges) {
  const PairConfig config = small_config(6);
  double largest_turn = 0, largest_shift = 0;  // the pairs do move: not just upper bounds
  for (const auto& pair : pairs) {
    const Eigen::Vector3d euler = euler_xyz(pair.gt_pose[1].R * pair.gt_pose[0].R.transpose());
    largest_turn = std::max(largest_turn, euler.cwiseAbs().maxCoeff());
    largest_shift =
        std::max(largest_shift, (pair.gt_pose[1].t - pair.gt_pose[0].t).cwiseAbs().maxCoeff());
    EXPECT_LE(euler.cwiseAbs().maxCoeff(), config.max_rotation + 1e-9);
    EXPECT_LE((pair.gt_pose[1].t - pair.gt_pose[0].t).cwiseAbs().maxCoeff(),
              config.max_translation + 1e-9);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE((pair.frames[k].prior.t - pair.gt_pose[k].t).cwiseAbs().maxCoeff(),
                config.prior_jitter + 1e-12);
      const Eigen::Vector3d turn =
          euler_xyz(pair.gt_pose[k].R.transpose() * pair.frames[k].prior.R);
      EXPECT_LE(turn.cwiseAbs().maxCoeff(), config.prior_rotation + 1e-9);
      EXPECT_GT(turn.norm(), 1e-6);           // the prior is turned, as the tracker's cube would be
      EXPECT_GT(pair.gt_pose[k].t.z(), 0.3);  // in front of the camera
    }
  }
  EXPECT_GT(largest_turn, 0.2 * config.max_rotation);
  EXPECT_GT(largest_shift, 0.2 * config.max_translation);
}

// The sampled points, taken back through the GT pose, lie on the instance's
// surface: checks the camera-from-object convention end to end (render, depth,
// preparation, labels).
TEST_F(PairGeneratorTest, PointsLieOnTheInstanceSurfaceUnderTheGtPose) {
  for (const auto& pair : pairs)
    for (int k = 0; k < 2; ++k) {
      const core::PreparedFrame& f = pair.frames[k];
      int near = 0;
      for (int i = 0; i < 500; ++i) {
        const Eigen::Vector3d p = f.points.matrix().row(i).transpose().cast<double>();
        const Eigen::Vector3f x = pair.gt_pose[k].inverse().apply(f.to_camera(p)).cast<float>();
        float best = 1e9f;
        for (const auto& s : pair.surface_samples) best = std::min(best, (s - x).norm());
        near += best < 0.015f;  // sample spacing, depth noise and 3 mm point noise
      }
      // The cube also holds table, distractor and occluder points.
      EXPECT_GT(near, 150) << "frame " << k;
    }
}

TEST_F(PairGeneratorTest, StillPairsShowOneViewThroughTwoCubes) {
  PairConfig config = small_config(6);
  config.still_probability = 1;
  PairGenerator still(config, *renderer);
  for (int i = 0; i < 2; ++i) {
    const core::TrainingPair pair = still.make(42, i);
    EXPECT_EQ(pair.gt_pose[1].matrix(), pair.gt_pose[0].matrix());
    // Each frame has its own prior, so the cubes differ while the view does not.
    EXPECT_GT((pair.frames[1].prior.t - pair.frames[0].prior.t).norm(), 1e-6);
    EXPECT_GT(core::rotation_angle(pair.frames[1].prior.R, pair.frames[0].prior.R), 1e-6);
  }
}

TEST_F(PairGeneratorTest, PairIsAPureFunctionOfSeedAndIndex) {
  const std::string dir = temp_dir("pure");
  render::Renderer other_renderer(small_config(6).intrinsics);
  PairGenerator fresh(small_config(6), other_renderer);
  EXPECT_EQ(pair_bytes(fresh.make(42, 2), dir + "/a.bin"), pair_bytes(pairs[2], dir + "/b.bin"));
  EXPECT_NE(pair_bytes(pairs[1], dir + "/c.bin"), pair_bytes(pairs[2], dir + "/b.bin"));
  fs::remove_all(dir);
}

TEST_F(PairGeneratorTest, QueueOrderAndDatasetRoundTripAreExact) {
  const std::string dir = temp_dir("dataset");
  std::vector<std::pair<int64_t, int64_t>> progress;
  make_dataset(small_config(6), 42, 3, 2, dir + "/set", [&](int64_t done, int64_t total) {
    progress.push_back({done, total});
  });
  EXPECT_EQ(progress, (std::vector<std::pair<int64_t, int64_t>>{{1, 3}, {2, 3}, {3, 3}}));
  const DatasetReader reader(dir + "/set");
  ASSERT_EQ(reader.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const core::TrainingPair back = reader.read(i);
    EXPECT_EQ(pair_bytes(back, dir + "/x.bin"), pair_bytes(pairs[i], dir + "/y.bin")) << i;
    EXPECT_EQ(back.frames[1].rgb.values(), pairs[i].frames[1].rgb.values());
    EXPECT_EQ(back.frames[0].points.values(), pairs[i].frames[0].points.values());
    EXPECT_EQ(back.gt_pose[1].matrix(), pairs[i].gt_pose[1].matrix());
  }
  PairQueue queue(small_config(6), 42, 1, 2, 2);
  EXPECT_EQ(pair_bytes(*queue.next(), dir + "/x.bin"), pair_bytes(pairs[1], dir + "/y.bin"));
  EXPECT_EQ(pair_bytes(*queue.next(), dir + "/x.bin"), pair_bytes(pairs[2], dir + "/y.bin"));
  EXPECT_FALSE(queue.next().has_value());
  fs::remove_all(dir);
}

TEST_F(PairGeneratorTest, CorruptPairFilesAreNamed) {
  const std::string dir = temp_dir("corrupt");
  std::vector<uint8_t> bytes = pair_bytes(pairs[0], dir + "/p.bin");
  bytes.resize(bytes.size() / 2);
  core::write_bytes_atomic(dir + "/p.bin", bytes);
  EXPECT_THROW(
      {
        try {
          read_pair(dir + "/p.bin");
        } catch (const core::Error& e) {
          EXPECT_THAT(e.what(), ::testing::HasSubstr("p.bin: truncated"));
          throw;
        }
      },
      core::Error);
  core::write_text_atomic(dir + "/q.bin", "hello world, not a pair");
  EXPECT_THROW(read_pair(dir + "/q.bin"), core::Error);
  EXPECT_THROW(DatasetReader(dir + "/none"), core::Error);
  fs::remove_all(dir);
}

TEST(PairQueue, WorkerErrorsReachTheConsumer) {
  PairConfig config = small_config(1);
  config.intrinsics.width = 0;  // the worker's Renderer refuses it
  PairQueue queue(config, 1, 0, 2, 1);
  EXPECT_THROW(queue.next(), core::Error);
}

}  // namespace
}  // namespace sixpack::data
