// The monitor's timing core against injected faults with known answers.
#include <gtest/gtest.h>

#include "scara/monitor/timing_monitor.hpp"

namespace scara {
namespace {

constexpr std::int64_t kT = 1'000'000;  // 1 ms

TimingMonitor::Config realtime() {
  TimingMonitor::Config c;
  c.period_ns = kT;
  c.late_after_ns = 2 * kT;
  c.realtime = true;
  c.reference_lookahead = 32;
  return c;
}

TEST(TimingMonitor, LocatesEveryPlantMissFromTheCumulativeCount) {
  TimingMonitor m(realtime());
  // Periods 10..14 miss (a stalled controller); the states themselves arrive on time.
  std::uint64_t misses = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    const std::int64_t send = static_cast<std::int64_t>(k) * kT;
    m.on_state(k, send + 50'000, send, (k > 0 && !(k - 1 >= 10 && k - 1 < 15)) ? 200'000 : -1, misses, 3'000);
    if (k >= 10 && k < 15) ++misses;
  }
  m.finish(100, misses);
  EXPECT_EQ(m.timeline().count(MissSource::kPlant), 5u);
  EXPECT_EQ(m.timeline().longest_run(MissSource::kPlant), 5u);
  EXPECT_EQ(m.unlocated_plant_misses(), 0u);
  ASSERT_EQ(m.timeline().events().size(), 5u);
  EXPECT_EQ(m.timeline().events().front().period, 10);
  EXPECT_EQ(m.timeline().events().front().mono_ns, 10 * kT);  // the plant's send time of that period
  EXPECT_DOUBLE_EQ(m.timeline().events().back().t_s, 0.014);
  EXPECT_EQ(m.timeline().count(MissSource::kStateLate), 0u);
  EXPECT_EQ(m.timeline().count(MissSource::kStateGap), 0u);
  // 99 answered periods reported by the following state (period 99's latency has no state after it).
  EXPECT_EQ(m.latency().count(), 94u);
  EXPECT_EQ(m.latency().percentile_ns(0.5), 200'000);
  EXPECT_EQ(m.wake_late().max_ns(), 3'000);
}

TEST(TimingMonitor, AMissInTheLastPeriodIsLocatedFromTheFinalCount) {
  TimingMonitor m(realtime());
  for (std::uint64_t k = 0; k < 10; ++k) m.on_state(k, static_cast<std::int64_t>(k) * kT, 0, -1, 0, 0);
  m.finish(10, 1);
  ASSERT_EQ(m.timeline().count(MissSource::kPlant), 1u);
  EXPECT_EQ(m.timeline().events().back().period, 9);
}

TEST(TimingMonitor, AStalledPlantShowsAsOneLateStateArrival) {
  TimingMonitor m(realtime());
  std::int64_t now = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    now += (k == 100) ? 50 * kT : (k > 100 && k < 150 ? 10'000 : kT);  // 50 ms stall, then a catch-up burst
    m.on_state(k, now, now, 100'000, 0, 0);
  }
  EXPECT_EQ(m.timeline().count(MissSource::kStateLate), 1u);
  EXPECT_EQ(m.late_state_periods(), 49u);
  EXPECT_EQ(m.states().late(), 1u);
  EXPECT_EQ(m.states().interarrival().max_ns(), 50 * kT);
  const MissEvent& e = m.timeline().events().front();
  EXPECT_EQ(e.period, 100);
  EXPECT_EQ(e.detail_ns, 50 * kT);
}

TEST(TimingMonitor, SequenceGapsAreCountedAndPlaced) {
  TimingMonitor m(realtime());
  for (std::uint64_t k : {0, 1, 2, 5, 6, 6, 4, 7}) m.on_state(k, static_cast<std::int64_t>(k) * kT, 0, -1, 0, 0);
  EXPECT_EQ(m.states().missing(), 2u);
  EXPECT_EQ(m.states().out_of_order(), 2u);  // the duplicate 6 and the old 4
  EXPECT_EQ(m.timeline().count(MissSource::kStateGap), 2u);
  EXPECT_EQ(m.timeline().events()[0].period, 3);
  EXPECT_EQ(m.timeline().events()[1].period, 4);
  // Plant misses during the gap cannot be placed: counted as unlocated.
  m.on_state(10, 10 * kT, 0, -1, 3, 0);
  EXPECT_EQ(m.unlocated_plant_misses(), 3u);
  m.finish(12, 3);
  EXPECT_EQ(m.timeline().count(MissSource::kStateGap), 5u);  // 3, 4, then 8, 9, and 11 (never arrived)
}

TEST(TimingMonitor, ReferencesPublishedAheadAreNotLate) {
  TimingMonitor m(realtime());
  for (std::uint64_t k = 0; k < 32; ++k) m.on_reference(k, 0);
  // The loop starts a second later; references then arrive once per period.
  for (std::uint64_t k = 32; k < 100; ++k) m.on_reference(k, kT * 1000 + static_cast<std::int64_t>(k) * kT);
  EXPECT_EQ(m.timeline().count(MissSource::kReferenceLate), 0u);
  m.on_reference(100, kT * 1000 + 110 * kT);
  EXPECT_EQ(m.timeline().count(MissSource::kReferenceLate), 1u);
}

TEST(TimingMonitor, LockstepChecksNoInterarrival) {
  auto c = realtime();
  c.realtime = false;
  TimingMonitor m(c);
  m.on_state(0, 0, 0, -1, 0, 0);
  m.on_state(1, 100 * kT, 0, 5, 0, 0);
  EXPECT_EQ(m.timeline().total(), 0u);
  EXPECT_EQ(m.wake_late().count(), 0u);
}

TEST(TimingMonitor, ALateJoinerKnowsWhereItStartsAndWhatCameBefore) {
  TimingMonitor m(realtime());
  m.on_state(5000, 0, 0, 180'000, 7, 0);
  EXPECT_EQ(m.states().first_seq(), 5000u);
  EXPECT_EQ(m.plant_misses_before_join(), 7u);
  EXPECT_EQ(m.timeline().total(), 0u);
}

TEST(MissTimeline, StoresUpToItsCapacityAndCountsTheRest) {
  MissTimeline t(3);
  for (int k = 0; k < 5; ++k) t.add(MissEvent{0.0, k, MissSource::kPlant, 0, 0});
  EXPECT_EQ(t.events().size(), 3u);
  EXPECT_EQ(t.count(MissSource::kPlant), 5u);
  EXPECT_EQ(t.dropped(), 2u);
}

}  // namespace
}  // namespace scara
