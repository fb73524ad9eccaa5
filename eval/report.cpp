#include "eval/report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>
#include <utility>

#include "core/io.h"
#include "core/svg_plot.h"

namespace sixpack::eval {

namespace {

std::string number(double v, int digits = 1) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-";
}

// One Table I block: rows 5°5cm / IoU25 / R_err / T_err, a column per method. A column without
// frames (no model for the category) is "-"; a `partial` one is marked "*".
std::string table_block(const std::string& title, const std::vector<Summary>& columns,
                        const std::vector<bool>& partial = {}) {
  std::string s;
  auto row = [&](const char* name, auto value) {
    s += fmt::format("| {} | {} |", title, name);
    for (size_t i = 0; i < columns.size(); ++i) {
      const bool marked = i < partial.size() && partial[i];
      s += " " + (columns[i].frames > 0 ? value(columns[i]) + (marked ? "*" : "") : "-") + " |";
    }
    s += "\n";
  };
  row("5°5cm (%)", [](const Summary& c) { return number(c.percent_5deg_5cm); });
  row("IoU25 (%)", [](const Summary& c) { return number(c.percent_iou25); });
  row("R_err (°)", [](const Summary& c) { return number(c.rotation_deg_iou25); });
  row("T_err (cm)", [](const Summary& c) { return number(c.translation_cm_iou25); });
  row("R_err all (°)", [](const Summary& c) { return number(c.rotation_deg_all); });
  row("T_err all (cm)", [](const Summary& c) { return number(c.translation_cm_all); });
  row("lost (%)", [](const Summary& c) {
    return number(c.frames > 0 ? 100.0 * static_cast<double>(c.lost) / static_cast<double>(c.frames)
                               : NAN);
  });
  return s;
}

constexpr const char* kPartialNote =
    "\n\\* over the categories this method has a model for only.\n";

bool covers_fewer(const MethodResult& m, const EvalResults& r) {
  return m.by_category.size() < r.categories.size();
}

// "| <leading> ... | <method> ... |" and its rule.
std::string table_header(const std::vector<MethodResult>& methods,
                         const std::vector<std::string>& leading = {"category", "metric"}) {
  std::string s = "|";
  for (const auto& column : leading) s += " " + column + " |";
  for (const auto& m : methods) s += " " + m.name + " |";
  s += "\n|";
  for (size_t i = 0; i < leading.size() + methods.size(); ++i) s += "---|";
  return s + "\n";
}

std::string main_table(const EvalResults& r) {
  std::string s = table_header(r.methods);
  for (const auto& category : r.categories) {
    std::vector<Summary> columns;
    for (const auto& m : r.methods) {
      const auto it = m.by_category.find(category);
      columns.push_back(it != m.by_category.end() ? it->second.summary() : Summary{});
    }
    s += table_block(category, columns);
  }
  std::vector<Summary> overall;
  std::vector<bool> partial;
  for (const auto& m : r.methods) {
    overall.push_back(m.overall().summary());
    partial.push_back(covers_fewer(m, r));
  }
  s += table_block("**overall**", overall, partial);
  if (std::find(partial.begin(), partial.end(), true) != partial.end()) {
    s += kPartialNote;
  }
  return s;
}

// Bootstrap intervals (eval/bootstrap.h) of the 5°5cm and IoU25 percentages, per category and
// overall, for the main methods; a track is one sequence of a category's accumulator.
using FramePass = bool (FrameMetrics::*)() const;

std::vector<TrackHits> track_hits(const MethodResult& m, const std::string& category,
                                  FramePass pass) {
  std::vector<TrackHits> hits;
  const auto it = m.by_category.find(category);
  if (it == m.by_category.end()) return hits;
  for (const auto& sequence : it->second.sequences()) {
    TrackHits t{static_cast<int64_t>(sequence.size()), 0};
    for (const auto& f : sequence) t.hits += (f.*pass)();
    hits.push_back(t);
  }
  return hits;
}

StratifiedTracks stratified_hits(const MethodResult& m, const std::vector<std::string>& categories,
                                 FramePass pass) {
  StratifiedTracks strata;
  for (const auto& category : categories) strata.push_back(track_hits(m, category, pass));
  return strata;
}

const MethodResult* find_method(const EvalResults& r, const std::string& name) {
  for (const auto& m : r.methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

struct IntervalCell {
  double value;
  Interval interval;
};

IntervalCell interval_cell(const StratifiedTracks& strata, const BootstrapOptions& o) {
  return {pooled_percent(strata), percent_interval(strata, o)};
}

std::string format_cell(const IntervalCell& c) {
  if (!std::isfinite(c.value)) return "-";
  return fmt::format("{} [{}, {}]", number(c.value), number(c.interval.low),
                     number(c.interval.high));
}

// ours / ICP on overall 5°5cm with its paired interval, over the categories both have.
std::optional<IntervalCell> ours_over_icp(const EvalResults& r) {
  const MethodResult* ours = find_method(r, "ours");
  const MethodResult* icp = find_method(r, "ICP");
  if (!ours || !icp) return std::nullopt;
  std::vector<std::string> shared;
  for (const auto& category : r.categories) {
    if (ours->by_category.count(category) && icp->by_category.count(category))
      shared.push_back(category);
  }
  // Both methods track the same instances; ratio_interval checks that the tracks pair up.
  const auto a = stratified_hits(*ours, shared, &FrameMetrics::within_5deg_5cm);
  const auto b = stratified_hits(*icp, shared, &FrameMetrics::within_5deg_5cm);
  return IntervalCell{pooled_percent(a) / pooled_percent(b), ratio_interval(a, b, r.intervals)};
}

// The markdown section and the report.json object of the intervals.
std::pair<std::string, nlohmann::json> intervals_section(const EvalResults& r) {
  const BootstrapOptions& o = r.intervals;
  const std::string level = number(100 * o.level, 0);
  std::string s = fmt::format(
      "## Confidence intervals\n\n{} % percentile-bootstrap intervals: {} resamples of whole "
      "tracks, drawn with replacement within each category. A difference between methods inside "
      "these intervals is not resolved by this many tracks.\n\n",
      level, o.resamples);
  s += table_header(r.methods);
  nlohmann::json j = {{"level", o.level}, {"resamples", o.resamples}};
  struct Metric {
    const char* key;
    const char* label;
    FramePass pass;
  };
  const Metric metrics[] = {{"5deg5cm", "5°5cm", &FrameMetrics::within_5deg_5cm},
                            {"iou25", "IoU25", &FrameMetrics::iou25}};
  auto rows = [&](const std::string& title, const std::string& key,
                  const std::vector<std::string>& categories) {
    for (const auto& metric : metrics) {
      s += fmt::format("| {} | {} (%) |", title, metric.label);
      for (const auto& m : r.methods) {
        const IntervalCell c = interval_cell(stratified_hits(m, categories, metric.pass), o);
        const bool partial = key == "overall" && covers_fewer(m, r) && std::isfinite(c.value);
        s += fmt::format(" {}{} |", format_cell(c), partial ? "*" : "");
        if (std::isfinite(c.value))
          j["methods"][m.name][key][metric.key] = {c.value, c.interval.low, c.interval.high};
      }
      s += "\n";
    }
  };
  for (const auto& category : r.categories) rows(category, category, {category});
  rows("**overall**", "overall", r.categories);
  if (std::any_of(r.methods.begin(), r.methods.end(),
                  [&](const MethodResult& m) { return covers_fewer(m, r); }))
    s += kPartialNote;
  if (const auto ratio = ours_over_icp(r)) {
    s += fmt::format(
        "\nours / ICP, overall 5°5cm: {:.2f} ({} % interval {:.2f}–{:.2f}, the same tracks drawn "
        "for both).\n",
        ratio->value, level, ratio->interval.low, ratio->interval.high);
    j["ours_over_icp_5deg5cm"] = {ratio->value, ratio->interval.low, ratio->interval.high};
  }
  return {s + "\n", j};
}

// `timed`: with the seconds spent tracking (not for poses read from files).
nlohmann::json method_json(const MethodResult& m, bool timed) {
  nlohmann::json j = {
      {"name", m.name}, {"frames", m.frames}, {"overall", m.overall().summary().to_json()}};
  if (timed) {
    j["seconds"] = m.seconds;
    j["frames_per_second"] = m.frames_per_second();
  }
  for (const auto& [category, acc] : m.by_category)
    j["categories"][category] = acc.summary().to_json();
  for (const auto& t : m.tracks) {
    nlohmann::json track = t.summary.to_json();
    track.erase("stability_5deg5cm");  // the category's curve has it; per track it is noise
    track["scene"] = t.scene;
    track["instance_id"] = t.instance_id;
    track["category"] = t.category;
    track["held_frames"] = t.held;
    track["start_pixels"] = t.start_pixels;
    j["tracks"].push_back(std::move(track));
  }
  return j;
}

// One row per tracked instance, a cell per method: which tracks a category's score comes from,
// which ran away for good (held < frames), and how much of the object their first frame showed.
std::string tracks_section(const EvalResults& r) {
  std::map<std::pair<int, int>, std::vector<const TrackSummary*>> rows;  // (scene, instance id)
  for (size_t i = 0; i < r.methods.size(); ++i) {
    for (const auto& t : r.methods[i].tracks) {
      auto& cells = rows[{t.scene, t.instance_id}];
      cells.resize(r.methods.size(), nullptr);
      cells[i] = &t;
    }
  }
  if (rows.empty()) return "";
  std::string s =
      "## Tracks\n\nA cell is 5°5cm (%) / IoU25 (%) / frames held: up to the track's last frame "
      "with IoU > 25 %, so a track that ran away and never came back holds fewer frames than it "
      "has. Visible: the object's mask pixels in the track's first frame.\n\n" +
      table_header(r.methods, {"scene", "category", "visible (px)", "frames"});
  for (const auto& [key, cells] : rows) {
    const TrackSummary& any = **std::find_if(cells.begin(), cells.end(), [](auto* c) { return c; });
    s += fmt::format("| {} | {} | {} | {} |", key.first, any.category, any.start_pixels,
                     any.summary.frames);
    for (const TrackSummary* c : cells) {
      s += c ? fmt::format(" {} / {} / {} |", number(c->summary.percent_5deg_5cm),
                           number(c->summary.percent_iou25), c->held)
             : " - |";
    }
    s += "\n";
  }
  s += "\nTracks held to their last frame:";
  for (size_t i = 0; i < r.methods.size(); ++i) {
    const auto& tracks = r.methods[i].tracks;
    const auto whole = std::count_if(tracks.begin(), tracks.end(), [](const TrackSummary& t) {
      return t.held == t.summary.frames;
    });
    s += fmt::format("{} {} {} of {}", i > 0 ? "," : "", r.methods[i].name, whole, tracks.size());
  }
  return s + ".\n\n";
}

std::string stability_svg(const EvalResults& r) {
  std::vector<core::PlotSeries> series;
  for (const auto& m : r.methods) {
    core::PlotSeries p{m.name, {}, {}};
    const Summary s = m.overall().summary();
    for (size_t x = 0; x < s.stability.size(); ++x) {
      p.x.push_back(static_cast<double>(x));
      p.y.push_back(s.stability[x]);
    }
    series.push_back(std::move(p));
  }
  core::PlotOptions o;
  o.title = "stability: 5°5cm over frames [x, END]";
  o.x_label = "start frame x";
  o.y_label = "5°5cm (%)";
  o.y_min = 0;
  o.y_max = 100;
  return core::line_plot_svg(series, o);
}

std::string robustness_section(const EvalResults& r) {
  std::string s = "## Robustness\n\n";
  if (r.init_seeds.empty() && r.dropped_frames.empty())
    return s + "Not run (robustness.* off).\n\n";
  const MethodResult* ours = nullptr;
  for (const auto& m : r.methods) {
    if (m.name == "ours") ours = &m;
  }
  s += "| run | 5°5cm (%) | IoU25 (%) | R_err (°) | T_err (cm) |\n|---|---|---|---|---|\n";
  auto line = [&](const std::string& name, const Summary& x) {
    s += fmt::format("| {} | {} | {} | {} | {} |\n", name, number(x.percent_5deg_5cm),
                     number(x.percent_iou25), number(x.rotation_deg_iou25),
                     number(x.translation_cm_iou25));
  };
  std::vector<Summary> seeds;
  if (ours) seeds.push_back(ours->overall().summary());
  for (const auto& m : r.init_seeds) seeds.push_back(m.overall().summary());
  if (!seeds.empty()) {
    double a = 0, b = 0;
    for (const auto& x : seeds) a += x.percent_5deg_5cm, b += x.percent_iou25;
    for (size_t i = 0; i < seeds.size(); ++i)
      line(fmt::format("initial-noise seed {}", i), seeds[i]);
    s += fmt::format("| **mean over {} seeds** | {} | {} | | |\n", seeds.size(),
                     number(a / static_cast<double>(seeds.size())),
                     number(b / static_cast<double>(seeds.size())));
  }
  for (const auto& m : r.dropped_frames) {
    line(fmt::format("{:.0f} % of frames dropped", 100 * r.drop_fraction), m.overall().summary());
  }
  return s + "\n";
}

// The speed target's setting, unlike the table's tracks, which share the cores with each other.
std::string solo_speed_line(const EvalResults& r) {
  const MethodResult solo = r.solo();
  if (solo.frames == 0) return "";
  std::vector<std::string> categories;
  for (const MethodResult& m : r.solo_categories) {
    categories.push_back(fmt::format("{} {:.1f}", m.name, m.frames_per_second()));
  }
  return fmt::format(
      "\nOurs alone, one object at a time with nothing else tracking and the network's products "
      "split over {} thread(s) (`sixpack track`'s default is 2): {:.1f} frames/s over {} frames "
      "(the first frames of each category's first track in the first scene, each category's "
      "median of {} runs, the runs going round the categories); by category: {}.\n",
      r.solo_threads, solo.frames_per_second(), solo.frames, r.solo_repeats,
      fmt::join(categories, ", "));
}

// The speed of each method with the tracks sharing the cores, and of ours alone.
std::string speed_section(const EvalResults& r) {
  std::string md = "## Speed\n\n| method | frames/s (per object, end to end) |\n|---|---|\n";
  for (const auto& m : r.methods)
    md += fmt::format("| {} | {:.1f} |\n", m.name, m.frames_per_second());
  return md + solo_speed_line(r) + "\n";
}

std::string report_markdown(const EvalResults& r, const std::string& context,
                            const std::string& intervals) {
  std::string md = "# sixpack evaluation report\n\n" + context + "\n\n";
  md += fmt::format("{} held-out sequences; categories: {}.\n\n", r.sequences,
                    fmt::join(r.categories, ", "));
  if (!r.tracker.empty()) md += "Tracker of \"ours\": " + r.tracker + ".\n\n";
  md +=
      "## Table I: tracking accuracy\n\nR_err / T_err are means over frames with IoU > 25 % (the "
      "benchmark's rule); the 'all' rows average every frame with a pose. Lost frames count as "
      "failures in 5°5cm and IoU25.\n\n";
  md += main_table(r) + "\n" + intervals;
  md += "## Stability (Fig. 5)\n\n![stability](stability.svg)\n\n";
  if (!r.from_pose_files) md += robustness_section(r) + speed_section(r);
  md += tracks_section(r);
  if (!r.samples.empty()) {
    md += "## Sample frames (green: GT box, red: ours, yellow: keypoints)\n\n";
    for (const auto& sample : r.samples)
      md += fmt::format("![{}]({})\n", sample.category, sample.path);
    md += "\n";
  }
  if (!r.notes.empty()) {
    md += "## Notes\n\n";
    for (const auto& n : r.notes) md += "- " + n + "\n";
  }
  return md;
}

nlohmann::json speed_alone_json(const EvalResults& r) {
  const MethodResult solo = r.solo();
  nlohmann::json j = {{"threads", r.solo_threads},
                      {"repeats", r.solo_repeats},
                      {"frames", solo.frames},
                      {"seconds", solo.seconds},
                      {"frames_per_second", solo.frames_per_second()}};
  for (const MethodResult& m : r.solo_categories) {
    j["categories"][m.name] = {
        {"frames", m.frames}, {"seconds", m.seconds}, {"frames_per_second", m.frames_per_second()}};
  }
  return j;
}

nlohmann::json report_json(const EvalResults& r, const std::string& context,
                           nlohmann::json intervals) {
  nlohmann::json j = {{"context", context},         {"sequences", r.sequences},
                      {"categories", r.categories}, {"notes", r.notes},
                      {"tracker", r.tracker},       {"drop_fraction", r.drop_fraction}};
  const bool timed = !r.from_pose_files;
  for (const auto& m : r.methods) j["methods"].push_back(method_json(m, timed));
  for (const auto& m : r.init_seeds) j["robustness"]["init_seeds"].push_back(method_json(m, timed));
  for (const auto& m : r.dropped_frames)
    j["robustness"]["dropped_frames"].push_back(method_json(m, timed));
  if (!intervals.is_null()) j["intervals"] = std::move(intervals);
  if (r.solo().frames > 0) j["speed_alone"] = speed_alone_json(r);
  for (const auto& s : r.samples)
    j["samples"].push_back({{"category", s.category}, {"path", s.path}});
  return j;
}

}  // namespace

ReportText format_report(const EvalResults& r, const std::string& context) {
  std::string intervals_md;
  nlohmann::json intervals;
  if (r.intervals.resamples > 0) std::tie(intervals_md, intervals) = intervals_section(r);
  return {report_markdown(r, context, intervals_md),
          report_json(r, context, std::move(intervals)).dump(2) + "\n", stability_svg(r)};
}

void write_report(const EvalResults& r, const std::string& out_dir, const std::string& context) {
  const ReportText report = format_report(r, context);
  core::write_text_atomic(out_dir + "/stability.svg", report.stability_svg);
  core::write_text_atomic(out_dir + "/report.json", report.json);
  core::write_text_atomic(out_dir + "/report.md", report.markdown);
}

}  // namespace sixpack::eval
