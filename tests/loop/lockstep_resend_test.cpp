// loop::LockstepResend, transition by transition: when the lockstep plant re-sends the open state.
#include "scara/loop/lockstep_resend.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace scara::loop {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(LockstepResend, NothingIsDueBeforeAnyStateWasWritten) {
  LockstepResend resend;
  EXPECT_FALSE(resend.due(1'000'000 * kMs));
  EXPECT_EQ(resend.next_due_ns(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(resend.total(), 0U);
}

TEST(LockstepResend, TheFirstResendIsDueTheFirstIntervalAfterTheWrite) {
  LockstepResend resend;
  resend.written(0, 100 * kMs);
  EXPECT_EQ(resend.next_due_ns(), 110 * kMs);
  EXPECT_FALSE(resend.due(110 * kMs - 1));
  EXPECT_TRUE(resend.due(110 * kMs));
  EXPECT_EQ(resend.resends_of_period(), 1);
  EXPECT_EQ(resend.total(), 1U);
  EXPECT_FALSE(resend.due(110 * kMs));  // counted once: the next one is 20 ms later
}

TEST(LockstepResend, TheIntervalsDoubleAndStopAtTheBound) {
  LockstepResend resend;  // D = 10 ms, N = 8
  resend.written(5, 0);
  std::int64_t expected = 0, interval = 10 * kMs;
  for (int n = 1; n <= 8; ++n) {
    expected += interval;
    ASSERT_EQ(resend.next_due_ns(), expected) << "re-send " << n;
    EXPECT_FALSE(resend.due(expected - 1));
    EXPECT_TRUE(resend.due(expected));
    interval *= 2;
  }
  EXPECT_EQ(expected, 2550 * kMs);  // the 8th, well before the 5 s lockstep watchdog
  EXPECT_EQ(resend.next_due_ns(), std::numeric_limits<std::int64_t>::max());
  EXPECT_FALSE(resend.due(1'000'000 * kMs));
  EXPECT_EQ(resend.total(), 8U);
}

TEST(LockstepResend, ALateCallerGetsOneResendPerCallNotABurst) {
  LockstepResend resend;
  resend.written(3, 0);
  EXPECT_TRUE(resend.due(500 * kMs));  // woke 500 ms late: one write, the schedule moves on
  EXPECT_EQ(resend.next_due_ns(), 30 * kMs);
  EXPECT_TRUE(resend.due(500 * kMs));  // and it catches up one call at a time
  EXPECT_EQ(resend.total(), 2U);
}

TEST(LockstepResend, TheNextPeriodStartsItsOwnScheduleAndTheTotalKeepsCounting) {
  LockstepResend resend({5 * kMs, 2});
  resend.written(0, 0);
  EXPECT_TRUE(resend.due(5 * kMs));
  EXPECT_TRUE(resend.due(15 * kMs));
  EXPECT_FALSE(resend.due(1000 * kMs));  // N = 2 for period 0
  resend.written(1, 1000 * kMs);
  EXPECT_EQ(resend.period(), 1);
  EXPECT_EQ(resend.resends_of_period(), 0);
  EXPECT_FALSE(resend.due(1004 * kMs));
  EXPECT_TRUE(resend.due(1005 * kMs));
  EXPECT_EQ(resend.total(), 3U);
}

TEST(LockstepResend, ResentFromCountsTheResendsTheMonitorHasNotPassed) {
  LockstepResend resend({kMs, 8});
  for (std::int64_t k = 0; k < 10; ++k) {
    resend.written(k, 100 * k * kMs);
    if (k == 3 || k == 7) {  // period 3 re-sent twice, period 7 once
      EXPECT_TRUE(resend.due(100 * k * kMs + kMs));
      if (k == 3) EXPECT_TRUE(resend.due(100 * k * kMs + 3 * kMs));
    }
  }
  EXPECT_EQ(resend.total(), 3U);
  EXPECT_EQ(resend.resent_from(0), 3U) << "before the monitor's first row: all of them";
  EXPECT_EQ(resend.resent_from(3), 3U);
  EXPECT_EQ(resend.resent_from(4), 1U) << "the monitor has taken period 3 and its copies";
  EXPECT_EQ(resend.resent_from(8), 0U);
  EXPECT_EQ(resend.resent_from(10), 0U);
}

TEST(LockstepResend, AMonitorOlderThanTheRingIsChargedEveryResend) {
  LockstepResend resend({kMs, 8});
  resend.written(0, 0);
  EXPECT_TRUE(resend.due(kMs));
  for (std::int64_t k = 1; k < 3000; ++k) resend.written(k, k * kMs);
  EXPECT_EQ(resend.resent_from(1), 1U) << "period 0's re-send is older than the ring: counted, never forgotten";
  EXPECT_EQ(resend.resent_from(2500), 0U);
}

}  // namespace
}  // namespace scara::loop
