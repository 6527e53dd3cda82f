// loop::classify_miss and MissCauseCounts (loop/miss_cause.hpp), transition by transition.
#include <gtest/gtest.h>

#include "scara/loop/miss_cause.hpp"
#include "scara/loop/release_schedule.hpp"

namespace {

using scara::loop::classify_miss;
using scara::loop::MissCause;
using scara::loop::MissCauseCounts;
using scara::loop::RealtimeSchedule;

constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr std::int64_t kSlackNs = 900'000;  // f = 0.9

TEST(MissCause, APlantThatWokeOnTimeMakesTheMissTheLoops) {
  EXPECT_EQ(classify_miss(0, kSlackNs), MissCause::kLoop);
  EXPECT_EQ(classify_miss(-2'000, kSlackNs), MissCause::kLoop);  // woke early (spun to the release)
  EXPECT_EQ(classify_miss(kSlackNs - 1, kSlackNs), MissCause::kLoop);
}

TEST(MissCause, APlantThatWokeAtLeastTheSlackLateMakesTheMissTheHosts) {
  EXPECT_EQ(classify_miss(kSlackNs, kSlackNs), MissCause::kHost);  // the boundary: no time was left
  EXPECT_EQ(classify_miss(kSlackNs + 1, kSlackNs), MissCause::kHost);
  EXPECT_EQ(classify_miss(300 * kPeriodNs, kSlackNs), MissCause::kHost);  // a SIGSTOP of 300 ms
}

TEST(MissCause, CountsAddUpToTheMisses) {
  MissCauseCounts counts;
  EXPECT_EQ(counts.total(), 0u);
  counts.add(MissCause::kLoop);
  counts.add(MissCause::kHost);
  counts.add(MissCause::kLoop);
  EXPECT_EQ(counts.host, 1u);
  EXPECT_EQ(counts.loop, 2u);
  EXPECT_EQ(counts.total(), 3u);
}

TEST(MissCause, TheScheduleLatenessBeforeReanchoringIsWhatClassifies) {
  // The plant is woken 5 periods late: the schedule re-anchors, but the lateness it reports is the
  // one before re-anchoring, so a miss in that period is the host's.
  RealtimeSchedule schedule(kPeriodNs, 0, 2, 0);
  const auto wake = schedule.woke(10, schedule.release_ns(10) + 5 * kPeriodNs + 100);
  EXPECT_GT(wake.skipped_periods, 0);
  EXPECT_EQ(classify_miss(wake.late_ns, schedule.deadline_ns(10, 0.9) - schedule.release_ns(10)), MissCause::kHost);
  // On time for the next one: a miss there is the loop's.
  const auto next = schedule.woke(11, schedule.release_ns(11) + 20'000);
  EXPECT_EQ(classify_miss(next.late_ns, schedule.deadline_ns(11, 0.9) - schedule.release_ns(11)), MissCause::kLoop);
}

}  // namespace
