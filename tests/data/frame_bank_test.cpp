// The frame bank: view and instance files round-trip bit-exact and refuse corrupt or truncated
// input by name; a tiny bank is made, completed after an interruption with the same bytes, and
// refused when its settings differ; its crops hold every search cube the margin allows; pairs
// formed from it are a pure function of (seed, index).
#include "data/frame_bank.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/errors.h"
#include "core/io.h"
#include "data/categories.h"
#include "tests/testing/error_of.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;
using testing::error_of;

BankSettings tiny_settings() {
  BankSettings s;
  s.category_id = category_by_name("mug").id;
  s.instances.counts = {2, 1, 1};
  s.intrinsics = core::scaled_intrinsics(core::Intrinsics{}, 160, 120);
  s.views = 3;
  s.distractor_pool = 1;
  s.surface_samples = 100;
  return s;
}

BankView some_view() {
  BankView view;
  view.crop = cv::Rect(3, 5, 17, 11);
  view.rgb = cv::Mat(11, 17, CV_8UC3);
  view.depth = cv::Mat(11, 17, CV_16UC1);
  view.mask = cv::Mat(11, 17, CV_8UC1);
  cv::randu(view.rgb, 0, 256);
  cv::randu(view.depth, 0, 65536);
  cv::randu(view.mask, 0, 2);
  view.pose = core::Pose::from_euler({0.1, -0.2, 0.3}, {0.01, 0.02, 0.7});
  return view;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

void expect_same_view(const BankView& a, const BankView& b) {
  EXPECT_EQ(a.crop, b.crop);
  EXPECT_TRUE(same_bytes(a.rgb, b.rgb));
  EXPECT_TRUE(same_bytes(a.depth, b.depth));
  EXPECT_TRUE(same_bytes(a.mask, b.mask));
  EXPECT_EQ(a.pose.R, b.pose.R);
  EXPECT_EQ(a.pose.t, b.pose.t);
}

class FrameBankTest : public testing::TempDirTest {};

TEST_F(FrameBankTest, ViewFilesRoundTripBitExact) {
  const BankView view = some_view();
  write_view(view, path("v.bin"));
  expect_same_view(read_view(path("v.bin")), view);
}

TEST_F(FrameBankTest, InstanceFilesRoundTripBitExact) {
  const BankInstance instance{"mug_7", Split::kVal, {0.1, 0.2, 0.3}, {{1, 2, 3}, {-4, 5.5f, 6}}};
  write_bank_instance(instance, path("i.bin"));
  const BankInstance back = read_bank_instance(path("i.bin"));
  EXPECT_EQ(back.name, instance.name);
  EXPECT_EQ(back.split, instance.split);
  EXPECT_EQ(back.extents, instance.extents);
  EXPECT_EQ(back.surface, instance.surface);
}

TEST_F(FrameBankTest, TruncatedOrCorruptViewsAreErrorsNamingTheFile) {
  write_view(some_view(), path("v.bin"));
  std::vector<uint8_t> bytes = core::read_bytes(path("v.bin"));
  const auto rewrite = [&](std::vector<uint8_t> b) {
    core::write_bytes_atomic(path("bad.bin"), b);
  };

  rewrite({bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2)});
  EXPECT_NE(error_of([&] { read_view(path("bad.bin")); }).find(path("bad.bin")), std::string::npos);
  std::vector<uint8_t> magic = bytes;
  magic[0] = 'X';
  rewrite(magic);
  EXPECT_NE(error_of([&] { read_view(path("bad.bin")); }).find("not a sixpack bank view"),
            std::string::npos);
  std::vector<uint8_t> png = bytes;
  png[8 + 16 + 96 + 8 + 20] ^= 0xff;  // inside the colour PNG
  rewrite(png);
  EXPECT_NE(error_of([&] { read_view(path("bad.bin")); }).find(path("bad.bin")), std::string::npos);
  std::vector<uint8_t> crop = bytes;
  crop[8 + 8] = 99;  // the crop's width no longer matches the images
  rewrite(crop);
  EXPECT_NE(error_of([&] { read_view(path("bad.bin")); }).find(path("bad.bin")), std::string::npos);
  rewrite({bytes.begin(), bytes.end()});
  std::ofstream(path("bad.bin"), std::ios::app) << "x";
  EXPECT_NE(error_of([&] { read_view(path("bad.bin")); }).find("trailing"), std::string::npos);
}

TEST_F(FrameBankTest, NonRigidPoseIsRefused) {
  BankView view = some_view();
  view.pose.R(0, 0) = 2;
  write_view(view, path("v.bin"));
  EXPECT_NE(error_of([&] { read_view(path("v.bin")); }).find("not a finite rigid motion"),
            std::string::npos);
}

TEST_F(FrameBankTest, CropHoldsEverySearchCubeTheMarginAllows) {
  const BankSettings s = tiny_settings();
  const core::Intrinsics k = core::Intrinsics{};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  FrameSettings frame;
  frame.cube_factor = s.max_cube_factor;
  const Eigen::Vector3d extents(0.12, 0.1, 0.09);
  for (int trial = 0; trial < 500; ++trial) {
    const core::Pose pose = core::Pose::from_euler(
        {3 * u(rng), 3 * u(rng), 3 * u(rng)}, {0.3 * u(rng), 0.2 * u(rng), 0.7 + 0.3 * u(rng)});
    const cv::Rect bank = bank_crop(k, pose, extents, s);
    core::Pose prior = pose;
    prior.R = pose.R * core::Pose::from_euler({3 * u(rng), 3 * u(rng), 3 * u(rng)}, {}).R;
    prior.t += s.max_prior_jitter * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const cv::Rect search = search_crop(k, prior, extents, frame);
    EXPECT_EQ(search & bank, search) << "trial " << trial;
  }
}

TEST_F(FrameBankTest, BankIsMadeCompletedAndRefusedWhenItsSettingsDiffer) {
  const BankSettings s = tiny_settings();
  const std::string dir = path("bank");
  make_bank(s, dir, 2);
  const FrameBank bank(dir);
  ASSERT_EQ(bank.instances().size(), 3u);
  EXPECT_EQ(bank.instances_of(Split::kTrain).size(), 2u);
  EXPECT_EQ(bank.instances_of(Split::kVal).size(), 1u);
  EXPECT_EQ(bank.hash(), bank_settings_hash(s));
  EXPECT_EQ(bank.category(), "mug");
  const BankView view = bank.view(0, 1);
  EXPECT_GT(cv::countNonZero(view.mask), s.min_pixels - 1);

  // An interrupted bank (a view lost, another torn) is completed with the same bytes.
  const std::string name = bank.instances()[0].name;
  const std::string lost = dir + "/instances/" + name + "/view_0001.bin";
  const std::string torn = dir + "/instances/" + name + "/view_0002.bin";
  const std::vector<uint8_t> before = core::read_bytes(lost);
  const std::vector<uint8_t> torn_before = core::read_bytes(torn);
  fs::remove(lost);
  core::write_bytes_atomic(torn, {torn_before.begin(), torn_before.begin() + 40});
  EXPECT_NE(error_of([&] { FrameBank{dir}; }).find(lost), std::string::npos);
  make_bank(s, dir, 1);
  EXPECT_EQ(core::read_bytes(lost), before);
  EXPECT_EQ(core::read_bytes(torn), torn_before);

  BankSettings other = s;
  other.views = 4;
  const std::string meta = core::read_text(dir + "/bank.json");
  EXPECT_NE(error_of([&] { make_bank(other, dir, 1); }).find("made with other settings"),
            std::string::npos);
  EXPECT_EQ(core::read_text(dir + "/bank.json"), meta);
  EXPECT_FALSE(fs::exists(dir + "/instances/" + name + "/view_0003.bin"));
}

// Mean distance from the view's masked readings, back-projected through the crop's intrinsics and
// taken to the object frame by camera_from_object, to the nearest surface sample.
double mean_surface_distance(const BankView& view, const core::Intrinsics& k,
                             const core::Pose& camera_from_object,
                             const std::vector<Eigen::Vector3f>& surface) {
  const core::Pose to_object = camera_from_object.inverse();
  double sum = 0;
  int n = 0;
  for (int y = 0; y < view.depth.rows; ++y)
    for (int x = 0; x < view.depth.cols; ++x) {
      const uint16_t mm = view.depth.at<uint16_t>(y, x);
      if (view.mask.at<uint8_t>(y, x) != 1 || mm == 0) continue;
      const Eigen::Vector3f p = to_object.apply(k.back_project(x, y, mm * 1e-3)).cast<float>();
      float best = 1e9f;
      for (const Eigen::Vector3f& q : surface) best = std::min(best, (p - q).squaredNorm());
      sum += std::sqrt(best);
      ++n;
    }
  return n > 0 ? sum / n : 1e9;
}

// The view's depth, mask, crop and pose agree: the masked readings lie on the instance's surface
// at the stored pose, and fit it worse at the pose tilted 0.2 rad about the object's x or z axis
// (not about y, the mug's axis, which a view without the handle cannot tell).
TEST_F(FrameBankTest, MaskedReadingsFitTheInstanceSurfaceBestAtTheStoredPose) {
  BankSettings s = tiny_settings();
  s.intrinsics = core::scaled_intrinsics(core::Intrinsics{}, 320, 240);
  s.surface_samples = 3000;
  make_bank(s, path("bank"), 2);
  const FrameBank bank(path("bank"));
  for (int i = 0; i < static_cast<int>(bank.instances().size()); ++i) {
    const BankInstance& instance = bank.instances()[static_cast<size_t>(i)];
    for (int v = 0; v < bank.views(); ++v) {
      const BankView view = bank.view(i, v);
      const core::Intrinsics k = view.intrinsics(bank.intrinsics());
      const double at_pose = mean_surface_distance(view, k, view.pose, instance.surface);
      EXPECT_LT(at_pose, 0.006) << instance.name << " view " << v;
      for (int axis : {0, 2})
        for (double angle : {-0.2, 0.2}) {
          Eigen::Vector3d euler = Eigen::Vector3d::Zero();
          euler[axis] = angle;
          core::Pose turned = view.pose;
          turned.R = turned.R * core::Pose::from_euler(euler, {}).R;
          EXPECT_LT(at_pose, mean_surface_distance(view, k, turned, instance.surface))
              << instance.name << " view " << v << " axis " << axis << " angle " << angle;
        }
    }
  }
}

TEST_F(FrameBankTest, FolderThatIsNotABankIsLeftAlone) {
  fs::create_directories(path("full"));
  core::write_text_atomic(path("full/notes.txt"), "mine");
  EXPECT_NE(error_of([&] { make_bank(tiny_settings(), path("full"), 1); }).find("not empty"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(path("full/bank.json")));
  EXPECT_NE(error_of([&] { FrameBank{path("full")}; }).find("bank.json missing"),
            std::string::npos);
}

TEST_F(FrameBankTest, BackgroundSwapTakesOnlyTheSourcesBackgroundAndMovesItToTheInstanceDepth) {
  BankView view = some_view();
  view.depth.setTo(800);
  view.mask.setTo(0);
  view.mask(cv::Rect(4, 3, 6, 5)).setTo(1);
  BankView source = some_view();
  source.crop = cv::Rect(0, 0, 34, 22);
  cv::resize(source.rgb, source.rgb, source.crop.size(), 0, 0, cv::INTER_NEAREST);
  source.depth = cv::Mat(22, 34, CV_16UC1, cv::Scalar(2000));
  source.depth(cv::Rect(0, 0, 34, 2)).setTo(0);  // a hole stays a hole
  cv::resize(source.mask, source.mask, source.crop.size(), 0, 0, cv::INTER_NEAREST);
  source.depth.setTo(500, source.mask == 1);  // its own instance, which must not be pasted
  const BankView before{view.crop, view.rgb.clone(), view.depth.clone(), view.mask.clone(),
                        view.pose};
  swap_background(view, source);
  cv::Mat source_mask, expected_rgb;
  cv::resize(source.mask, source_mask, view.crop.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(source.rgb, expected_rgb, view.crop.size(), 0, 0, cv::INTER_LINEAR);
  const cv::Mat kept = (before.mask == 1) | (source_mask == 1);
  const cv::Mat replaced = (before.mask == 0) & (source_mask == 0);
  ASSERT_GT(cv::countNonZero(replaced), 0);
  ASSERT_GT(cv::countNonZero((before.mask == 0) & (source_mask == 1)), 0);
  EXPECT_EQ(cv::norm(view.rgb, before.rgb, cv::NORM_INF, kept), 0);
  EXPECT_EQ(cv::norm(view.depth, before.depth, cv::NORM_INF, kept), 0);
  EXPECT_EQ(cv::norm(view.rgb, expected_rgb, cv::NORM_INF, replaced), 0);
  const cv::Mat readings = replaced & (view.depth > 0);
  EXPECT_NEAR(cv::mean(view.depth, readings)[0], 800, 1);
  cv::Mat source_depth;
  cv::resize(source.depth, source_depth, view.crop.size(), 0, 0, cv::INTER_NEAREST);
  const cv::Mat holes = replaced & (source_depth == 0);
  ASSERT_GT(cv::countNonZero(holes), 0);
  EXPECT_EQ(cv::countNonZero(holes & (view.depth > 0)), 0);
}

Eigen::Vector3d line_of_sight(const core::Pose& camera_from_object) {
  return (-camera_from_object.R.transpose() * camera_from_object.t).normalized();
}

// A limited view change pairs each view with one whose line of sight is that close, or with its
// nearest when none is; the header's pose is the view's.
TEST_F(FrameBankTest, LimitedViewChangePairsNearbyViews) {
  BankSettings s = tiny_settings();
  s.views = 8;
  make_bank(s, path("bank"), 2);
  const FrameBank bank(path("bank"));
  EXPECT_EQ(bank.view_pose(0, 3).R, bank.view(0, 3).pose.R);
  EXPECT_EQ(bank.view_pose(0, 3).t, bank.view(0, 3).pose.t);
  BankPairSettings settings;
  settings.frame.num_points = 32;
  settings.frame.crop_size = 16;
  settings.frame.anchor_grid = 3;
  settings.max_view_change = 0.6;
  const BankPairs pairs(bank, settings);
  int nearby = 0;
  for (int index = 0; index < 40; ++index) {
    const core::TrainingPair pair = pairs.make(9, index);
    const Eigen::Vector3d first = line_of_sight(pair.gt_pose[0]);
    const Eigen::Vector3d second = line_of_sight(pair.gt_pose[1]);
    // The largest cosine from the first view to another view of its instance.
    double nearest = -1;
    int holding = 0;
    for (int i : bank.instances_of(Split::kTrain))
      for (int v = 0; v < bank.views(); ++v)
        if (bank.view_pose(i, v).t == pair.gt_pose[0].t) {
          holding += 1;
          for (int w = 0; w < bank.views(); ++w)
            if (w != v) nearest = std::max(nearest, first.dot(line_of_sight(bank.view_pose(i, w))));
        }
    ASSERT_EQ(holding, 1) << "pair " << index;
    const double cosine = first.dot(second);
    EXPECT_TRUE(cosine >= std::cos(0.6) - 1e-12 || cosine >= nearest - 1e-12) << "pair " << index;
    nearby += cosine >= std::cos(0.6);
  }
  EXPECT_GT(nearby, 0);
  BankPairSettings any = settings;
  any.max_view_change = std::numbers::pi;
  const BankPairs any_pairs(bank, any);
  double widest = 1;
  for (int index = 0; index < 40; ++index) {
    const core::TrainingPair pair = any_pairs.make(9, index);
    widest = std::min(widest, line_of_sight(pair.gt_pose[0]).dot(line_of_sight(pair.gt_pose[1])));
  }
  EXPECT_LT(widest, std::cos(0.6));  // so the limit above was not met by chance
}

TEST_F(FrameBankTest, PairsAreAPureFunctionOfSeedAndIndex) {
  make_bank(tiny_settings(), path("bank"), 2);
  const FrameBank bank(path("bank"));
  BankPairSettings settings;
  settings.frame.num_points = 32;
  settings.frame.crop_size = 16;
  settings.frame.anchor_grid = 3;
  const BankPairs pairs(bank, settings);
  const core::TrainingPair a = pairs.make(5, 3), b = pairs.make(5, 3), c = pairs.make(5, 4);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(a.frames[k].points.values(), b.frames[k].points.values());
    EXPECT_EQ(a.frames[k].rgb.values(), b.frames[k].rgb.values());
    EXPECT_EQ(a.gt_pose[k].t, b.gt_pose[k].t);
  }
  EXPECT_NE(a.frames[0].points.values(), c.frames[0].points.values());
  // Two distinct views, each with its own cube.
  EXPECT_NE(a.gt_pose[0].t, a.gt_pose[1].t);
  EXPECT_EQ(a.category, category_by_name("mug").index());
  EXPECT_EQ(a.frames[0].points.size(0), 32);

  // The crop's camera places the points where the instance is: many lie on its surface at the
  // GT pose (a shifted principal point would move them all off it).
  for (int k = 0; k < 2; ++k) {
    const auto camera_points = a.frames[k].camera_points();
    int on_surface = 0;
    for (const auto& x : camera_points) {
      const Eigen::Vector3f p = a.gt_pose[k].inverse().apply(x).cast<float>();
      float nearest = INFINITY;
      for (const auto& q : a.surface_samples) nearest = std::min(nearest, (p - q).norm());
      on_surface += nearest < 0.01f;
    }
    EXPECT_GT(on_surface, static_cast<int>(camera_points.size()) / 16) << "frame " << k;
  }

  BankPairSettings wide = settings;
  wide.prior_jitter = 0.08;
  EXPECT_NE(error_of([&] { BankPairs(bank, wide); }).find("wider margin"), std::string::npos);
  BankPairSettings test = settings;
  test.split = Split::kTest;
  EXPECT_NE(error_of([&] { BankPairs(bank, test); }).find("no test instances"), std::string::npos);
}

}  // namespace
}  // namespace sixpack::data
