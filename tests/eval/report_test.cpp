// report.md for a method that has no model for some category: its cells there are "-", and its
// overall is marked as covering fewer categories instead of reading as 0 %.
#include "eval/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/io.h"

namespace sixpack::eval {
namespace {

MetricAccumulator perfect_frames(int n) {
  MetricAccumulator acc;
  for (int i = 0; i < n; ++i) acc.add(FrameResult{core::Pose::identity(), core::Pose::identity()});
  return acc;
}

TEST(Report, MissingCategoryIsADashAndPartialOverallIsMarked) {
  EvalResults r;
  r.categories = {"bowl", "mug"};
  r.methods.resize(2);
  r.methods[0].name = "everywhere";
  r.methods[0].by_category = {{"bowl", perfect_frames(3)}, {"mug", perfect_frames(3)}};
  r.methods[1].name = "mug only";
  r.methods[1].by_category = {{"mug", perfect_frames(3)}};
  const auto dir =
      std::filesystem::temp_directory_path() / ("sixpack_report_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_report(r, dir.string(), "test");
  const std::string md = core::read_text((dir / "report.md").string());
  std::filesystem::remove_all(dir);
  EXPECT_NE(md.find("| bowl | 5°5cm (%) | 100.0 | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mug | 5°5cm (%) | 100.0 | 100.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **overall** | 5°5cm (%) | 100.0 | 100.0* |"), std::string::npos) << md;
  EXPECT_NE(md.find("\\* over the categories this method has a model for only."),
            std::string::npos);
}

}  // namespace
}  // namespace sixpack::eval
