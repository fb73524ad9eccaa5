#pragma once
// `sixpack compare`: two evaluations of the same sequences (two models, two tracker settings, or
// two methods of one report) compared track by track. The difference of their pooled 5°5cm and
// IoU25 gets a paired bootstrap interval (eval/bootstrap.h): each track is drawn with its own
// counterpart, so the spread between easy and hard tracks, which both runs share, drops out. This
// resolves smaller differences than comparing the two reports' own intervals.
#include <string>
#include <vector>

#include "eval/bootstrap.h"

namespace sixpack::eval {

struct ComparisonRow {
  std::string category;  // or "overall"
  std::string metric;    // "5°5cm" or "IoU25"
  int tracks = 0;
  double base = 0, other = 0;  // pooled percentages
  Interval difference;         // other - base, percentage points
  // The interval excludes 0.
  bool resolved() const { return difference.low > 0 || difference.high < 0; }
};

struct Comparison {
  std::string base_method, other_method, base_path, other_path;
  std::vector<std::string> categories;  // evaluated by both, in the reports' order
  std::vector<ComparisonRow> rows;      // per category, then overall
  BootstrapOptions options;
};

// Reads the tracks of base_method in `base` and of other_method in `other`: report.json files,
// run directories holding one, or the same file twice. Tracks are matched by category, scene and
// instance over the categories both have; a category whose tracks or frame counts differ between
// the two, a missing method or no shared category is a core::Error naming the file.
Comparison compare_reports(const std::string& base, const std::string& base_method,
                           const std::string& other, const std::string& other_method,
                           const BootstrapOptions& options);

// Markdown: one table row per category and metric, overall last.
std::string comparison_markdown(const Comparison& comparison);

}  // namespace sixpack::eval
