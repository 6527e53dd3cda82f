// The monitor's loss ledger (the report's `overload` verdict), transition by transition.
#include <gtest/gtest.h>

#include "scara/monitor/loss_ledger.hpp"

namespace scara {
namespace {

TEST(LossLedger, EveryPeriodInKeepsUpWithNoLagFigureButTheAges) {
  LossLedger ledger;
  for (std::uint64_t k = 0; k < 100; ++k) {
    ledger.settle(k, true, true, true);
    ledger.on_state_taken(0.05 * static_cast<double>(k % 7));
  }
  EXPECT_FALSE(ledger.overloaded());
  EXPECT_EQ(ledger.lost_samples(), 0u);
  EXPECT_EQ(ledger.any().count, 0u);
  EXPECT_EQ(ledger.any().first, -1);
  EXPECT_EQ(ledger.any().last, -1);
  EXPECT_DOUBLE_EQ(ledger.max_lag_periods(), 0.3);
}

TEST(LossLedger, ALostStateIsOverloadAndAMissingTraceRow) {
  LossLedger ledger;
  ledger.settle(0, true, true, true);
  EXPECT_FALSE(ledger.overloaded());
  ledger.settle(1, false, true, true);
  EXPECT_TRUE(ledger.overloaded());
  EXPECT_EQ(ledger.state().count, 1u);
  EXPECT_EQ(ledger.state().first, 1);
  EXPECT_EQ(ledger.rows_missing().count, 1u);
  EXPECT_EQ(ledger.reference().count, 0u);
  EXPECT_EQ(ledger.lost_samples(), 1u);
}

TEST(LossLedger, ALostDecisionAloneKeepsTheTraceRow) {
  LossLedger ledger;
  ledger.settle(5, true, true, false);
  EXPECT_TRUE(ledger.overloaded());  // the row repeats the previous torque: a loss all the same
  EXPECT_EQ(ledger.decision().count, 1u);
  EXPECT_EQ(ledger.rows_missing().count, 0u);
  EXPECT_EQ(ledger.any().first, 5);
  EXPECT_EQ(ledger.any().last, 5);
}

TEST(LossLedger, SpansGiveFirstAndLastPerStreamAndOverAll) {
  LossLedger ledger;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const bool state = k < 300 || k > 500;       // states 300..500 lost
    const bool reference = k < 320 || k > 480;   // references 320..480 lost
    const bool decision = k < 290 || k > 510;    // decisions 290..510 lost
    ledger.settle(k, state, reference, decision);
  }
  EXPECT_EQ(ledger.state().count, 201u);
  EXPECT_EQ(ledger.state().first, 300);
  EXPECT_EQ(ledger.state().last, 500);
  EXPECT_EQ(ledger.reference().count, 161u);
  EXPECT_EQ(ledger.decision().first, 290);
  EXPECT_EQ(ledger.decision().last, 510);
  EXPECT_EQ(ledger.any().count, 221u);
  EXPECT_EQ(ledger.any().first, 290);
  EXPECT_EQ(ledger.any().last, 510);
  EXPECT_EQ(ledger.rows_missing().count, 201u);  // state or reference: the state's span covers both
  EXPECT_EQ(ledger.rows_missing().first, 300);
  EXPECT_EQ(ledger.rows_missing().last, 500);
  EXPECT_EQ(ledger.lost_samples(), 201u + 161u + 221u);
}

TEST(LossLedger, TheLagIsTheOldestStateTaken) {
  LossLedger ledger;
  ledger.on_state_taken(0.4);
  ledger.on_state_taken(255.9);
  ledger.on_state_taken(1.0);
  EXPECT_DOUBLE_EQ(ledger.max_lag_periods(), 255.9);
  EXPECT_FALSE(ledger.overloaded());  // behind, but nothing lost yet
}

}  // namespace
}  // namespace scara
