// report.md for a method that has no model for some category: its cells there are "-", and its
// overall is marked as covering fewer categories instead of reading as 0 %; the tracker options
// of "ours" are named; report.json lists each track's scores, and report.md tabulates them.
#include "eval/report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/io.h"
#include "eval/tracker.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::eval {
namespace {

MetricAccumulator perfect_frames(int n) {
  MetricAccumulator acc;
  for (int i = 0; i < n; ++i) acc.add(FrameResult{core::Pose::identity(), core::Pose::identity()});
  return acc;
}

// Tracks of n frames each, one sequence per track: track k passes passes[k] frames, the rest lost.
MetricAccumulator tracks_passing(int n, const std::vector<int>& passes) {
  MetricAccumulator acc;
  for (const int pass : passes) {
    acc.next_sequence();
    for (int i = 0; i < n; ++i) {
      FrameResult f{core::Pose::identity(), core::Pose::identity()};
      if (i >= pass) f.predicted.reset();
      acc.add(f);
    }
  }
  return acc;
}

using Report = testing::TempDirTest;

TEST_F(Report, ConfidenceIntervalsResampleWholeTracks) {
  // ICP passes every frame of both mug tracks; ours all of one track and none of the other, so
  // its resamples are 0 %, 50 % and 100 % and the paired ratio's are 0, 0.5 and 1.
  EvalResults r;
  r.categories = {"mug"};
  r.methods.resize(2);
  r.methods[0].name = "ICP";
  r.methods[0].by_category = {{"mug", tracks_passing(4, {4, 4})}};
  r.methods[1].name = "ours";
  r.methods[1].by_category = {{"mug", tracks_passing(4, {4, 0})}};
  write_report(r, dir.string(), "test");
  const std::string md = core::read_text(path("report.md"));
  EXPECT_NE(md.find("## Confidence intervals\n\n95 % percentile-bootstrap intervals: 2000"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| mug | 5°5cm (%) | 100.0 [100.0, 100.0] | 50.0 [0.0, 100.0] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| **overall** | IoU25 (%) | 100.0 [100.0, 100.0] | 50.0 [0.0, 100.0] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("ours / ICP, overall 5°5cm: 0.50 (95 % interval 0.00–1.00"), std::string::npos)
      << md;
  const auto json = nlohmann::json::parse(core::read_text(path("report.json")));
  const auto& intervals = json.at("intervals");
  EXPECT_EQ(intervals.at("methods").at("ours").at("mug").at("5deg5cm"),
            nlohmann::json({50.0, 0.0, 100.0}));
  EXPECT_EQ(intervals.at("ours_over_icp_5deg5cm"), nlohmann::json({0.5, 0.0, 1.0}));

  r.intervals.resamples = 0;
  write_report(r, dir.string(), "test");
  EXPECT_EQ(core::read_text(path("report.md")).find("Confidence intervals"), std::string::npos);
}

TEST_F(Report, MissingCategoryIsADashAndPartialOverallIsMarked) {
  EvalResults r;
  r.categories = {"bowl", "mug"};
  r.methods.resize(2);
  r.methods[0].name = "everywhere";
  r.methods[0].by_category = {{"bowl", perfect_frames(3)}, {"mug", perfect_frames(3)}};
  r.methods[1].name = "mug only";
  r.methods[1].by_category = {{"mug", perfect_frames(3)}};
  r.methods[1].tracks = {{2, 7, "mug", perfect_frames(3).summary()}};
  TrackerOptions options;
  options.velocity_gain = 1;
  options.num_points = 1000;
  options.stratified = false;
  options.max_step_translation = 0.05;
  options.max_step_rotation = 0;
  r.tracker = describe(options);
  write_report(r, dir.string(), "test");
  const std::string md = core::read_text(path("report.md"));
  EXPECT_NE(md.find("Tracker of \"ours\": velocity gain 1 (the paper's"), std::string::npos) << md;
  EXPECT_NE(md.find("1000 points per frame (random sampling)"), std::string::npos) << md;
  EXPECT_NE(md.find("steps beyond 5 cm or 0 rad rejected (0: no gate)"), std::string::npos) << md;
  EXPECT_NE(md.find("| bowl | 5°5cm (%) | 100.0 | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mug | 5°5cm (%) | 100.0 | 100.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **overall** | 5°5cm (%) | 100.0 | 100.0* |"), std::string::npos) << md;
  EXPECT_NE(md.find("\\* over the categories this method has a model for only."),
            std::string::npos);
  EXPECT_NE(md.find("| **overall** | 5°5cm (%) | 100.0 [100.0, 100.0] | 100.0 [100.0, 100.0]* |"),
            std::string::npos)
      << md;
  const auto json = nlohmann::json::parse(core::read_text(path("report.json")));
  const auto& track = json.at("methods").at(1).at("tracks").at(0);
  EXPECT_EQ(track.at("scene"), 2);
  EXPECT_EQ(track.at("instance_id"), 7);
  EXPECT_EQ(track.at("category"), "mug");
  EXPECT_EQ(track.at("5deg5cm"), 100.0);
  EXPECT_FALSE(track.contains("stability_5deg5cm"));
}

TEST_F(Report, TracksShowWhichRanAwayAndHowVisibleTheyStarted) {
  // ICP holds both tracks to the end; ours has no bowl and loses the mug after its second frame.
  // Rows follow (scene, instance), not the order the tracks were listed in.
  EvalResults r;
  r.categories = {"bowl", "mug"};
  r.methods.resize(2);
  r.methods[0].name = "ICP";
  r.methods[0].tracks = {{2, 2, "bowl", perfect_frames(4).summary(), 4, 0},
                         {1, 6, "mug", perfect_frames(4).summary(), 4, 1500}};
  const MetricAccumulator lets_go = tracks_passing(4, {2});
  r.methods[1].name = "ours";
  r.methods[1].tracks = {
      {1, 6, "mug", lets_go.summary(), held_frames(lets_go.sequences()[0]), 1500}};
  write_report(r, dir.string(), "test");
  const std::string md = core::read_text(path("report.md"));
  EXPECT_NE(md.find("| scene | category | visible (px) | frames | ICP | ours |\n|---|---|---|---|"
                    "---|---|\n| 1 | mug | 1500 | 4 | 100.0 / 100.0 / 4 | 50.0 / 50.0 / 2 |\n"
                    "| 2 | bowl | 0 | 4 | 100.0 / 100.0 / 4 | - |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Tracks held to their last frame: ICP 2 of 2, ours 0 of 1."), std::string::npos)
      << md;
  const auto json = nlohmann::json::parse(core::read_text(path("report.json")));
  const auto& track = json.at("methods").at(1).at("tracks").at(0);
  EXPECT_EQ(track.at("held_frames"), 2);
  EXPECT_EQ(track.at("start_pixels"), 1500);
}

TEST_F(Report, SpeedAloneIsReportedOnlyWhenMeasured) {
  EvalResults r;
  r.categories = {"mug"};
  r.methods.resize(1);
  r.methods[0].name = "ours";
  write_report(r, dir.string(), "test");
  EXPECT_EQ(core::read_text(path("report.md")).find("Ours alone"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(core::read_text(path("report.json"))).contains("speed_alone"));
  // 300 frames in 2.5 s: 120 frames/s, of which the mug's 200 in 1.25 s (160 frames/s) and the
  // can's 100 in 1.25 s (80).
  r.solo_categories.resize(2);
  r.solo_categories[0] = {.name = "mug", .frames = 200, .seconds = 1.25};
  r.solo_categories[1] = {.name = "can", .frames = 100, .seconds = 1.25};
  r.solo_threads = 2;
  r.solo_repeats = 3;
  write_report(r, dir.string(), "test");
  const std::string md = core::read_text(path("report.md"));
  EXPECT_NE(md.find("split over 2 thread(s) (`sixpack track`'s default is 2): 120.0 frames/s over "
                    "300 frames"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("median of 3 runs, the runs going round the categories); by category: mug "
                    "160.0, can 80.0."),
            std::string::npos)
      << md;
  const auto json = nlohmann::json::parse(core::read_text(path("report.json")));
  EXPECT_EQ(json.at("speed_alone").at("frames"), 300);
  EXPECT_DOUBLE_EQ(json.at("speed_alone").at("frames_per_second").get<double>(), 120.0);
  const auto& can = json.at("speed_alone").at("categories").at("can");
  EXPECT_EQ(can.at("frames"), 100);
  EXPECT_DOUBLE_EQ(can.at("frames_per_second").get<double>(), 80.0);
}

}  // namespace
}  // namespace sixpack::eval
