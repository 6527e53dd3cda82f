// CommandLossPolicy: hold H, ramp over R, latch; every transition.
#include "scara/loop/command_loss.hpp"

#include <gtest/gtest.h>

namespace scara::loop {
namespace {

const JointVector kTau = (JointVector() << 10.0, -20.0, 5.0, 1.0).finished();

TEST(CommandLoss, AcceptedCommandIsAppliedUnchanged) {
  CommandLossPolicy policy({5, 50});
  const auto out = policy.on_period(0, &kTau);
  EXPECT_EQ(out.mode, CommandMode::kApplied);
  EXPECT_EQ(out.torque, kTau);
}

TEST(CommandLoss, BeforeTheFirstCommandItWaitsAndNeverLatches) {
  CommandLossPolicy policy({5, 50});
  for (int k = 0; k < 1000; ++k) {
    const auto out = policy.on_period(k, nullptr);
    ASSERT_EQ(out.mode, CommandMode::kWaiting) << k;
    ASSERT_EQ(out.torque, JointVector::Zero());
  }
  EXPECT_FALSE(policy.armed());
  EXPECT_FALSE(policy.stopped());
  EXPECT_EQ(policy.waiting_periods(), 1000u);
  EXPECT_EQ(policy.on_period(1000, &kTau).mode, CommandMode::kApplied);
  EXPECT_TRUE(policy.armed());
  EXPECT_EQ(policy.on_period(1001, nullptr).mode, CommandMode::kHeld) << "armed from the first command on";
}

TEST(CommandLoss, HoldsHThenRampsToZeroOverRThenLatches) {
  const int H = 5, R = 50;
  CommandLossPolicy policy({H, R});
  policy.on_period(0, &kTau);
  for (int n = 1; n <= H; ++n) {
    const auto out = policy.on_period(n, nullptr);
    EXPECT_EQ(out.mode, CommandMode::kHeld) << n;
    EXPECT_EQ(out.torque, kTau) << n;
  }
  double previous = kTau.cwiseAbs().maxCoeff();
  for (int n = H + 1; n <= H + R; ++n) {
    const auto out = policy.on_period(n, nullptr);
    EXPECT_EQ(out.mode, CommandMode::kRamped) << n;
    const double expected = static_cast<double>(H + R - n) / R;
    EXPECT_DOUBLE_EQ(out.torque(1), kTau(1) * expected) << n;
    EXPECT_LT(out.torque.cwiseAbs().maxCoeff(), previous) << "the ramp decreases strictly";
    previous = out.torque.cwiseAbs().maxCoeff();
  }
  EXPECT_EQ(previous, 0.0) << "zero at n = H + R";
  EXPECT_FALSE(policy.stopped());
  const auto stop = policy.on_period(H + R + 1, nullptr);
  EXPECT_EQ(stop.mode, CommandMode::kStopped);
  EXPECT_TRUE(policy.stopped());
  EXPECT_EQ(policy.stop_period(), H + R + 1);
  EXPECT_EQ(policy.held_periods(), 5u);
  EXPECT_EQ(policy.ramped_periods(), 50u);
}

TEST(CommandLoss, StopLatchesAgainstLaterCommandsUntilReset) {
  CommandLossPolicy policy({0, 1});
  policy.on_period(0, &kTau);
  EXPECT_EQ(policy.on_period(1, nullptr).mode, CommandMode::kRamped);
  EXPECT_EQ(policy.on_period(2, nullptr).mode, CommandMode::kStopped);
  const auto out = policy.on_period(3, &kTau);
  EXPECT_EQ(out.mode, CommandMode::kStopped);
  EXPECT_EQ(out.torque, JointVector::Zero());
  EXPECT_EQ(policy.stop_period(), 2);
  EXPECT_EQ(policy.stopped_periods(), 2u);
  policy.reset();
  EXPECT_FALSE(policy.stopped());
  EXPECT_EQ(policy.on_period(4, &kTau).mode, CommandMode::kApplied);
}

TEST(CommandLoss, CommandDuringHoldOrRampResetsTheCount) {
  CommandLossPolicy policy({2, 4});
  policy.on_period(0, &kTau);
  policy.on_period(1, nullptr);
  policy.on_period(2, nullptr);
  EXPECT_EQ(policy.on_period(3, nullptr).mode, CommandMode::kRamped);
  const JointVector other = -kTau;
  EXPECT_EQ(policy.on_period(4, &other).mode, CommandMode::kApplied);
  const auto held = policy.on_period(5, nullptr);
  EXPECT_EQ(held.mode, CommandMode::kHeld) << "a fresh gap starts with a hold again";
  EXPECT_EQ(held.torque, other);
}

TEST(CommandLoss, ZeroHoldRampsAtOnce) {
  CommandLossPolicy policy({0, 2});
  policy.on_period(0, &kTau);
  const auto out = policy.on_period(1, nullptr);
  EXPECT_EQ(out.mode, CommandMode::kRamped);
  EXPECT_DOUBLE_EQ(out.torque(0), kTau(0) * 0.5);
}

TEST(CommandLoss, BadParametersNameTheKey) {
  try {
    CommandLossPolicy policy({-1, 5});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("loop.command_loss.hold_periods"), std::string::npos);
  }
  try {
    CommandLossPolicy policy({5, 0});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("loop.command_loss.ramp_periods"), std::string::npos);
  }
}

}  // namespace
}  // namespace scara::loop
