// `sixpack score` on two tiny generated scenes: pose files of the GT score 100 %, the GT turned by
// 6° scores 0 % 5°5cm, folders are scored side by side, and a folder with a wrong file is refused
// naming the file.
#include "eval/scoring.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "core/io.h"
#include "data/sequences.h"
#include "tests/testing/error_of.h"

namespace sixpack::eval {
namespace {

namespace fs = std::filesystem;
using testing::error_of;

constexpr int kScenes = 2, kFrames = 3;

class ScoringTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = fs::temp_directory_path() / fmt::format("sixpack_scoring_{}", ::getpid());
    fs::remove_all(root);
    data::SequenceSettings settings;
    settings.scenes = kScenes;
    settings.frames = kFrames;
    settings.intrinsics = core::Intrinsics{60.0, 60.0, 31.5, 23.5, 64, 48};
    settings.distractors = 0;
    settings.occluders = 0;
    data::make_sequences(settings, (root / "sequences").string());
  }
  static void TearDownTestSuite() { fs::remove_all(root); }

  void SetUp() override {
    dir = root / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir);
  }

  // Pose files of every instance of every scene into dir/<folder>: GT, turned by `degrees` about
  // the object's x axis, over the first `frames` frames (0: all).
  std::string write_gt(const std::string& folder, double degrees = 0, int frames = 0) const {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const auto scenes = data::list_sequences(sequences());
    for (size_t s = 0; s < scenes.size(); ++s) {
      const data::SequenceReader reader(scenes[s]);
      for (size_t i = 0; i < reader.instances().size(); ++i) {
        TrackPoses poses;
        for (int f = 0; f < (frames > 0 ? frames : reader.size()); ++f) {
          core::Pose p = reader.annotations(f)[i].pose;
          p.R = p.R * turn;
          poses.push_back({f, p});
        }
        const int id = reader.instances()[i].instance_id;
        core::write_text_atomic(path(folder + "/" + pose_file_name(static_cast<int>(s) + 1, id)),
                                format_poses(poses));
      }
    }
    return path(folder);
  }

  ScoreRequest request(const std::vector<std::string>& folders) const {
    ScoreRequest r;
    r.sequences = sequences();
    r.pose_dirs = folders;
    r.intervals.resamples = 100;
    return r;
  }

  static std::string sequences() { return (root / "sequences").string(); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  static inline fs::path root;
  fs::path dir;
};

TEST_F(ScoringTest, GtScoresFullMarksAndGtTurnedSixDegreesNone) {
  const EvalResults r = score_pose_files(request({write_gt("gt"), write_gt("turned", 6)}));
  EXPECT_EQ(r.sequences, kScenes);
  EXPECT_EQ(r.categories,
            (std::vector<std::string>{"bottle", "bowl", "camera", "can", "laptop", "mug"}));
  ASSERT_EQ(r.methods.size(), 2u);
  EXPECT_EQ(r.methods[0].name, "gt");
  EXPECT_EQ(r.methods[1].name, "turned");
  EXPECT_TRUE(r.from_pose_files);
  for (const auto& m : r.methods) {
    EXPECT_EQ(m.tracks.size(), 6u * kScenes) << m.name;
    EXPECT_EQ(m.frames, 6 * kScenes * kFrames) << m.name;
    EXPECT_EQ(m.tracks[0].scene, 1);
    EXPECT_EQ(m.tracks.back().scene, kScenes);
  }
  const Summary gt = r.methods[0].overall().summary(), turned = r.methods[1].overall().summary();
  EXPECT_EQ(gt.percent_5deg_5cm, 100.0);
  EXPECT_EQ(gt.percent_iou25, 100.0);
  EXPECT_EQ(gt.lost, 0);
  EXPECT_EQ(turned.percent_5deg_5cm, 0.0);
  // Symmetric or not, a turn about x moves the object's y axis by the whole 6°.
  EXPECT_NEAR(turned.rotation_deg_all, 6.0, 1e-9);
  EXPECT_NEAR(turned.translation_cm_all, 0.0, 1e-12);
}

TEST_F(ScoringTest, FrameCountFollowsTheFramesScored) {
  ScoreRequest r = request({write_gt("two", 0, 2)});
  EXPECT_NE(error_of([&] { score_pose_files(r); }).find("scene_1_"), std::string::npos);
  r.max_frames = 2;
  EXPECT_EQ(score_pose_files(r).methods[0].frames, 6 * kScenes * 2);
  r.pose_dirs = {write_gt("all")};
  EXPECT_NE(error_of([&] { score_pose_files(r); }).find(": frame 2, but the sequence has 2 frames"),
            std::string::npos);
}

TEST_F(ScoringTest, AWrongFileIsNamedAndRefused) {
  const std::string gt = write_gt("gt");
  const data::SequenceReader scene(data::list_sequences(sequences()).at(0));
  const std::string first = pose_file_name(1, scene.instances()[0].instance_id);
  const std::string lines = core::read_text(gt + "/" + first);
  int copies = 0;
  // The error of the GT folder with `name` (re)written as `text`.
  const auto with = [&](const std::string& name, const std::string& text) {
    const std::string folder = path(fmt::format("bad_{}", ++copies));
    fs::copy(gt, folder);
    core::write_text_atomic(folder + "/" + name, text);
    return error_of([&] { score_pose_files(request({folder})); });
  };
  const std::string wrong_instance = with("scene_1_99.txt", lines);
  EXPECT_NE(wrong_instance.find("/scene_1_99.txt: scene 1 ("), std::string::npos) << wrong_instance;
  EXPECT_NE(wrong_instance.find("has no instance 99; its instances are"), std::string::npos)
      << wrong_instance;
  EXPECT_NE(with("scene_3_1.txt", lines).find("/scene_3_1.txt: no scene 3: "), std::string::npos);
  EXPECT_NE(with("notes.txt", lines).find("/notes.txt: not a pose file's name"), std::string::npos);
  const std::string skips = lines.substr(0, lines.find('\n') + 1) + "2 lost\n";
  EXPECT_NE(with(first, skips).find("/" + first + ":2: frame 2 where frame 1 was expected"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { score_pose_files(request({dir.string()})); }).find(": a folder; --poses"),
      std::string::npos);
  EXPECT_NE(error_of([&] {
              score_pose_files(request({gt, gt}));
            }).find("method name \"gt\" is taken by an earlier folder"),
            std::string::npos);
}

}  // namespace
}  // namespace sixpack::eval
