// `sixpack compare` on hand-made reports: tracks are paired by scene and instance (not by order),
// a uniform gain on every track is resolved exactly, and reports of other sequences, other
// methods or bad files are errors naming the file.
#include "eval/compare.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/io.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::eval {
namespace {

struct Track {
  int scene, instance;
  int frames;
  double percent_5deg_5cm;
  int frames_iou25;
};

// One method of a report.json whose tracks are all cameras.
nlohmann::json method_json(const std::string& name, const std::vector<Track>& tracks) {
  nlohmann::json method = {{"name", name}, {"tracks", nlohmann::json::array()}};
  for (const auto& t : tracks) {
    method["tracks"].push_back({{"scene", t.scene},
                                {"instance_id", t.instance},
                                {"category", "camera"},
                                {"frames", t.frames},
                                {"5deg5cm", t.percent_5deg_5cm},
                                {"frames_iou25", t.frames_iou25}});
  }
  return method;
}

// A report.json with these methods.
std::string write_methods(const std::string& path, const std::vector<nlohmann::json>& methods) {
  const nlohmann::json j = {{"categories", {"camera"}}, {"methods", methods}};
  core::write_text_atomic(path, j.dump());
  return path;
}
// A report.json with one method, "ours".
std::string write_report(const std::string& path, const std::vector<Track>& tracks) {
  return write_methods(path, {method_json("ours", tracks)});
}

using Compare = testing::TempDirTest;

TEST_F(Compare, PairsTracksBySceneAndInstanceAndResolvesAUniformGain) {
  // Every track gains 2 of its 10 frames in 5°5cm (+20 points), whatever its level, so every
  // paired resample differs by exactly +20; the new report lists its tracks in another order.
  const auto base = write_report(path("a.json"), {{1, 3, 10, 0, 10}, {2, 3, 10, 60, 5}});
  const auto other = write_report(path("b.json"), {{2, 3, 10, 80, 5}, {1, 3, 10, 20, 10}});
  const Comparison c = compare_reports(base, "ours", other, "ours", {});
  ASSERT_EQ(c.categories, std::vector<std::string>{"camera"});
  ASSERT_EQ(c.rows.size(), 4u);  // camera, overall x 5°5cm, IoU25
  const ComparisonRow& r = c.rows[0];
  EXPECT_EQ(r.metric, "5°5cm");
  EXPECT_EQ(r.tracks, 2);
  EXPECT_DOUBLE_EQ(r.base, 30.0);
  EXPECT_DOUBLE_EQ(r.other, 50.0);
  EXPECT_DOUBLE_EQ(r.difference.low, 20.0);
  EXPECT_DOUBLE_EQ(r.difference.high, 20.0);
  EXPECT_TRUE(r.resolved());
  // IoU25 is unchanged on every track: a zero interval, not resolved.
  EXPECT_DOUBLE_EQ(c.rows[1].difference.low, 0.0);
  EXPECT_DOUBLE_EQ(c.rows[1].difference.high, 0.0);
  EXPECT_FALSE(c.rows[1].resolved());
  EXPECT_EQ(c.rows[2].category, "overall");
  const std::string md = comparison_markdown(c);
  EXPECT_NE(md.find("| camera | 5°5cm | 2 | 30.0 | 50.0 | +20.0 [+20.0, +20.0] | yes |"),
            std::string::npos)
      << md;
}

TEST_F(Compare, OppositeChangesAreNotResolved) {
  // One track gains 100 points, the other loses 100: paired resamples of the two give -100
  // (the second twice), 0 and +100.
  const auto base = write_report(path("a.json"), {{1, 3, 10, 0, 0}, {2, 3, 10, 100, 0}});
  const auto other = write_report(path("b.json"), {{1, 3, 10, 100, 0}, {2, 3, 10, 0, 0}});
  const ComparisonRow r = compare_reports(base, "ours", other, "ours", {}).rows[0];
  EXPECT_DOUBLE_EQ(r.other - r.base, 0.0);
  EXPECT_DOUBLE_EQ(r.difference.low, -100.0);
  EXPECT_DOUBLE_EQ(r.difference.high, 100.0);
  EXPECT_FALSE(r.resolved());
}

TEST_F(Compare, TwoMethodsOfOneReport) {
  write_methods(path("report.json"),
                {method_json("ICP", {{1, 6, 4, 25, 4}}), method_json("ours", {{1, 6, 4, 75, 4}})});
  const Comparison c = compare_reports(dir.string(), "ICP", dir.string(), "ours", {});
  EXPECT_DOUBLE_EQ(c.rows[0].base, 25.0);
  EXPECT_DOUBLE_EQ(c.rows[0].other, 75.0);
  EXPECT_DOUBLE_EQ(c.rows[0].difference.low, 50.0);
  EXPECT_NE(comparison_markdown(c).find("base: \"ICP\" in "), std::string::npos);
}

TEST_F(Compare, OtherSequencesMethodsOrFilesAreErrorsNamingTheFile) {
  const auto base = write_report(path("a.json"), {{1, 3, 10, 0, 10}});
  const auto other_scene = write_report(path("b.json"), {{5, 3, 10, 0, 10}});
  const auto other_length = write_report(path("c.json"), {{1, 3, 12, 0, 10}});
  core::write_text_atomic(path("bad.json"), "{ not json");
  const auto message = [&](const std::string& a, const std::string& b, const char* method) {
    try {
      compare_reports(a, method, b, method, {});
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(base, other_scene, "ours").find("b.json: no camera track of scene 1"),
            std::string::npos);
  EXPECT_NE(message(base, other_length, "ours").find("c.json: the camera track of scene 1"),
            std::string::npos);
  EXPECT_NE(message(base, base, "ICP").find("a.json: no method \"ICP\""), std::string::npos);
  EXPECT_NE(message(base, path("bad.json"), "ours").find("bad.json: not valid JSON"),
            std::string::npos);
  // A run directory stands for its report.json.
  write_report(path("report.json"), {{1, 3, 10, 0, 10}});
  EXPECT_EQ(message(dir.string(), base, "ours"), "no error");
}

}  // namespace
}  // namespace sixpack::eval
