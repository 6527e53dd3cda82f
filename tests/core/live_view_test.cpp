// The live view's decimation core (scara/monitor/live_view.hpp), transition by transition, and
// against a direct computation over the whole stream.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "scara/monitor/live_view.hpp"

namespace scara {
namespace {

LiveView::Config config(std::uint32_t n = 10, std::uint32_t slack = 4) {
  LiveView::Config c;
  c.periods_per_bucket = n;
  c.reorder_slack = slack;
  c.latency_window = 8;
  c.slack_ns = 900'000;
  c.realtime = true;
  return c;
}

JointVector v(double a) { return JointVector::Constant(a); }

void full_period(LiveView& view, std::uint64_t k, double q, double qd, double tau, std::int64_t latency = 100'000,
                 std::uint64_t misses = 0, std::int64_t late = 0, std::int32_t active = 1) {
  view.on_state(k, v(q), latency, misses, late);
  view.on_reference(k, v(qd));
  view.on_decision(k, v(tau), active);
}

TEST(LiveView, ABucketStaysOpenUntilASamplePastItsEndAndTheSlackArrives) {
  LiveView view(config(10, 4));
  for (std::uint64_t k = 0; k < 14; ++k) full_period(view, k, 0.0, 0.0, 0.0);
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  EXPECT_TRUE(out.empty()) << "period 13 < 10 + 4: bucket 0 may still get a reordered sample";
  full_period(view, 14, 0.0, 0.0, 0.0);
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first_period, 0u);
  EXPECT_EQ(out[0].periods, 10u);
  EXPECT_EQ(out[0].q.count, 10u);
  view.take_buckets(out);
  EXPECT_TRUE(out.empty()) << "taken once";
}

TEST(LiveView, EveryExtremeOfABucketSurvivesAOnePeriodSpikeIncluded) {
  LiveView view(config(10, 0));
  for (std::uint64_t k = 0; k < 10; ++k) full_period(view, k, 0.1 * static_cast<double>(k), 0.05 * static_cast<double>(k), k == 7 ? -1287.0 : 3.0);
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].torque.min(3), -1287.0);
  EXPECT_DOUBLE_EQ(out[0].torque.max(3), 3.0);
  EXPECT_DOUBLE_EQ(out[0].q.max(0), 0.9);
  EXPECT_DOUBLE_EQ(out[0].error.max(2), 0.9 - 0.45);
  EXPECT_DOUBLE_EQ(out[0].error.min(2), 0.0);
}

TEST(LiveView, AFeedThatJoinsLateStartsAtTheBucketItJoinedInAndCountsWhatIsMissing) {
  LiveView view(config(10, 0));
  for (std::uint64_t k = 1234; k < 1240; ++k) full_period(view, k, 1.0, 1.0, 1.0);
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first_period, 1230u);
  EXPECT_EQ(out[0].missing_states, 4u);
  EXPECT_EQ(out[0].missing_references, 4u);
  EXPECT_EQ(out[0].missing_decisions, 4u);
}

TEST(LiveView, ASampleForAClosedBucketIsCountedLateAndChangesNothing) {
  LiveView view(config(10, 0));
  for (std::uint64_t k = 0; k < 12; ++k) full_period(view, k, 0.0, 0.0, 0.0);
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  view.on_decision(3, v(99.0), 1);
  EXPECT_EQ(view.late_samples(), 1u);
  view.take_buckets(out);
  EXPECT_TRUE(out.empty());
}

TEST(LiveView, AtTheEndReferencesAheadOfTheLastStateMakeNoBucket) {
  LiveView view(config(10, 40));
  for (std::uint64_t k = 0; k < 20; ++k) full_period(view, k, 0, 0, 0);
  for (std::uint64_t k = 20; k < 52; ++k) view.on_reference(k, v(0.0));  // trajgen's lookahead
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.back().first_period, 10u);
}

TEST(LiveView, ANonFiniteSampleNeverReachesTheRanges) {
  LiveView view(config(10, 0));
  for (std::uint64_t k = 0; k < 10; ++k) {
    full_period(view, k, 0.0, 0.0, k == 4 ? std::numeric_limits<double>::quiet_NaN() : 2.0);
  }
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].torque.count, 9u);
  EXPECT_DOUBLE_EQ(out[0].torque.max(0), 2.0);
}

TEST(LiveView, ABucketWithoutAChannelHasNoRangeForIt) {
  LiveView view(config(10, 0));
  for (std::uint64_t k = 0; k < 10; ++k) view.on_state(k, v(1.0), -1, 0, 0);
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].torque.count, 0u);
  EXPECT_EQ(out[0].error.count, 0u);
  EXPECT_EQ(out[0].latency_p50_ns, -1) << "no latency received yet";
}

TEST(LiveView, RollingLatencyPercentilesAreOverTheLastWindow) {
  LiveView view(config(10, 0));  // window 8
  for (std::uint64_t k = 0; k < 10; ++k) full_period(view, k, 0, 0, 0, k < 2 ? 9'000'000 : 100'000 + 1000 * k);
  view.finish();
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_EQ(out.size(), 1u);
  // k = 0 carries no latency (nothing before it); k = 1's 9 ms fell out of the window of 8 (k = 2 … 9).
  EXPECT_EQ(out[0].latency_p99_ns, 109'000);
  EXPECT_EQ(out[0].latency_p50_ns, 105'000);  // nearest rank: the 4th of 8
}

TEST(LiveView, AGrowthOfTheCumulativeMissCountLocatesTheMissesWithCauseAndSource) {
  LiveView view(config(10, 0));
  full_period(view, 0, 0, 0, 0, -1, 0, 0, 1);
  full_period(view, 1, 0, 0, 0, 100'000, 0, 950'000, 2);  // woke 0.95 ms late (> slack 0.9 ms); then 2 active
  full_period(view, 2, 0, 0, 0, -1, 1, 0, 2);              // period 1 missed: the host's; active 1 going in
  full_period(view, 3, 0, 0, 0, -1, 2, 0, 2);              // period 2 missed: the loop's; active 2 going in
  std::vector<LiveMiss> misses;
  view.take_misses(misses);
  ASSERT_EQ(misses.size(), 2u);
  EXPECT_EQ(misses[0].period, 1u);
  EXPECT_EQ(misses[0].cause, loop::MissCause::kHost);
  EXPECT_EQ(misses[0].source_id, 1);
  EXPECT_EQ(misses[1].period, 2u);
  EXPECT_EQ(misses[1].cause, loop::MissCause::kLoop);
  EXPECT_EQ(misses[1].source_id, 2);
  EXPECT_EQ(view.miss_counts().host, 1u);
  EXPECT_EQ(view.miss_counts().loop, 1u);
}

TEST(LiveView, MissesAcrossALostStateAreLocatedJustBeforeTheNextOne) {
  LiveView view(config(10, 0));
  full_period(view, 0, 0, 0, 0, -1, 0);
  full_period(view, 1, 0, 0, 0, -1, 0);
  // States 2 and 3 lost; state 4 says 2 misses before it: periods 2 and 3.
  full_period(view, 4, 0, 0, 0, -1, 2);
  std::vector<LiveMiss> misses;
  view.take_misses(misses);
  ASSERT_EQ(misses.size(), 2u);
  EXPECT_EQ(misses[0].period, 2u);
  EXPECT_EQ(misses[1].period, 3u);
}

TEST(LiveView, InLockstepEveryMissIsTheLoops) {
  LiveView::Config c = config(10, 0);
  c.realtime = false;
  LiveView view(c);
  full_period(view, 0, 0, 0, 0, -1, 0, 5'000'000);
  full_period(view, 1, 0, 0, 0, -1, 1, 0);
  std::vector<LiveMiss> misses;
  view.take_misses(misses);
  ASSERT_EQ(misses.size(), 1u);
  EXPECT_EQ(misses[0].cause, loop::MissCause::kLoop);
}

TEST(LiveView, AJumpFarAheadClosesTheBucketsInBetweenAndLosesNoRing) {
  LiveView view(config(10, 4));
  full_period(view, 0, 5, 5, 5);
  full_period(view, 500, 1, 1, 1);
  std::vector<LiveBucket> out;
  view.take_buckets(out);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().first_period, 0u);
  EXPECT_EQ(out.front().q.count, 1u);
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_EQ(out[i].first_period, out[i - 1].first_period + 10);
    EXPECT_EQ(out[i].q.count, 0u);
  }
  view.finish();
  view.take_buckets(out);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back().first_period, 500u);
  EXPECT_EQ(out.back().q.count, 1u);
}

// One algorithm against another: a shuffled-within-slack random stream decimated by the core
// equals min/max computed directly over the whole stream, bucket by bucket.
TEST(LiveView, BucketsEqualADirectMinMaxOverAReorderedRandomStream) {
  constexpr std::uint32_t n = 20, slack = 16;
  constexpr std::uint64_t periods = 5000;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 10.0);
  std::vector<JointVector> q(periods), qd(periods), tau(periods);
  for (std::uint64_t k = 0; k < periods; ++k) {
    q[k] = JointVector::NullaryExpr([&] { return noise(rng); });
    qd[k] = JointVector::NullaryExpr([&] { return noise(rng); });
    tau[k] = JointVector::NullaryExpr([&] { return noise(rng); });
  }
  std::vector<std::uint64_t> order(periods);
  for (std::uint64_t k = 0; k < periods; ++k) order[k] = k;
  for (std::uint64_t k = 0; k + 8 < periods; k += 8) std::shuffle(order.begin() + k, order.begin() + k + 8, rng);
  LiveView::Config c = config(n, slack);
  LiveView view(c);
  std::vector<LiveBucket> all, out;
  for (const auto k : order) {
    view.on_decision(k, tau[k], 1);
    view.on_reference(k, qd[k]);
    view.on_state(k, q[k], 1000, 0, 0);
    view.take_buckets(out);
    all.insert(all.end(), out.begin(), out.end());
  }
  view.finish();
  view.take_buckets(out);
  all.insert(all.end(), out.begin(), out.end());
  ASSERT_EQ(all.size(), periods / n);
  EXPECT_EQ(view.late_samples(), 0u);
  for (std::size_t b = 0; b < all.size(); ++b) {
    JointVector qmin = v(1e300), qmax = v(-1e300), emin = v(1e300), emax = v(-1e300), tmin = v(1e300), tmax = v(-1e300);
    for (std::uint64_t k = b * n; k < (b + 1) * n; ++k) {
      qmin = qmin.cwiseMin(q[k]);
      qmax = qmax.cwiseMax(q[k]);
      emin = emin.cwiseMin(q[k] - qd[k]);
      emax = emax.cwiseMax(q[k] - qd[k]);
      tmin = tmin.cwiseMin(tau[k]);
      tmax = tmax.cwiseMax(tau[k]);
    }
    EXPECT_EQ(all[b].first_period, b * n);
    EXPECT_EQ(all[b].q.min, qmin);
    EXPECT_EQ(all[b].q.max, qmax);
    EXPECT_EQ(all[b].error.min, emin);
    EXPECT_EQ(all[b].error.max, emax);
    EXPECT_EQ(all[b].torque.min, tmin);
    EXPECT_EQ(all[b].torque.max, tmax);
    EXPECT_EQ(all[b].missing_states + all[b].missing_references + all[b].missing_decisions, 0u);
  }
}

TEST(LiveView, FeedingSamplesAllocatesNothing) {
  LiveView view(config(20, 64));
  std::vector<LiveBucket> out;
  std::vector<LiveMiss> misses;
  for (std::uint64_t k = 0; k < 200; ++k) full_period(view, k, 0, 0, 0);
  view.take_buckets(out);  // both vectors now hold their capacity
  view.take_buckets(out);
  view.take_misses(misses);
  view.take_misses(misses);
  const long before = test::allocation_count();
  for (std::uint64_t k = 200; k < 2000; ++k) full_period(view, k, 0.1, 0.2, 0.3, 1000, k / 100, 0);
  EXPECT_EQ(test::allocation_count(), before);
}

}  // namespace
}  // namespace scara
