#include "eval/compare.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/errors.h"
#include "core/io.h"
#include "core/json.h"

namespace sixpack::eval {
namespace {

namespace fs = std::filesystem;

// A track's frames and its 5°5cm and IoU25 frames.
struct TrackCounts {
  int64_t frames = 0, within_5deg_5cm = 0, iou25 = 0;
};
using TrackKey = std::tuple<int, int>;  // (scene, instance id)
using CategoryTracks = std::map<TrackKey, TrackCounts>;

struct Report {
  std::string path;
  std::vector<std::string> categories;
  std::map<std::string, CategoryTracks> tracks;  // by category
};

std::string report_path(const std::string& path) {
  return fs::is_directory(path) ? (fs::path(path) / "report.json").string() : path;
}

// The tracks of `method` in a report.json. report.json stores 5°5cm as a percentage of the
// track's frames; the count is recovered exactly by rounding.
Report read_report(const std::string& given, const std::string& method) {
  Report r{report_path(given), {}, {}};
  const std::string text = core::read_text(r.path, core::limits::kJsonBytes);
  core::check_json_depth(text, r.path);
  const auto j = nlohmann::json::parse(text, nullptr, false);
  core::check(!j.is_discarded(), "{}: not valid JSON", r.path);
  try {
    r.categories = j.at("categories").get<std::vector<std::string>>();
    for (const auto& m : j.at("methods")) {
      if (m.at("name") != method) continue;
      for (const auto& t : m.value("tracks", nlohmann::json::array())) {
        TrackCounts c;
        c.frames = t.at("frames").get<int64_t>();
        c.within_5deg_5cm =
            std::llround(t.at("5deg5cm").get<double>() * static_cast<double>(c.frames) / 100.0);
        c.iou25 = t.at("frames_iou25").get<int64_t>();
        const TrackKey key{t.at("scene").get<int>(), t.at("instance_id").get<int>()};
        r.tracks[t.at("category").get<std::string>()][key] = c;
      }
      return r;
    }
  } catch (const nlohmann::json::exception& e) {
    core::fail("{}: not an evaluation report: {}", r.path, e.what());
  }
  core::fail("{}: no method \"{}\" in this report", r.path, method);
}

// The two reports' tracks of `category` as paired strata, for one metric.
std::pair<std::vector<TrackHits>, std::vector<TrackHits>> paired_hits(const CategoryTracks& base,
                                                                      const CategoryTracks& other,
                                                                      int64_t TrackCounts::*hits) {
  std::vector<TrackHits> a, b;
  for (const auto& [key, counts] : base) {
    const TrackCounts& o = other.at(key);
    a.push_back({counts.frames, counts.*hits});
    b.push_back({o.frames, o.*hits});
  }
  return {a, b};
}

void check_same_tracks(const Report& base, const Report& other, const std::string& category) {
  const CategoryTracks& a = base.tracks.at(category);
  const CategoryTracks& b = other.tracks.at(category);
  for (const auto& [key, counts] : a) {
    const auto [scene, instance] = key;
    const auto it = b.find(key);
    core::check(it != b.end(),
                "{}: no {} track of scene {}, instance {} (it is in {}): not the same sequences",
                other.path, category, scene, instance, base.path);
    core::check(it->second.frames == counts.frames,
                "{}: the {} track of scene {}, instance {} has {} frames, {} in {}: not the same "
                "sequences",
                other.path, category, scene, instance, it->second.frames, counts.frames, base.path);
  }
  core::check(a.size() == b.size(), "{}: {} {} tracks, {} in {}: not the same sequences",
              other.path, b.size(), category, a.size(), base.path);
}

}  // namespace

Comparison compare_reports(const std::string& base_path, const std::string& base_method,
                           const std::string& other_path, const std::string& other_method,
                           const BootstrapOptions& options) {
  const Report base = read_report(base_path, base_method);
  const Report other = read_report(other_path, other_method);
  Comparison c{base_method, other_method, base.path, other.path, {}, {}, options};
  for (const auto& category : base.categories) {
    if (!base.tracks.count(category) || !other.tracks.count(category)) continue;
    check_same_tracks(base, other, category);
    c.categories.push_back(category);
  }
  core::check(!c.categories.empty(), "{} and {}: no category with tracks of \"{}\" and \"{}\"",
              base.path, other.path, base_method, other_method);
  const std::pair<const char*, int64_t TrackCounts::*> metrics[] = {
      {"5°5cm", &TrackCounts::within_5deg_5cm}, {"IoU25", &TrackCounts::iou25}};
  auto add_rows = [&](const std::string& title, const std::vector<std::string>& categories) {
    for (const auto& [metric, hits] : metrics) {
      StratifiedTracks a, b;
      for (const auto& category : categories) {
        auto [pa, pb] = paired_hits(base.tracks.at(category), other.tracks.at(category), hits);
        a.push_back(std::move(pa));
        b.push_back(std::move(pb));
      }
      int tracks = 0;
      for (const auto& stratum : a) tracks += static_cast<int>(stratum.size());
      c.rows.push_back({title, metric, tracks, pooled_percent(a), pooled_percent(b),
                        difference_interval(a, b, options)});
    }
  };
  for (const auto& category : c.categories) add_rows(category, {category});
  add_rows("overall", c.categories);
  return c;
}

std::string comparison_markdown(const Comparison& c) {
  std::string s = fmt::format(
      "Paired comparison, tracks matched by scene and instance.\nbase: \"{}\" in {}\nnew:  "
      "\"{}\" in {}\n{:.0f} % intervals of new - base from {} paired resamples of the tracks, "
      "drawn within each category; \"yes\": the interval excludes 0.\n\n",
      c.base_method, c.base_path, c.other_method, c.other_path, 100 * c.options.level,
      c.options.resamples);
  s += "| category | metric | tracks | base (%) | new (%) | new - base (points) | resolved |\n";
  s += "|---|---|---|---|---|---|---|\n";
  for (const auto& r : c.rows) {
    s += fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {:+.1f} [{:+.1f}, {:+.1f}] | {} |\n",
                     r.category, r.metric, r.tracks, r.base, r.other, r.other - r.base,
                     r.difference.low, r.difference.high, r.resolved() ? "yes" : "no");
  }
  return s;
}

}  // namespace sixpack::eval
