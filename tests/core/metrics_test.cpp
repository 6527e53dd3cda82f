#include <gtest/gtest.h>

#include <cmath>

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

TEST(ControlEffort, RmsAndTotalVariationPerSecondOfAKnownTorqueSequence) {
  ControlEffort effort;
  EXPECT_EQ(effort.rms(), JointVector::Zero());
  EXPECT_EQ(effort.total_variation_per_s(), JointVector::Zero());
  // τ_k = (3, 4·(−1)^k, k, 0) for k = 0..3 at T = 0.5 s: N = 4, run length 2 s.
  for (int k = 0; k < 4; ++k) effort.add(JointVector(3.0, k % 2 == 0 ? 4.0 : -4.0, k, 0.0), 0.5);
  EXPECT_EQ(effort.samples(), 4);
  EXPECT_DOUBLE_EQ(effort.rms()(0), 3.0);
  EXPECT_DOUBLE_EQ(effort.rms()(1), 4.0);
  EXPECT_DOUBLE_EQ(effort.rms()(2), std::sqrt((0.0 + 1 + 4 + 9) / 4));
  EXPECT_DOUBLE_EQ(effort.rms()(3), 0.0);
  // Σ_{k≥1} |Δτ|: 0, 3·8, 3·1, 0, over 2 s. The first sample has no predecessor: no step from 0.
  EXPECT_DOUBLE_EQ(effort.total_variation_per_s()(0), 0.0);
  EXPECT_DOUBLE_EQ(effort.total_variation_per_s()(1), 24.0 / 2.0);
  EXPECT_DOUBLE_EQ(effort.total_variation_per_s()(2), 3.0 / 2.0);
  EXPECT_DOUBLE_EQ(effort.total_variation_per_s()(3), 0.0);
}

}  // namespace
}  // namespace scara
