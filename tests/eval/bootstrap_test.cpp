// The track bootstrap on cases whose resampling distribution is known by hand: identical tracks
// give a zero-width interval, two opposite tracks give {0, 50, 100} with probabilities
// {1/4, 1/2, 1/4}, drawing within categories keeps one track of each, and paired ratios of
// proportional tracks are exact.
#include "eval/bootstrap.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace sixpack::eval {
namespace {

TEST(Bootstrap, PooledPercentWeighsTracksByFrames) {
  EXPECT_DOUBLE_EQ(pooled_percent({{{10, 10}, {30, 0}}}), 25.0);
  EXPECT_DOUBLE_EQ(pooled_percent({{{10, 10}}, {{30, 0}}}), 25.0);
  EXPECT_TRUE(std::isnan(pooled_percent({{}})));
}

TEST(Bootstrap, IdenticalTracksGiveAZeroWidthInterval) {
  const Interval i = percent_interval({{{10, 4}, {10, 4}, {10, 4}}}, {});
  EXPECT_DOUBLE_EQ(i.low, 40.0);
  EXPECT_DOUBLE_EQ(i.high, 40.0);
}

TEST(Bootstrap, TwoOppositeTracksSpanTheirResamplingDistribution) {
  // Resamples of {0 %, 100 %}: 0 (1/4), 50 (1/2), 100 (1/4).
  const StratifiedTracks tracks = {{{20, 0}, {20, 20}}};
  const Interval wide = percent_interval(tracks, {2000, 0.95, 3});
  EXPECT_DOUBLE_EQ(wide.low, 0.0);
  EXPECT_DOUBLE_EQ(wide.high, 100.0);
  // The central 40 %, quantiles 0.3 and 0.7, lies inside the middle half.
  const Interval narrow = percent_interval(tracks, {2000, 0.4, 3});
  EXPECT_DOUBLE_EQ(narrow.low, 50.0);
  EXPECT_DOUBLE_EQ(narrow.high, 50.0);
}

TEST(Bootstrap, TracksAreDrawnWithinTheirCategory) {
  // One track per category: every resample holds both, so the pooled value never moves.
  const Interval i = percent_interval({{{20, 0}}, {{20, 20}}}, {});
  EXPECT_DOUBLE_EQ(i.low, 50.0);
  EXPECT_DOUBLE_EQ(i.high, 50.0);
}

TEST(Bootstrap, SameSeedSameIntervalAndItHoldsTheEstimate) {
  const StratifiedTracks tracks = {{{30, 3}, {25, 20}, {40, 12}, {10, 9}}, {{50, 5}, {50, 45}}};
  const BootstrapOptions o{500, 0.9, 42};
  const Interval a = percent_interval(tracks, o);
  const Interval b = percent_interval(tracks, o);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LT(a.low, pooled_percent(tracks));
  EXPECT_GT(a.high, pooled_percent(tracks));
}

TEST(Bootstrap, PairedRatioOfProportionalTracksIsExact) {
  // a passes twice b's frames on every track, so every paired resample has ratio 2, although
  // the tracks differ widely (an unpaired bootstrap would spread).
  const StratifiedTracks b = {{{20, 1}, {20, 9}, {20, 5}}};
  const StratifiedTracks a = {{{20, 2}, {20, 18}, {20, 10}}};
  const Interval i = ratio_interval(a, b, {});
  EXPECT_DOUBLE_EQ(i.low, 2.0);
  EXPECT_DOUBLE_EQ(i.high, 2.0);
}

TEST(Bootstrap, RatioOverAZeroBaselineIsInfinite) {
  const Interval i = ratio_interval({{{10, 5}}}, {{{10, 0}}}, {});
  EXPECT_TRUE(std::isinf(i.low) && i.low > 0);
  const Interval none = ratio_interval({{{10, 0}}}, {{{10, 0}}}, {});
  EXPECT_TRUE(std::isnan(none.low) && std::isnan(none.high));
}

TEST(Bootstrap, RejectsBadOptionsAndUnpairedTracks) {
  const StratifiedTracks one = {{{10, 5}}};
  EXPECT_THROW(percent_interval(one, {0, 0.95, 1}), core::Error);
  EXPECT_THROW(percent_interval(one, {100, 1.0, 1}), core::Error);
  EXPECT_THROW(ratio_interval(one, {{{10, 5}, {10, 5}}}, {}), core::Error);
  EXPECT_THROW(ratio_interval(one, {}, {}), core::Error);
}

}  // namespace
}  // namespace sixpack::eval
