// `sixpack eval` end to end on a tiny generated benchmark with a briefly trained smoke model: every
// method tracks every frame, each track knows how much of its object the first frame showed, ours
// is also timed alone, the numbers do not depend on how many threads track, and the poses it
// writes score to its report's figures to the last digit.
#include "eval/evaluation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <set>

#include "autograd/product_threads.h"
#include "core/io.h"
#include "data/categories.h"
#include "data/sequence_reader.h"
#include "eval/eval_config.h"
#include "eval/pose_file.h"
#include "eval/report.h"
#include "eval/scoring.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace sixpack::eval {
namespace {

namespace fs = std::filesystem;

class EvaluationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = (fs::temp_directory_path() / ("sixpack_eval_" + std::to_string(::getpid()))).string();
    fs::remove_all(root);
    const core::Config smoke = core::Config::load(
        train::train_schema(), "configs/smoke.yaml",
        {"run.root=" + root, "run.name=model", "schedule.steps=4", "schedule.val_every=4"});
    train::TrainOptions options;
    options.quiet = true;
    train::train(smoke, options);
  }
  static void TearDownTestSuite() { fs::remove_all(root); }

  static EvalResults run(int threads) {
    const core::Config config = core::Config::defaults(
        eval_schema(),
        {"run.root=" + root, "sequences.root=" + root + "/sequences", "sequences.scenes=1",
         "sequences.frames=6", "models.mug=" + root + "/model", "no_anchor.mug=" + root + "/model",
         "methods.icp_object_points=true", "methods.ours_icp=true", "robustness.seeds=1",
         "robustness.drop_fraction=0.34", "report.sample_frames=1", "report.resamples=500",
         "report.confidence=0.9", "report.solo_frames=4", "threads=" + std::to_string(threads)});
    const std::string out = root + "/report_" + std::to_string(threads);
    fs::create_directories(out);
    return evaluate(config, out);
  }
  static std::string root;
};
std::string EvaluationTest::root;

TEST_F(EvaluationTest, EveryMethodScoresEveryFrame) {
  const EvalResults r = run(1);
  ASSERT_EQ(r.categories, std::vector<std::string>{"mug"});
  // The mug's visible pixels in the first frame, counted here from the scene's mask file.
  const data::SequenceReader reader(data::list_sequences(root + "/sequences").at(0));
  int mug_id = 0;
  for (const auto& info : reader.instances()) {
    if (data::category_by_id(info.category_id).name == "mug") mug_id = info.instance_id;
  }
  const int visible = cv::countNonZero(reader.frame(0).mask == mug_id);
  ASSERT_GT(visible, 0);
  std::vector<std::string> names;
  for (const auto& m : r.methods) {
    names.push_back(m.name);
    const Summary summary = m.overall().summary();
    EXPECT_EQ(summary.frames, 6) << m.name;  // one mug, 6 frames
    EXPECT_LT(summary.lost, summary.frames) << m.name;
    ASSERT_EQ(m.tracks.size(), 1u) << m.name;  // the one mug of the one scene
    EXPECT_EQ(m.tracks[0].scene, 1);
    EXPECT_EQ(m.tracks[0].category, "mug");
    EXPECT_EQ(m.tracks[0].summary.percent_5deg_5cm, summary.percent_5deg_5cm) << m.name;
    EXPECT_EQ(m.tracks[0].summary.lost, summary.lost) << m.name;
    EXPECT_EQ(m.tracks[0].start_pixels, visible) << m.name;
    EXPECT_EQ(m.tracks[0].held, held_frames(m.by_category.at("mug").sequences().at(0))) << m.name;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"ICP", kIcpObjectPoints, "no-anchor", "ours w/o temporal",
                                      "ours, centre anchor", kOursIcp, "ours"}));
  ASSERT_EQ(r.init_seeds.size(), 1u);
  ASSERT_EQ(r.dropped_frames.size(), 1u);
  EXPECT_EQ(r.dropped_frames[0].frames, 4);  // 2 of 6 frames removed, never the first
  EXPECT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.intervals.resamples, 500);  // the report's bootstrap follows the config
  EXPECT_EQ(r.intervals.level, 0.9);
  EXPECT_EQ(r.intervals.seed, 1u);
  // Timed alone: the first 4 frames of the one mug, the median of three runs, on two product
  // threads, which the calling thread gets back afterwards.
  EXPECT_EQ(r.solo().frames, 4);
  EXPECT_GT(r.solo().seconds, 0);
  ASSERT_EQ(r.solo_categories.size(), 1u);
  EXPECT_EQ(r.solo_categories[0].name, "mug");
  EXPECT_EQ(r.solo_categories[0].frames, 4);
  EXPECT_EQ(r.solo_categories[0].seconds, r.solo().seconds);
  EXPECT_EQ(r.solo_threads, 2);
  EXPECT_EQ(r.solo_repeats, 3);
  EXPECT_EQ(autograd::product_threads(), 1);
}

TEST_F(EvaluationTest, ThreadsDoNotChangeTheNumbers) {
  const EvalResults one = run(1), two = run(2);
  ASSERT_EQ(one.methods.size(), two.methods.size());
  for (size_t i = 0; i < one.methods.size(); ++i) {
    const Summary a = one.methods[i].overall().summary(), b = two.methods[i].overall().summary();
    EXPECT_EQ(a.percent_5deg_5cm, b.percent_5deg_5cm) << one.methods[i].name;
    EXPECT_EQ(a.percent_iou25, b.percent_iou25) << one.methods[i].name;
    EXPECT_DOUBLE_EQ(a.rotation_deg_all, b.rotation_deg_all) << one.methods[i].name;
    EXPECT_DOUBLE_EQ(a.translation_cm_all, b.translation_cm_all) << one.methods[i].name;
    EXPECT_EQ(a.lost, b.lost) << one.methods[i].name;
  }
}

// The accuracy figures of a method in report.json: all but its timing.
void expect_same_scores(const nlohmann::json& scored, const nlohmann::json& evaluated) {
  ASSERT_FALSE(evaluated.at("tracks").empty());
  for (const char* key : {"name", "frames", "overall", "categories", "tracks"})
    EXPECT_EQ(scored.at(key), evaluated.at(key)) << evaluated.at("name") << ": " << key;
}

TEST_F(EvaluationTest, ItsPosesScoreToItsReportToTheLastDigit) {
  const EvalResults r = run(1);
  const std::string out = root + "/report_1";
  write_report(r, out, "evaluated");
  // Every method's poses but the dropped-frames run's, which has none for the dropped frames.
  std::set<std::string> folders, expected;
  for (const auto& entry : fs::directory_iterator(out + "/poses"))
    folders.insert(entry.path().filename().string());
  for (const auto* group : {&r.methods, &r.init_seeds}) {
    for (const auto& m : *group) expected.insert(method_folder(m.name));
  }
  EXPECT_EQ(folders, expected);

  const auto score = [&](const std::vector<MethodResult>& methods) {
    ScoreRequest request;
    request.sequences = root + "/sequences";
    request.intervals = r.intervals;
    for (const auto& m : methods) {
      request.pose_dirs.push_back(out + "/poses/" + method_folder(m.name));
      request.methods.push_back(m.name);
    }
    return nlohmann::json::parse(format_report(score_pose_files(request), "scored").json);
  };
  const auto evaluated = nlohmann::json::parse(core::read_text(out + "/report.json"));
  const auto scored = score(r.methods);
  EXPECT_EQ(scored.at("sequences"), evaluated.at("sequences"));
  EXPECT_EQ(scored.at("categories"), evaluated.at("categories"));
  EXPECT_EQ(scored.at("intervals"), evaluated.at("intervals"));
  ASSERT_EQ(scored.at("methods").size(), r.methods.size());
  for (size_t i = 0; i < r.methods.size(); ++i)
    expect_same_scores(scored.at("methods").at(i), evaluated.at("methods").at(i));
  expect_same_scores(score(r.init_seeds).at("methods").at(0),
                     evaluated.at("robustness").at("init_seeds").at(0));
}

}  // namespace
}  // namespace sixpack::eval
