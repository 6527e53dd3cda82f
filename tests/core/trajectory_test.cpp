#include <cmath>

#include <gtest/gtest.h>

#include "scara/trajgen/trajectory.hpp"

namespace scara {
namespace {

TEST(MixedSine, MatchesThePapersFormulaOnEveryJoint) {
  const MixedSineParameters paper;
  for (double t : {0.0, 0.3, 1.7, 4.2, 9.99}) {
    const JointReference r = mixed_sine_reference(paper, t);
    const double expected = 0.2 * std::sin(5 * t) + 0.2 * std::sin(3 * t) + 0.2 * std::sin(t);
    for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(r.position(j), expected, 1e-15);
  }
}

TEST(MixedSine, DerivativesAgreeWithFiniteDifferences) {
  const MixedSineParameters paper;
  const double h = 1e-6;
  for (double t : {0.1, 1.3, 2.9, 7.5}) {
    const JointReference r = mixed_sine_reference(paper, t);
    const JointReference before = mixed_sine_reference(paper, t - h);
    const JointReference after = mixed_sine_reference(paper, t + h);
    EXPECT_NEAR(r.velocity(0), (after.position(0) - before.position(0)) / (2 * h), 1e-7);
    EXPECT_NEAR(r.acceleration(0), (after.velocity(0) - before.velocity(0)) / (2 * h), 1e-6);
  }
}

TEST(Triangle, HasThePeaksAndZeroCrossingsOfTheReading) {
  const TriangleParameters paper;  // k = 0.4 (joints 1, 2, 4), 0.16 (joint 3), P = 5 s
  const struct { double t, unit; } points[] = {{0.0, 0.0}, {1.25, 1.25}, {2.5, 0.0}, {3.75, -1.25},
                                               {5.0, 0.0}, {6.25, 1.25}, {0.5, 0.5}, {3.0, -0.5}};
  for (const auto& p : points) {
    const JointReference r = triangle_reference(paper, p.t);
    EXPECT_NEAR(r.position(0), 0.4 * p.unit, 1e-12) << "t = " << p.t;
    EXPECT_NEAR(r.position(2), 0.16 * p.unit, 1e-12) << "t = " << p.t;
  }
}

TEST(Triangle, SlopeIsPlusOrMinusKAndAccelerationZeroBetweenCorners) {
  const TriangleParameters paper;
  const JointReference rising = triangle_reference(paper, 0.6);
  const JointReference falling = triangle_reference(paper, 2.0);
  EXPECT_DOUBLE_EQ(rising.velocity(0), 0.4);
  EXPECT_DOUBLE_EQ(rising.velocity(2), 0.16);
  EXPECT_DOUBLE_EQ(falling.velocity(3), -0.4);
  EXPECT_EQ(rising.acceleration, JointVector::Zero());
  const double h = 1e-6;
  EXPECT_NEAR(falling.velocity(1),
              (triangle_reference(paper, 2.0 + h).position(1) - triangle_reference(paper, 2.0 - h).position(1)) / (2 * h),
              1e-8);
}

TEST(Triangle, IsPeriodicAndContinuous) {
  const TriangleParameters paper;
  for (double t = 0.0; t < 10.0; t += 0.0137) {
    EXPECT_NEAR(triangle_reference(paper, t).position(0), triangle_reference(paper, t + 5.0).position(0), 1e-12);
    EXPECT_NEAR(triangle_reference(paper, t).position(0), triangle_reference(paper, t + 1e-9).position(0), 1e-9);
  }
}

TEST(TrajectoryGenerator, RejectsANonPositivePeriod) {
  TrajectoryParameters parameters;
  parameters.triangle.period_s = 0.0;
  EXPECT_THROW(TrajectoryGenerator(TrajectoryKind::kTriangle, parameters), std::invalid_argument);
}

}  // namespace
}  // namespace scara
