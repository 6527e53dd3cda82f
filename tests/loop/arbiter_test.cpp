// Arbiter: every transition of docs/deployment.md's arbitration, fed with made-up answers.
#include "scara/loop/arbiter.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace scara::loop {
namespace {

JointVector tau(double v) { return JointVector::Constant(v); }

ArbiterParameters params(std::uint64_t eligible_after = 3, std::uint64_t failover_after = 5) {
  ArbiterParameters p;
  p.controller_ids = {1, 2, 3};
  p.standby_eligible_after = eligible_after;
  p.failover_after_periods = failover_after;
  return p;
}

// One period: open, every listed controller answers with torque = its id + k/1000, close, apply.
PeriodDecision period(Arbiter& arbiter, std::int64_t k, const std::vector<std::int32_t>& answering) {
  arbiter.open_period(k, 1000 * k);
  for (const std::int32_t id : answering) {
    EXPECT_EQ(arbiter.offer({id, static_cast<std::uint64_t>(k), tau(id + k / 1000.0), 1000 * k + 10 * id}),
              Verdict::kAccepted)
        << "id " << id << " period " << k;
  }
  const PeriodDecision decision = arbiter.close_period();
  arbiter.applied(decision.controller_id >= 0 ? decision.torque : JointVector::Zero());
  return decision;
}

// Who handed over to whom, from which period, and the from side's last period.
void expect_event(const ArbitrationEvent& e, EventKind kind, std::int64_t period, std::int32_t from, std::int32_t to,
                  std::int64_t last_from_period) {
  EXPECT_EQ(e.kind, kind);
  EXPECT_EQ(e.period, period);
  EXPECT_EQ(e.from, from);
  EXPECT_EQ(e.to, to);
  EXPECT_EQ(e.last_from_period, last_from_period);
}

TEST(Arbiter, TheFirstAcceptedIdIsActiveAndItsAnswerIsApplied) {
  Arbiter arbiter(params());
  EXPECT_EQ(arbiter.active(), 1);
  const auto d = period(arbiter, 0, {2, 1});
  EXPECT_EQ(d.controller_id, 1);
  EXPECT_FALSE(d.from_standby);
  EXPECT_EQ(d.torque, tau(1));
  EXPECT_EQ(d.received_ns, 10);
}

TEST(Arbiter, TheAppliedAnswersDiagnosticsComeWithTheDecision) {
  Arbiter arbiter(params(1));
  arbiter.open_period(0, 0);
  arbiter.offer({2, 0, tau(2), 5, 7.5});
  arbiter.offer({1, 0, tau(1), 6, 3.25});
  EXPECT_EQ(arbiter.close_period().adaptive_weight_norm, 3.25) << "the active's, not the standby's";
  arbiter.open_period(1, 0);
  arbiter.offer({2, 1, tau(2), 5, 7.5});
  EXPECT_EQ(arbiter.close_period().adaptive_weight_norm, 7.5) << "the serving standby's";
  arbiter.open_period(2, 0);
  EXPECT_EQ(arbiter.close_period().adaptive_weight_norm, 0.0) << "none applied";
}

TEST(Arbiter, ScreensUnknownNonFiniteAndOutOfRange) {
  Arbiter arbiter(params());
  arbiter.open_period(0, 0);
  EXPECT_EQ(arbiter.offer({9, 0, tau(1), 0}), Verdict::kUnknownController);
  JointVector nan = tau(1);
  nan(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(arbiter.offer({1, 0, nan, 0}), Verdict::kNonFinite);
  nan(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(arbiter.offer({1, 0, nan, 0}), Verdict::kNonFinite);
  EXPECT_EQ(arbiter.offer({1, 0, tau(2e4), 0}), Verdict::kOutOfRange);
  EXPECT_EQ(screen(arbiter.parameters(), {1, 0, tau(1e4), 0}), Verdict::kAccepted) << "the bound itself is allowed";
  EXPECT_FALSE(arbiter.answered(1)) << "a rejected answer never registers";
  EXPECT_EQ(arbiter.close_period().controller_id, -1);
  const auto& r = arbiter.rejections();
  EXPECT_EQ(r.unknown_controller, 1u);
  EXPECT_EQ(r.non_finite, 2u);
  EXPECT_EQ(r.out_of_range, 1u);
}

TEST(Arbiter, StaleDuplicateFutureAndLate) {
  Arbiter arbiter(params());
  period(arbiter, 0, {1, 2});
  arbiter.open_period(1, 0);
  EXPECT_EQ(arbiter.offer({1, 2, tau(1), 0}), Verdict::kStale) << "not yet published";
  EXPECT_EQ(arbiter.offer({2, 0, tau(1), 0}), Verdict::kStale) << "old, already answered";
  EXPECT_EQ(arbiter.offer({1, 1, tau(1), 0}), Verdict::kAccepted);
  EXPECT_EQ(arbiter.offer({1, 1, tau(5), 0}), Verdict::kStale) << "duplicate";
  arbiter.close_period();
  EXPECT_EQ(arbiter.offer({2, 1, tau(2), 0}), Verdict::kAccepted) << "a standby after close proves itself alive";
  arbiter.open_period(2, 0);
  arbiter.close_period();  // nobody answered 2
  arbiter.open_period(3, 0);
  EXPECT_EQ(arbiter.offer({1, 2, tau(1), 0}), Verdict::kLate) << "the active's first answer to a closed period";
  EXPECT_EQ(arbiter.offer({2, 2, tau(1), 0}), Verdict::kStale) << "a standby's is just stale";
  EXPECT_EQ(arbiter.rejections().late, 1u);
  EXPECT_EQ(arbiter.rejections().stale, 4u);
}

TEST(Arbiter, ActivesAnswerAfterCloseIsLateButCountsAsAlive) {
  Arbiter arbiter(params());
  arbiter.open_period(0, 0);
  const auto d = arbiter.close_period();
  EXPECT_EQ(d.controller_id, -1);
  EXPECT_EQ(arbiter.offer({1, 0, tau(1), 0}), Verdict::kLate);
  EXPECT_EQ(arbiter.answers(1), 1u);
  EXPECT_EQ(arbiter.misses(), 1u);
}

TEST(Arbiter, ADecisionIsMissedExactlyWhenTheArbiterCountsAMiss) {
  // The plant classifies a miss by its cause from the decision alone (loop/miss_cause.hpp).
  Arbiter arbiter(params(3));
  const std::vector<std::vector<std::int32_t>> answering = {{1, 2}, {}, {2}, {1}, {}, {2}};
  for (std::size_t k = 0; k < answering.size(); ++k) {
    const auto before = arbiter.misses();
    const auto d = period(arbiter, static_cast<std::int64_t>(k), answering[k]);
    EXPECT_EQ(d.missed(), arbiter.misses() == before + 1) << "period " << k;
    EXPECT_EQ(d.missed(), d.controller_id < 0) << "period " << k;
  }
}

TEST(Arbiter, UnsettledStandbyDoesNotServeASettledOneDoes) {
  Arbiter arbiter(params(3));
  period(arbiter, 0, {2});  // active 1 silent, standby 2 has 1 answer: not eligible
  EXPECT_EQ(arbiter.misses(), 1u);
  period(arbiter, 1, {1, 2});
  const auto d = period(arbiter, 2, {2});  // third answer: eligible
  EXPECT_EQ(d.controller_id, 2);
  EXPECT_TRUE(d.from_standby);
  EXPECT_EQ(arbiter.served_by_standby(), 1u);
  EXPECT_EQ(arbiter.active(), 1) << "one period served is not a failover";
}

TEST(Arbiter, StandbysServeInIdOrder) {
  Arbiter arbiter(params(1));
  period(arbiter, 0, {3, 2, 1});
  EXPECT_EQ(period(arbiter, 1, {3, 2}).controller_id, 2);
}

TEST(Arbiter, FailoverAfterFUnansweredPeriodsWithItsFigures) {
  Arbiter arbiter(params(1, 5));
  for (int k = 0; k < 10; ++k) period(arbiter, k, {1, 2});
  period(arbiter, 10, {});  // a miss first
  for (int k = 11; k < 14; ++k) EXPECT_EQ(period(arbiter, k, {2}).controller_id, 2);
  EXPECT_EQ(arbiter.active(), 1);
  EXPECT_EQ(arbiter.event_count(), 0);
  period(arbiter, 14, {2});  // the fifth unanswered period
  EXPECT_EQ(arbiter.active(), 2);
  ASSERT_EQ(arbiter.event_count(), 1);
  const ArbitrationEvent& e = arbiter.event(0);
  expect_event(e, EventKind::kFailover, 15, 1, 2, 9);
  EXPECT_EQ(e.first_served_period, 11);
  EXPECT_EQ(e.missed_periods, 1u);
  EXPECT_EQ(e.takeover_ns, (1000 * 11 + 20) - 1000 * 10) << "state of period 10 sent -> standby's answer to 11";
  EXPECT_NEAR(e.torque_step, 0.001, 1e-12) << "2.013 -> 2.014";
  EXPECT_FALSE(period(arbiter, 15, {2, 1}).from_standby);
}

TEST(Arbiter, ATakeoverAfterAnActiveThatNeverAnsweredIsTimedFromPeriodZeroHoweverLongTheSilence) {
  // The standby may serve only after 6000 answers: the active's silence lasts 6000 periods, longer
  // than any ring of send times; the takeover is still timed from the state of period 0.
  Arbiter arbiter(params(6000, 5));
  for (int k = 0; k < 6010 && arbiter.event_count() == 0; ++k) period(arbiter, k, {2});
  ASSERT_EQ(arbiter.event_count(), 1);
  const ArbitrationEvent& e = arbiter.event(0);
  EXPECT_EQ(e.kind, EventKind::kFailover);
  EXPECT_EQ(e.last_from_period, -1);
  EXPECT_EQ(e.takeover_ns, (1000 * e.first_served_period + 20) - 0) << "state 0 sent at 0 -> standby's first served";
}

TEST(Arbiter, NoFailoverWithoutAServingStandby) {
  Arbiter arbiter(params(1, 2));
  for (int k = 0; k < 10; ++k) period(arbiter, k, {});
  EXPECT_EQ(arbiter.active(), 1);
  EXPECT_EQ(arbiter.misses(), 10u);
  EXPECT_EQ(arbiter.max_consecutive_misses(), 10u);
  EXPECT_EQ(arbiter.longest_gap_end(), 9);
  EXPECT_EQ(arbiter.last_miss_period(), 9);
}

TEST(Arbiter, DemotedControllerReEarnsEligibilityAndServesLast) {
  Arbiter arbiter(params(2, 2));
  for (int k = 0; k < 3; ++k) period(arbiter, k, {1, 2, 3});
  period(arbiter, 3, {2, 3});
  period(arbiter, 4, {2, 3});
  ASSERT_EQ(arbiter.active(), 2);
  EXPECT_FALSE(arbiter.eligible(1)) << "demoted: needs standby_eligible_after more answers";
  period(arbiter, 5, {1, 2, 3});
  period(arbiter, 6, {1, 2, 3});
  EXPECT_TRUE(arbiter.eligible(1));
  EXPECT_EQ(period(arbiter, 7, {1, 3}).controller_id, 3) << "a demoted standby serves after the others";
  EXPECT_EQ(period(arbiter, 8, {1}).controller_id, 1) << "but rather than a miss";
}

TEST(Arbiter, DemotedStandbyTakesOverOnlyAfterTheLongerSilence) {
  ArbiterParameters p = params(1, 2);
  p.controller_ids = {1, 2};
  p.demoted_failover_factor = 3;
  Arbiter arbiter(p);
  period(arbiter, 0, {1, 2});
  period(arbiter, 1, {2});
  period(arbiter, 2, {2});
  ASSERT_EQ(arbiter.active(), 2);  // 1 demoted
  period(arbiter, 3, {1, 2});
  for (int k = 4; k < 9; ++k) period(arbiter, k, {1});
  EXPECT_EQ(arbiter.active(), 2) << "5 < 3 * 2 periods";
  period(arbiter, 9, {1});
  EXPECT_EQ(arbiter.active(), 1);
}

TEST(Arbiter, PromotionSwapsAtTheNextPeriodOnlyIfTheRequestedAnsweredTheLastOne) {
  ArbiterParameters p = params(1);
  p.smoothness_after_periods = 10;  // the event is recorded once both its windows are over
  Arbiter arbiter(p);
  period(arbiter, 0, {1, 2});
  arbiter.request_promotion(7);  // not accepted: ignored, counted
  arbiter.request_promotion(3);  // 3 has not answered period 0
  EXPECT_FALSE(arbiter.open_period(1, 0));
  EXPECT_EQ(arbiter.pending_promotion(), 3) << "stays pending";
  arbiter.offer({1, 1, tau(1), 0});
  arbiter.offer({3, 1, tau(30), 0});
  arbiter.applied(arbiter.close_period().torque);
  EXPECT_TRUE(arbiter.open_period(2, 0));
  EXPECT_EQ(arbiter.active(), 3);
  EXPECT_EQ(arbiter.pending_promotion(), -1);
  arbiter.offer({3, 2, tau(31), 0});
  arbiter.applied(arbiter.close_period().torque);
  for (int k = 3; k < 12; ++k) period(arbiter, k, k == 4 ? std::vector<std::int32_t>{} : std::vector<std::int32_t>{3});
  ASSERT_EQ(arbiter.event_count(), 1);
  const ArbitrationEvent& e = arbiter.event(0);
  expect_event(e, EventKind::kSwap, 2, 1, 3, 1);
  EXPECT_DOUBLE_EQ(e.torque_step, 30.0);
  EXPECT_EQ(e.missed_periods, 1u) << "the miss at 4 is in [2, 12)";
  EXPECT_EQ(arbiter.promotion_requests(), 2u);
}

// One period of a two-controller swap test: both answer their own constant torque.
PeriodDecision both(Arbiter& arbiter, std::int64_t k, double active_torque, double new_torque) {
  arbiter.open_period(k, 0);
  arbiter.offer({1, static_cast<std::uint64_t>(k), tau(active_torque), 0});
  arbiter.offer({2, static_cast<std::uint64_t>(k), tau(new_torque), 0});
  const PeriodDecision decision = arbiter.close_period();
  arbiter.applied(decision.torque);
  return decision;
}

TEST(Arbiter, ABumplessSwapBlendsTheOldAnswerIntoTheNewInBPlusOneEqualSteps) {
  ArbiterParameters p = params(1);
  p.swap_blend_periods = 4;
  Arbiter arbiter(p);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(both(arbiter, k, 10.0, 0.0).torque(0), 10.0);
  arbiter.request_promotion(2);
  // w = (k − 3 + 1)/5 at k = 3 … 6: 10 (1 − w) = 8, 6, 4, 2; then the new answer alone.
  const double expected[] = {8.0, 6.0, 4.0, 2.0, 0.0, 0.0};
  for (int k = 3; k < 9; ++k) {
    const PeriodDecision d = both(arbiter, k, 10.0, 0.0);
    EXPECT_EQ(d.controller_id, 2) << k;
    EXPECT_NEAR(d.torque(3), expected[k - 3], 1e-12) << "period " << k;
    EXPECT_DOUBLE_EQ(d.blend_weight, k < 7 ? (k - 2) / 5.0 : 1.0) << k;
  }
  arbiter.finish();
  ASSERT_EQ(arbiter.event_count(), 1);
  EXPECT_EQ(arbiter.event(0).blend_periods, 4);
  EXPECT_DOUBLE_EQ(arbiter.event(0).torque_step, 2.0) << "10 → 8: a fifth of the 10 N m gap";
}

TEST(Arbiter, ABlendWhoseOldAnswerIsMissingAppliesTheNewOneAlone) {
  ArbiterParameters p = params(1);
  p.swap_blend_periods = 4;
  Arbiter arbiter(p);
  for (int k = 0; k < 3; ++k) both(arbiter, k, 10.0, 0.0);
  arbiter.request_promotion(2);
  both(arbiter, 3, 10.0, 0.0);
  arbiter.open_period(4, 0);
  arbiter.offer({2, 4, tau(0.0), 0});
  const PeriodDecision d = arbiter.close_period();
  EXPECT_EQ(d.controller_id, 2);
  EXPECT_DOUBLE_EQ(d.torque(0), 0.0);
  EXPECT_DOUBLE_EQ(d.blend_weight, 1.0);
}

TEST(Arbiter, ASwapsEventCarriesItsStepTheLargestChangeAfterAndTheP99Before) {
  ArbiterParameters p = params(1);
  p.smoothness_before_periods = 10;
  p.smoothness_after_periods = 5;
  p.swap_window_periods = 5;
  Arbiter arbiter(p);
  // Before the swap the active alternates 0, 1, 0, 1 …: |Δτ| = 1 every period (0 → 1 at period 1).
  for (int k = 0; k < 20; ++k) both(arbiter, k, k % 2, 5.0);
  arbiter.request_promotion(2);
  both(arbiter, 20, 0.0, 5.0);  // τ(19) = 1 → τ(20) = 5: a step of 4
  both(arbiter, 21, 0.0, 7.0);  // the new one moves by 2
  for (int k = 22; k < 24; ++k) both(arbiter, k, 0.0, 7.0);
  EXPECT_EQ(arbiter.event_count(), 0) << "still in its 5-period window";
  both(arbiter, 24, 0.0, 7.0);
  ASSERT_EQ(arbiter.event_count(), 1);
  const ArbitrationEvent& e = arbiter.event(0);
  EXPECT_EQ(e.period, 20);
  EXPECT_DOUBLE_EQ(e.step(2), 4.0);
  EXPECT_DOUBLE_EQ(e.max_change_after(2), 4.0) << "over [20, 25): the step itself is the largest";
  EXPECT_DOUBLE_EQ(e.p99_change_before(2), 1.0);
  EXPECT_EQ(e.before_samples, 10);
  EXPECT_EQ(e.blend_periods, 0);
}

TEST(Arbiter, TheP99BeforeASwapIsTheNearestRankOfTheHistoryItHas) {
  ArbiterParameters p = params(1);
  p.smoothness_after_periods = 1;
  p.swap_window_periods = 1;
  Arbiter arbiter(p);
  // 200 periods of 0 but for τ = 10 at periods 50 and 100.
  for (int k = 0; k < 200; ++k) both(arbiter, k, (k == 50 || k == 100) ? 10.0 : 0.0, 0.0);
  arbiter.request_promotion(2);
  both(arbiter, 200, 0.0, 0.0);
  ASSERT_EQ(arbiter.event_count(), 1);
  // Δτ: 4 changes of 10 (into and out of 50 and 100) among 200: the 198th smallest is 10.
  EXPECT_DOUBLE_EQ(arbiter.event(0).p99_change_before(0), 10.0);
  EXPECT_EQ(arbiter.event(0).before_samples, 200);
}

TEST(Arbiter, SwapStillInItsWindowIsRecordedAtFinish) {
  Arbiter arbiter(params(1));
  period(arbiter, 0, {1, 2});
  arbiter.request_promotion(2);
  period(arbiter, 1, {1, 2});
  EXPECT_EQ(arbiter.active(), 2);
  EXPECT_EQ(arbiter.event_count(), 0);
  arbiter.finish();
  EXPECT_EQ(arbiter.event_count(), 1);
}

TEST(Arbiter, ResetForgetsEverything) {
  Arbiter arbiter(params(1, 1));
  period(arbiter, 0, {2});
  ASSERT_EQ(arbiter.active(), 2);
  arbiter.reset();
  EXPECT_EQ(arbiter.active(), 1);
  EXPECT_EQ(arbiter.event_count(), 0);
  EXPECT_EQ(arbiter.answers(2), 0u);
}

TEST(Arbiter, BadParametersAreRefusedWithTheKey) {
  ArbiterParameters p = params();
  p.controller_ids = {};
  EXPECT_THROW(Arbiter{p}, std::invalid_argument);
  p.controller_ids = {1, 1};
  EXPECT_THROW(Arbiter{p}, std::invalid_argument);
  p = params();
  p.initial_active = 9;
  try {
    Arbiter arbiter(p);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("id 9"), std::string::npos);
  }
  p = params();
  p.failover_after_periods = 0;
  EXPECT_THROW(Arbiter{p}, std::invalid_argument);
}

}  // namespace
}  // namespace scara::loop
