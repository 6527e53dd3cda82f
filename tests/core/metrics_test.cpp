#include <gtest/gtest.h>

#include "scara/monitor/tracking_metrics.hpp"

namespace scara {
namespace {

TEST(TrackingMetrics, ComputesMapeIaeAndItsTimeAverageForAKnownSignal) {
  TrackingMetrics metrics;
  // e_k = (k, −2k, 0.5, 0) for k = 0..3 at T = 0.5 s.
  for (int k = 0; k < 4; ++k) metrics.add(JointVector(k, -2.0 * k, 0.5, 0.0), 0.5);
  EXPECT_EQ(metrics.samples(), 4);
  EXPECT_DOUBLE_EQ(metrics.duration_s(), 2.0);
  EXPECT_DOUBLE_EQ(metrics.mape()(0), 3.0);
  EXPECT_DOUBLE_EQ(metrics.mape()(1), 6.0);
  EXPECT_DOUBLE_EQ(metrics.iae()(0), (0 + 1 + 2 + 3) * 0.5);
  EXPECT_DOUBLE_EQ(metrics.iae()(1), (0 + 2 + 4 + 6) * 0.5);
  EXPECT_DOUBLE_EQ(metrics.iae_mean()(2), 0.5);
  EXPECT_DOUBLE_EQ(metrics.iae_mean()(3), 0.0);
}

TEST(TrackingMetrics, ResetForgetsEverything) {
  TrackingMetrics metrics;
  metrics.add(JointVector::Constant(1.0), 0.001);
  metrics.reset();
  EXPECT_EQ(metrics.samples(), 0);
  EXPECT_EQ(metrics.mape(), JointVector::Zero());
  EXPECT_EQ(metrics.iae_mean(), JointVector::Zero());
}

}  // namespace
}  // namespace scara
