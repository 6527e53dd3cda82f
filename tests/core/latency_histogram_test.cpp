#include <gtest/gtest.h>

#include "scara/common/latency_histogram.hpp"

namespace scara {
namespace {

TEST(LatencyHistogram, PercentilesOfAKnownInputAreWithinOneBin) {
  LatencyHistogram histogram(1000, 100);  // 1 µs bins up to 100 µs
  for (int us = 1; us <= 100; ++us) histogram.add(us * 1000 - 500);  // 0.5, 1.5, …, 99.5 µs
  EXPECT_EQ(histogram.count(), 100u);
  EXPECT_EQ(histogram.percentile_ns(0.50), 50000);
  EXPECT_EQ(histogram.percentile_ns(0.90), 90000);
  EXPECT_EQ(histogram.percentile_ns(0.99), 99000);
  EXPECT_EQ(histogram.percentile_ns(1.0), 99500);  // the maximum is exact
  EXPECT_EQ(histogram.max_ns(), 99500);
}

TEST(LatencyHistogram, OverflowKeepsTheExactMaximumAndTail) {
  LatencyHistogram histogram(1000, 10);
  for (int i = 0; i < 98; ++i) histogram.add(2000);
  histogram.add(50000);
  histogram.add(70000);
  EXPECT_EQ(histogram.percentile_ns(0.5), 3000);
  EXPECT_EQ(histogram.percentile_ns(0.999), 70000);
  EXPECT_EQ(histogram.max_ns(), 70000);
  EXPECT_EQ(histogram.bins().back(), 2u);
}

TEST(LatencyHistogram, EmptyAndNegativeInputs) {
  LatencyHistogram histogram;
  EXPECT_EQ(histogram.percentile_ns(0.5), 0);
  histogram.add(-5);
  EXPECT_EQ(histogram.count(), 1u);
  EXPECT_EQ(histogram.max_ns(), 0);
}

}  // namespace
}  // namespace scara
