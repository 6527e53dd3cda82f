// RealtimeSchedule and the lockstep gate, fed with made-up times.
#include "scara/loop/release_schedule.hpp"

#include <gtest/gtest.h>

namespace scara::loop {
namespace {

constexpr std::int64_t kT = 1'000'000;  // 1 ms

TEST(ReleaseSchedule, ReleasesAreAbsoluteAndDoNotAccumulateJitter) {
  RealtimeSchedule schedule(kT, 50'000, 2, 10 * kT);
  EXPECT_EQ(schedule.release_ns(0), 10 * kT);
  EXPECT_EQ(schedule.release_ns(7), 17 * kT);
  EXPECT_EQ(schedule.wake_ns(7), 17 * kT - 50'000);
  const auto wake = schedule.woke(3, 13 * kT + 400'000);  // 0.4 ms late: jitter, no slip
  EXPECT_EQ(wake.late_ns, 400'000);
  EXPECT_EQ(wake.skipped_periods, 0);
  EXPECT_EQ(schedule.release_ns(4), 14 * kT) << "a late wake does not move later releases";
  EXPECT_EQ(schedule.deadline_ns(4, 0.9), 14 * kT + 900'000);
}

TEST(ReleaseSchedule, WakingEarlyIsNotLate) {
  RealtimeSchedule schedule(kT, 100'000, 2, 0);
  const auto wake = schedule.woke(5, 5 * kT - 30'000);
  EXPECT_EQ(wake.late_ns, -30'000);
  EXPECT_EQ(wake.skipped_periods, 0);
  EXPECT_EQ(schedule.slips(), 0u);
}

TEST(ReleaseSchedule, LateByExactlySPeriodsIsNotASlip) {
  RealtimeSchedule schedule(kT, 0, 2, 0);
  EXPECT_EQ(schedule.woke(1, 1 * kT + 2 * kT).skipped_periods, 0);
  EXPECT_EQ(schedule.slips(), 0u);
}

TEST(ReleaseSchedule, SlipReanchorsByWholePeriodsAndCountsEachSkippedPeriod) {
  RealtimeSchedule schedule(kT, 0, 2, 0);
  const auto wake = schedule.woke(100, 100 * kT + 199 * kT + 300'000);  // a 199.3 ms stall
  EXPECT_EQ(wake.late_ns, 199 * kT + 300'000);
  EXPECT_EQ(wake.skipped_periods, 199);
  EXPECT_EQ(wake.release_ns, 299 * kT) << "period 100 is now released where the plant woke, minus the fraction";
  EXPECT_EQ(schedule.release_ns(101), 300 * kT);
  EXPECT_EQ(schedule.slips(), 1u);
  EXPECT_EQ(schedule.slipped_periods(), 199u);
  schedule.woke(101, 300 * kT + 5 * kT);  // a second slip adds up
  EXPECT_EQ(schedule.slips(), 2u);
  EXPECT_EQ(schedule.slipped_periods(), 204u);
}

TEST(ReleaseSchedule, ZeroSlipThresholdNeverReanchors) {
  RealtimeSchedule schedule(kT, 0, 0, 0);
  EXPECT_EQ(schedule.woke(0, 500 * kT).skipped_periods, 0);
  EXPECT_EQ(schedule.release_ns(1), kT);
}

TEST(ReleaseSchedule, BadParametersAreRefused) {
  EXPECT_THROW(RealtimeSchedule(0, 0, 2, 0), std::invalid_argument);
  EXPECT_THROW(RealtimeSchedule(kT, kT, 2, 0), std::invalid_argument);
  EXPECT_THROW(RealtimeSchedule(kT, -1, 2, 0), std::invalid_argument);
  EXPECT_THROW(RealtimeSchedule(kT, 0, -1, 0), std::invalid_argument);
}

TEST(LockstepGate, OpensWithinTheWindowOfTheMonitorsRows) {
  EXPECT_TRUE(lockstep_may_open(0, 0, 128));
  EXPECT_TRUE(lockstep_may_open(128, 0, 128));
  EXPECT_FALSE(lockstep_may_open(129, 0, 128));
  EXPECT_TRUE(lockstep_may_open(129, 1, 128));
  EXPECT_FALSE(lockstep_may_open(1000, 871, 128));
  EXPECT_TRUE(lockstep_may_open(1000, 872, 128));
  EXPECT_TRUE(lockstep_may_open(1000000, 0, 0)) << "window 0: no monitor to wait for";
  // Re-sent states take history slots too: 5 re-sends ahead of the monitor shrink the window by 5.
  EXPECT_TRUE(lockstep_may_open(1000, 872, 128, 0));
  EXPECT_FALSE(lockstep_may_open(1000, 872, 128, 5));
  EXPECT_TRUE(lockstep_may_open(1000, 877, 128, 5));
  EXPECT_FALSE(lockstep_may_open(124, 0, 128, 5)) << "before the monitor's first row as well";
  EXPECT_TRUE(lockstep_may_open(123, 0, 128, 5));
}

}  // namespace
}  // namespace scara::loop
