// loop::ComputeTimes: the plant's per-controller update() times, rule by rule.
#include <gtest/gtest.h>

#include "scara/loop/compute_times.hpp"

namespace scara::loop {
namespace {

TEST(ComputeTimes, EachControllerGetsItsOwnPercentilesInSlotOrder) {
  ComputeTimes times({3, 1});
  for (int i = 1; i <= 100; ++i) times.add(1, i * 1000 - 50);  // inside the 0.1 µs bins ending at i µs
  times.add(3, 5000);
  const std::vector<ComputeSummary> s = times.summaries();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].controller_id, 3);  // slot order, not id order
  EXPECT_EQ(s[0].time.samples, 1u);
  EXPECT_EQ(s[0].time.max_ns, 5000);
  EXPECT_EQ(s[1].controller_id, 1);
  EXPECT_EQ(s[1].time.samples, 100u);
  EXPECT_EQ(s[1].time.p50_ns, 50'000);
  EXPECT_EQ(s[1].time.p99_ns, 99'000);
  EXPECT_EQ(s[1].time.max_ns, 99'950);  // exact
}

TEST(ComputeTimes, AnUnmeasuredTimeOrAnUnknownIdIsIgnored) {
  ComputeTimes times({1, 2});
  times.add(1, -1);      // the IDL's "not measured"
  times.add(7, 10'000);  // not an accepted id
  EXPECT_TRUE(times.summaries().empty());
  times.add(2, 0);  // measured as 0: a sample
  ASSERT_EQ(times.summaries().size(), 1u);
  EXPECT_EQ(times.summaries()[0].controller_id, 2);
}

TEST(ComputeTimes, ATimeBeyondTheBinsKeepsItsExactMaximum) {
  ComputeTimes times({1});
  times.add(1, 50'000'000);  // 50 ms: the overflow bin
  const ComputeSummary s = times.summaries().at(0);
  EXPECT_EQ(s.time.max_ns, 50'000'000);
  EXPECT_EQ(s.time.p50_ns, 50'000'000);
}

}  // namespace
}  // namespace scara::loop
