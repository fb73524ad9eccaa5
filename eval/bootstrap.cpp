#include "eval/bootstrap.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <random>

#include "core/errors.h"

namespace sixpack::eval {
namespace {

struct Totals {
  double frames = 0, hits = 0;
  void add(const TrackHits& t) {
    frames += static_cast<double>(t.frames);
    hits += static_cast<double>(t.hits);
  }
  double percent() const {
    return frames > 0 ? 100.0 * hits / frames : std::numeric_limits<double>::quiet_NaN();
  }
};

// picks[c][k]: the index of the k-th track drawn from category c.
using Picks = std::vector<std::vector<size_t>>;

// Quantile p of sorted values, linearly interpolated between order statistics.
double quantile(const std::vector<double>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<size_t>(std::floor(at));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double w = at - static_cast<double>(below);
  if (w == 0) return sorted[below];  // also keeps +inf values from turning into NaN
  return (1 - w) * sorted[below] + w * sorted[above];
}

// The statistic over `options.resamples` stratified resamples of tracks; NaN values left out.
Interval bootstrap(const StratifiedTracks& shape, const std::function<double(const Picks&)>& stat,
                   const BootstrapOptions& options) {
  core::check(options.resamples > 0, "bootstrap: resamples must be positive, got {}",
              options.resamples);
  core::check(options.level > 0 && options.level < 1, "bootstrap: level must be in (0, 1), got {}",
              options.level);
  std::mt19937_64 rng(options.seed);
  Picks picks(shape.size());
  std::vector<double> values;
  values.reserve(static_cast<size_t>(options.resamples));
  for (int r = 0; r < options.resamples; ++r) {
    for (size_t c = 0; c < shape.size(); ++c) {
      const size_t n = shape[c].size();
      picks[c].resize(n);
      if (n == 0) continue;
      std::uniform_int_distribution<size_t> draw(0, n - 1);
      for (auto& k : picks[c]) k = draw(rng);
    }
    const double v = stat(picks);
    if (!std::isnan(v)) values.push_back(v);
  }
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  return {quantile(values, (1 - options.level) / 2), quantile(values, (1 + options.level) / 2)};
}

Totals picked_totals(const StratifiedTracks& tracks, const Picks& picks) {
  Totals t;
  for (size_t c = 0; c < tracks.size(); ++c) {
    for (const size_t k : picks[c]) t.add(tracks[c][k]);
  }
  return t;
}

// stat(pooled percent of a, of b) over paired resamples.
Interval paired_interval(const StratifiedTracks& a, const StratifiedTracks& b,
                         const std::function<double(double, double)>& stat,
                         const BootstrapOptions& options) {
  core::check(a.size() == b.size(), "bootstrap: {} against {} categories", a.size(), b.size());
  for (size_t c = 0; c < a.size(); ++c) {
    core::check(a[c].size() == b[c].size(), "bootstrap: category {}: {} against {} tracks", c,
                a[c].size(), b[c].size());
  }
  return bootstrap(
      a,
      [&](const Picks& picks) {
        return stat(picked_totals(a, picks).percent(), picked_totals(b, picks).percent());
      },
      options);
}

}  // namespace

double pooled_percent(const StratifiedTracks& tracks) {
  Totals t;
  for (const auto& stratum : tracks) {
    for (const auto& track : stratum) t.add(track);
  }
  return t.percent();
}

Interval percent_interval(const StratifiedTracks& tracks, const BootstrapOptions& options) {
  return bootstrap(
      tracks, [&](const Picks& picks) { return picked_totals(tracks, picks).percent(); }, options);
}

Interval ratio_interval(const StratifiedTracks& a, const StratifiedTracks& b,
                        const BootstrapOptions& options) {
  return paired_interval(
      a, b,
      [](double pa, double pb) {
        if (pa == 0 && pb == 0) return std::numeric_limits<double>::quiet_NaN();
        return pb == 0 ? std::numeric_limits<double>::infinity() : pa / pb;
      },
      options);
}

Interval difference_interval(const StratifiedTracks& a, const StratifiedTracks& b,
                             const BootstrapOptions& options) {
  return paired_interval(
      a, b, [](double pa, double pb) { return pb - pa; }, options);
}

}  // namespace sixpack::eval
