#pragma once
// Confidence intervals for the report's percentages by a percentile bootstrap over tracks. Whole
// tracks are resampled, not frames: a track's frames are not independent (one that runs away
// fails all its later frames). Tracks are drawn with replacement within their category
// (stratified), so every resample keeps each category's number of tracks, and the statistic is
// pooled over frames as Table I pools it.
#include <cmath>
#include <cstdint>
#include <vector>

namespace sixpack::eval {

struct Interval {
  double low = NAN;
  double high = NAN;
};

// One track under one metric: its frames and how many of them pass.
struct TrackHits {
  int64_t frames = 0;
  int64_t hits = 0;
};

// strata[c][t]: track t of category c.
using StratifiedTracks = std::vector<std::vector<TrackHits>>;

struct BootstrapOptions {
  int resamples = 2000;
  double level = 0.95;  // central interval: quantiles (1 - level) / 2 and (1 + level) / 2
  uint64_t seed = 1;
};

// 100 * sum(hits) / sum(frames) over the tracks.
double pooled_percent(const StratifiedTracks& tracks);

// Interval of pooled_percent.
Interval percent_interval(const StratifiedTracks& tracks, const BootstrapOptions& options);

// Paired intervals: a[c][t] and b[c][t] are the same track under two methods (or models) and are
// drawn together, so what the tracks share (a hard scene) does not widen the interval. a and b
// must have the same shape.

// Interval of pooled_percent(a) / pooled_percent(b). Resamples where both are 0 are left out;
// where only b is 0 the ratio is +inf.
Interval ratio_interval(const StratifiedTracks& a, const StratifiedTracks& b,
                        const BootstrapOptions& options);

// Interval of pooled_percent(b) - pooled_percent(a), percentage points.
Interval difference_interval(const StratifiedTracks& a, const StratifiedTracks& b,
                             const BootstrapOptions& options);

}  // namespace sixpack::eval
