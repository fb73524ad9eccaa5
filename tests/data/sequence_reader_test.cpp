#include "data/sequence_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/errors.h"
#include "core/io.h"
#include "data/sequences.h"
#include "tests/testing/error_of.h"

namespace sixpack::data {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

using sixpack::testing::error_of;

// A hand-made 3-frame sequence of two instances at 32x24, written with the layout writer.
class SequenceReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = (fs::temp_directory_path() /
           fmt::format("sixpack_seq_{}_{}", ::getpid(),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name()))
              .string();
    fs::remove_all(dir);
    k = core::Intrinsics{30.0, 31.0, 15.5, 11.5, 32, 24};
    core::save_intrinsics(k, dir + "/intrinsics.txt");
    instances = {{1, 1, "bottle_a", ""}, {2, 6, "mug_b", ""}};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 3; ++i) {
      render::RenderedFrame f;
      f.rgb = cv::Mat(k.height, k.width, CV_8UC3);
      cv::randu(f.rgb, 0, 255);
      f.depth = cv::Mat(k.height, k.width, CV_32FC1);
      cv::randu(f.depth, 0.3, 2.0);
      f.depth.at<float>(3, 4) = 0;  // a hole
      f.mask = cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(0));
      f.mask(cv::Rect(2, 2, 5, 5)).setTo(1);
      f.mask(cv::Rect(20, 10, 4, 4)).setTo(2);
      std::vector<InstanceAnnotation> a;
      for (const auto& info : instances)
        a.push_back({info.instance_id,
                     core::Pose::from_euler({u(rng), u(rng), u(rng)}, {u(rng), u(rng), 1 + u(rng)}),
                     Eigen::Vector3d(0.1 + 0.05 * u(rng), 0.2, 0.3)});
      write_sequence_frame(dir, i, f, instances, a);
      frames.push_back(f);
      annotations.push_back(a);
    }
  }
  void TearDown() override { fs::remove_all(dir); }

  std::string open_error() {
    return error_of([&] { SequenceReader reader(dir); });
  }

  std::string dir;
  core::Intrinsics k;
  std::vector<InstanceInfo> instances;
  std::vector<render::RenderedFrame> frames;
  std::vector<std::vector<InstanceAnnotation>> annotations;
};

TEST_F(SequenceReaderTest, ReadsBackWhatWasWritten) {
  const SequenceReader reader(dir);
  ASSERT_EQ(reader.size(), 3);
  EXPECT_EQ(reader.intrinsics().width, 32);
  EXPECT_DOUBLE_EQ(reader.intrinsics().fy, 31.0);
  ASSERT_EQ(reader.instances().size(), 2u);
  EXPECT_EQ(reader.instances()[1].name, "mug_b");
  EXPECT_EQ(reader.instances()[1].category_id, 6);
  EXPECT_EQ(reader.instances()[1].mesh_path, "");
  for (int i = 0; i < 3; ++i) {
    const SequenceFrame f = reader.frame(i);
    ASSERT_EQ(f.instances.size(), 2u);
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(f.instances[j].instance_id, j + 1);
      EXPECT_LT(
          (f.instances[j].pose.matrix() - annotations[i][j].pose.matrix()).cwiseAbs().maxCoeff(),
          1e-9);
      EXPECT_LT((f.instances[j].extents - annotations[i][j].extents).cwiseAbs().maxCoeff(), 1e-9);
    }
    EXPECT_EQ(cv::norm(f.rgb, frames[i].rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(f.mask, frames[i].mask, cv::NORM_INF), 0.0);
    EXPECT_LE(cv::norm(f.depth, frames[i].depth, cv::NORM_INF), 0.0005 + 1e-6);  // millimetres
    EXPECT_EQ(f.depth.at<float>(3, 4), 0.0f);
  }
}

TEST_F(SequenceReaderTest, MissingDepthFileIsNamed) {
  fs::remove(dir + "/0001_depth.png");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_depth.png"), HasSubstr("missing")));
}

TEST_F(SequenceReaderTest, MissingFrameIsNamed) {
  for (const char* suffix : {"color.png", "depth.png", "mask.png", "meta.txt", "pose.json"})
    fs::remove(frame_path(dir, 1, suffix));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_"), HasSubstr("frame 1 missing")));
}

TEST_F(SequenceReaderTest, EightBitDepthIsRejected) {
  cv::imwrite(dir + "/0002_depth.png", cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(9)));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0002_depth.png"), HasSubstr("16-bit")));
}

TEST_F(SequenceReaderTest, WrongColourTypeAndSizeAreRejected) {
  cv::imwrite(dir + "/0000_color.png", cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(9)));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0000_color.png"), HasSubstr("8-bit RGB")));
  cv::imwrite(dir + "/0000_color.png", cv::Mat(10, 10, CV_8UC3, cv::Scalar(9)));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0000_color.png"), HasSubstr("10x10")));
  core::write_text_atomic(dir + "/0000_color.png", "not a png at all, just some text");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0000_color.png"), HasSubstr("not a PNG")));
}

TEST_F(SequenceReaderTest, BadMetaLinesNameFileAndLine) {
  const std::string meta = dir + "/0001_meta.txt";
  core::write_text_atomic(meta, "1 1 bottle_a\n2 x mug_b\n");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_meta.txt:2"), HasSubstr("'x'")));
  core::write_text_atomic(meta, "1 1 bottle_a\n\n2 9 mug_b\n");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_meta.txt:3"), HasSubstr("category id 9")));
  core::write_text_atomic(meta, "1 1 bottle_a extra\n");
  EXPECT_THAT(open_error(), HasSubstr("0001_meta.txt:1"));
}

TEST_F(SequenceReaderTest, InstancesMustAgreeAcrossFrames) {
  core::write_text_atomic(dir + "/0002_meta.txt", "1 1 bottle_a\n2 6 mug_c\n");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0002_meta.txt"), HasSubstr("differ")));
}

TEST_F(SequenceReaderTest, BadPoseJsonIsNamed) {
  const std::string pose = dir + "/0001_pose.json";
  core::write_text_atomic(pose, "{\"instances\": [");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_pose.json"), HasSubstr("invalid JSON")));
  core::write_text_atomic(pose, format_pose_json({annotations[1][0]}));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_pose.json"), HasSubstr("instance 2")));
  InstanceAnnotation sheared = annotations[1][1];
  sheared.pose.R(0, 1) += 0.3;
  core::write_text_atomic(pose, format_pose_json({annotations[1][0], sheared}));
  EXPECT_THAT(open_error(), AllOf(HasSubstr("0001_pose.json"), HasSubstr("rigid")));
}

TEST_F(SequenceReaderTest, PosesAndBoxesADepthImageCannotShowAreRefused) {
  const std::string pose = dir + "/0001_pose.json";
  InstanceAnnotation far = annotations[1][1];
  far.pose.t.z() = 1e30;
  core::write_text_atomic(pose, format_pose_json({annotations[1][0], far}));
  EXPECT_THAT(open_error(), HasSubstr("0001_pose.json instance 2 'pose' translation: ("));
  InstanceAnnotation huge = annotations[1][1];
  huge.extents.x() = 100;
  core::write_text_atomic(pose, format_pose_json({annotations[1][0], huge}));
  EXPECT_THAT(open_error(), HasSubstr("0001_pose.json instance 2 'extents': (100, 0.2"));
}

TEST_F(SequenceReaderTest, StrayFrameNumberBeyondTheLimitIsNamed) {
  fs::copy_file(dir + "/0000_color.png", dir + "/99999999999_color.png");
  EXPECT_THAT(open_error(), HasSubstr("99999999999_color.png: frame number 99999999999 is beyond "
                                      "the 100000 frames a sequence may have"));
}

TEST_F(SequenceReaderTest, NocsBackgroundMaskValueBecomesZero) {
  cv::Mat mask = frames[0].mask.clone();
  mask.setTo(255, mask == 0);
  cv::imwrite(dir + "/0000_mask.png", mask);
  const SequenceFrame f = SequenceReader(dir).frame(0);
  EXPECT_EQ(cv::norm(f.mask, frames[0].mask, cv::NORM_INF), 0.0);
}

TEST_F(SequenceReaderTest, SceneJsonGivesFpsAndMeshPaths) {
  core::write_text_atomic(dir + "/meshes/mug_b.obj", "v 0 0 0\n");
  core::write_text_atomic(
      dir + "/scene.json",
      R"({"fps": 15, "instances": [{"instance_id": 2, "mesh": "meshes/mug_b.obj"}]})");
  const SequenceReader reader(dir);
  EXPECT_EQ(reader.fps(), 15.0);
  EXPECT_EQ(reader.instances()[0].mesh_path, "");
  EXPECT_EQ(fs::path(reader.instances()[1].mesh_path), fs::absolute(dir + "/meshes/mug_b.obj"));
  core::write_text_atomic(dir + "/scene.json",
                          R"({"instances": [{"instance_id": 2, "mesh": "meshes/none.obj"}]})");
  EXPECT_THAT(open_error(), AllOf(HasSubstr("scene.json"), HasSubstr("none.obj")));
  for (const auto& [text, named] : std::vector<std::pair<std::string, std::string>>{
           {"[1, 2]", "scene.json: expected an object with 'fps' and 'instances', got array"},
           {R"({"fps": "fast"})", "scene.json: 'fps': expected a positive number, got \"fast\""},
           {R"({"fps": -3})", "scene.json: 'fps': expected a positive number, got -3"},
           {R"({"instances": 5})", "scene.json: 'instances': expected an array, got number"},
           {R"({"instances": [{"instance_id": "2"}]})",
            "scene.json: instances[0]: expected an object with an integer 'instance_id' and a "
            "string 'mesh'"}}) {
    core::write_text_atomic(dir + "/scene.json", text);
    EXPECT_THAT(open_error(), HasSubstr(named)) << text;
  }
}

TEST_F(SequenceReaderTest, RgbdRecordingNeedsOnlyColourAndDepth) {
  for (int i = 0; i < 3; ++i) {
    for (const char* suffix : {"mask.png", "meta.txt", "pose.json"})
      fs::remove(frame_path(dir, i, suffix));
  }
  EXPECT_THAT(open_error(), HasSubstr("missing"));  // no longer a NOCS-layout scene
  const RgbdReader reader(dir);
  ASSERT_EQ(reader.size(), 3);
  EXPECT_DOUBLE_EQ(reader.intrinsics().fx, 30.0);
  for (int i = 0; i < 3; ++i) {
    const SequenceFrame f = reader.frame(i);
    EXPECT_EQ(f.index, i);
    EXPECT_TRUE(f.mask.empty());
    EXPECT_TRUE(f.instances.empty());
    EXPECT_EQ(cv::norm(f.rgb, frames[i].rgb, cv::NORM_INF), 0.0);
    EXPECT_LE(cv::norm(f.depth, frames[i].depth, cv::NORM_INF), 0.0005 + 1e-6);  // millimetres
  }
  EXPECT_THAT(error_of([&] { reader.frame(3); }), HasSubstr("frame 3 out of range 0..2"));
}

TEST_F(SequenceReaderTest, RgbdRecordingNamesAMissingOrWrongImage) {
  const auto rgbd_error = [&] { return error_of([&] { RgbdReader reader(dir); }); };
  EXPECT_EQ(RgbdReader(dir).size(), 3);  // the NOCS layout's other files are ignored
  cv::imwrite(dir + "/0002_depth.png", cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(9)));
  EXPECT_THAT(rgbd_error(), AllOf(HasSubstr("0002_depth.png"), HasSubstr("16-bit")));
  fs::remove(dir + "/0001_color.png");
  EXPECT_THAT(rgbd_error(), AllOf(HasSubstr("0001_color.png"), HasSubstr("missing")));
  for (int i = 0; i < 3; ++i) fs::remove(frame_path(dir, i, "depth.png"));
  fs::remove(dir + "/0000_color.png");
  fs::remove(dir + "/0002_color.png");
  EXPECT_THAT(rgbd_error(), HasSubstr("no frames (expected 0000_color.png"));
}

TEST(ListSequences, NumericOrderAndOnlySceneFolders) {
  const fs::path root = fs::temp_directory_path() / fmt::format("sixpack_list_{}", ::getpid());
  fs::remove_all(root);
  for (const char* name : {"scene_10", "scene_2", "scene_1"})
    core::save_intrinsics(core::Intrinsics{}, (root / name / "intrinsics.txt").string());
  fs::create_directories(root / "notes");
  const std::vector<std::string> scenes = list_sequences(root.string());
  ASSERT_EQ(scenes.size(), 3u);
  EXPECT_EQ(fs::path(scenes[0]).filename(), "scene_1");
  EXPECT_EQ(fs::path(scenes[1]).filename(), "scene_2");
  EXPECT_EQ(fs::path(scenes[2]).filename(), "scene_10");
  EXPECT_THAT(error_of([&] { list_sequences((root / "notes").string()); }), HasSubstr("notes"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace sixpack::data
