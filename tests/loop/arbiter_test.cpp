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

// Issue "Bumpless under real timing": a late old answer during the blend (realtime) used to give
// the new law's raw torque; now the blend takes the old law's last answer.
TEST(Arbiter, ABlendWhoseOldAnswerIsMissingBlendsFromTheOldLawsLastAnswer) {
  ArbiterParameters p = params(1);
  p.swap_blend_periods = 4;
  Arbiter arbiter(p);
  for (int k = 0; k < 3; ++k) both(arbiter, k, 10.0, 0.0);
  arbiter.request_promotion(2);
  EXPECT_DOUBLE_EQ(both(arbiter, 3, 10.0, 0.0).blend_weight, 0.2) << "the swap takes effect at 3";
  arbiter.open_period(4, 0);  // the old active (1) misses 4
  arbiter.offer({2, 4, tau(0.0), 0});
  const PeriodDecision d = arbiter.close_period();
  EXPECT_EQ(d.controller_id, 2);
  EXPECT_DOUBLE_EQ(d.blend_weight, 0.4) << "w = 2/(B + 1)";
  EXPECT_DOUBLE_EQ(d.torque(0), 6.0) << "0.4 * 0 + 0.6 * 10 (the old law's answer to 3), not 0";
  arbiter.applied(d.torque);
  // The old law answers again: its answer to the period is used.
  arbiter.open_period(5, 0);
  arbiter.offer({1, 5, tau(20.0), 0});
  arbiter.offer({2, 5, tau(0.0), 0});
  const PeriodDecision next = arbiter.close_period();
  EXPECT_DOUBLE_EQ(next.torque(0), 0.6 * 0.0 + 0.4 * 20.0);
}

// A run of `periods` periods in which only the active (1) answers, its torque ramping by `slope`
// per period from `start`; standby 2 answers `standby` (its id 2 is eligible after 1 answer).
void ramp(Arbiter& arbiter, std::int64_t from, std::int64_t periods, double start, double slope, double standby) {
  for (std::int64_t k = from; k < from + periods; ++k) {
    arbiter.open_period(k, 0);
    arbiter.offer({1, static_cast<std::uint64_t>(k), tau(start + slope * static_cast<double>(k - from)), 0});
    arbiter.offer({2, static_cast<std::uint64_t>(k), tau(standby), 0});
    arbiter.applied(arbiter.close_period().torque);
  }
}

TEST(Arbiter, AStandbyServedPeriodMovesTheTorqueNoFasterThanTheLoopsOwnLevel) {
  Arbiter arbiter(params(1));
  ramp(arbiter, 0, 100, 0.0, 0.5, 100.0);  // |Δτ| = 0.5 every period: L = max(2 p99, max) = 1
  arbiter.open_period(100, 0);
  arbiter.offer({2, 100, tau(100.0), 0});  // the active is late: the standby, 50.5 N·m away, serves
  const PeriodDecision d = arbiter.close_period();
  EXPECT_EQ(d.controller_id, 2);
  EXPECT_TRUE(d.from_standby);
  EXPECT_TRUE(d.slew_limited);
  EXPECT_DOUBLE_EQ(d.torque(0), 49.5 + 1.0) << "the last applied torque + L";
  arbiter.applied(d.torque);
  EXPECT_EQ(arbiter.slew_limited_periods(), 1U);
  // The active is back with an answer within L of the applied torque: applied as is, limit released.
  arbiter.open_period(101, 0);
  arbiter.offer({1, 101, tau(51.0), 0});
  const PeriodDecision back = arbiter.close_period();
  EXPECT_FALSE(back.slew_limited);
  EXPECT_DOUBLE_EQ(back.torque(0), 51.0);
  arbiter.applied(back.torque);
  // A later fallback whose standby is within the limit is applied raw.
  arbiter.open_period(102, 0);
  arbiter.offer({2, 102, tau(51.5), 0});
  const PeriodDecision near = arbiter.close_period();
  EXPECT_TRUE(near.from_standby);
  EXPECT_FALSE(near.slew_limited);
  EXPECT_DOUBLE_EQ(near.torque(0), 51.5);
  EXPECT_EQ(arbiter.slew_limited_periods(), 1U);
}

TEST(Arbiter, AfterAFailoverTheLimitHoldsUntilTheNewActivesAnswerPassesUnclipped) {
  Arbiter arbiter(params(1, 2));  // failover after 2 periods
  ramp(arbiter, 0, 50, 0.0, 1.0, 20.0);  // L = 2 (2 p99 of |Δτ| = 1), last applied 49
  for (std::int64_t k = 50; k < 53; ++k) {
    arbiter.open_period(k, 0);
    arbiter.offer({2, static_cast<std::uint64_t>(k), tau(20.0), 0});
    const PeriodDecision d = arbiter.close_period();
    EXPECT_TRUE(d.slew_limited) << k;
    EXPECT_DOUBLE_EQ(d.torque(0), 49.0 - 2.0 * static_cast<double>(k - 49)) << k;
    arbiter.applied(d.torque);
  }
  EXPECT_EQ(arbiter.active(), 2) << "failover after 2 standby-served periods";
  // Still 23 N·m apart: the new active's answers stay limited until one passes unclipped.
  for (std::int64_t k = 53; k < 64; ++k) {
    arbiter.open_period(k, 0);
    arbiter.offer({2, static_cast<std::uint64_t>(k), tau(20.0), 0});
    const PeriodDecision d = arbiter.close_period();
    EXPECT_FALSE(d.from_standby);
    EXPECT_DOUBLE_EQ(d.torque(0), std::max(20.0, 49.0 - 2.0 * static_cast<double>(k - 49))) << k;
    arbiter.applied(d.torque);
  }
  EXPECT_EQ(arbiter.slew_limited_periods(), 14U) << "periods 50 .. 63; at 64 the answer is within L";
  arbiter.open_period(64, 0);
  arbiter.offer({2, 64, tau(20.0), 0});
  EXPECT_FALSE(arbiter.close_period().slew_limited);
}

TEST(Arbiter, EverySwapAndFailoverCarriesTheBumplessFiguresAroundItsSwitch) {
  ArbiterParameters p = params(1, 2);
  Arbiter arbiter(p);
  // 1000 periods of |Δτ| = 1 (a ramp), then a swap to 2 at period 1000.
  ramp(arbiter, 0, 1000, 0.0, 1.0, 999.0);
  arbiter.request_promotion(2);
  // From the swap on the new active ramps by 0.5, except one jump of 7 at period 1100.
  for (std::int64_t k = 1000; k < 2600; ++k) {
    arbiter.open_period(k, 0);
    const double value = 999.0 + 0.5 * static_cast<double>(k - 1000) + (k >= 1100 ? 7.0 : 0.0);
    arbiter.offer({1, static_cast<std::uint64_t>(k), tau(0.0), 0});
    arbiter.offer({2, static_cast<std::uint64_t>(k), tau(value), 0});
    arbiter.applied(arbiter.close_period().torque);
  }
  ASSERT_EQ(arbiter.event_count(), 1);
  const ArbitrationEvent& swap = arbiter.event(0);
  EXPECT_EQ(swap.period, 1000);
  EXPECT_EQ(swap.switch_period, 1000);
  EXPECT_EQ(swap.level_before_samples, 1000);
  EXPECT_DOUBLE_EQ(swap.level_p99_before(0), 1.0);
  EXPECT_DOUBLE_EQ(swap.level_max_before(0), 1.0);
  EXPECT_EQ(swap.after_switch_samples, 500);
  EXPECT_DOUBLE_EQ(swap.max_change_after_switch(0), 7.5) << "the jump at 1100, inside [S, S + 500)";
  EXPECT_EQ(swap.level_settled_samples, 1000) << "[S + 600, S + 1600) is complete at 2599";
  EXPECT_DOUBLE_EQ(swap.level_p99_settled(0), 0.5);
  EXPECT_DOUBLE_EQ(swap.level_max_settled(0), 0.5);

  // The active (2) falls silent; standby 1 serves from 2600 and takes over after 2 periods.
  for (std::int64_t k = 2600; k < 3000; ++k) {
    arbiter.open_period(k, 0);
    arbiter.offer({1, static_cast<std::uint64_t>(k), tau(1798.5 + 7.0), 0});
    arbiter.applied(arbiter.close_period().torque);
  }
  arbiter.finish();
  ASSERT_EQ(arbiter.event_count(), 2);
  const ArbitrationEvent& failover = arbiter.event(1);
  EXPECT_EQ(failover.kind, EventKind::kFailover);
  EXPECT_EQ(failover.first_served_period, 2600);
  EXPECT_EQ(failover.switch_period, 2600) << "a failover's switch: its first standby-served period";
  EXPECT_EQ(failover.after_switch_samples, 400) << "cut short by the end of the run";
  EXPECT_EQ(failover.level_settled_samples, 0) << "the run ended before S + 600";
  EXPECT_DOUBLE_EQ(failover.level_max_before(0), 0.5) << "[1600, 2600): the jump at 1100 is older";
}

// A late answer is counted by who was active in its period, not by who is active when it arrives:
// the active's answer to k arriving after the failover that k's close decided is still late, as it
// is when it arrives before that close (the two orders a lockstep run can see).
TEST(Arbiter, ALateAnswerIsCountedByWhoWasActiveInItsPeriod) {
  for (const bool after_failover : {false, true}) {
    Arbiter arbiter(params(1, 2));
    ramp(arbiter, 0, 10, 0.0, 0.0, 0.0);
    arbiter.open_period(10, 0);
    arbiter.offer({2, 10, tau(0.0), 0});
    arbiter.applied(arbiter.close_period().torque);  // 1 silent at 10
    arbiter.open_period(11, 0);
    if (!after_failover) EXPECT_EQ(arbiter.offer({1, 10, tau(0.0), 0}), Verdict::kLate);
    arbiter.offer({2, 11, tau(0.0), 0});
    arbiter.applied(arbiter.close_period().torque);  // 1 silent at 11: failover to 2 from 12
    EXPECT_EQ(arbiter.active(), 2);
    if (after_failover) EXPECT_EQ(arbiter.offer({1, 10, tau(0.0), 0}), Verdict::kLate);
    EXPECT_EQ(arbiter.rejections().late, 1U) << (after_failover ? "after" : "before") << " the failover";
    EXPECT_EQ(arbiter.rejections().stale, 0U);
  }
}

TEST(Arbiter, ASilenceThatEndsWithoutAFailoverRecordsNoEvent) {
  Arbiter arbiter(params(1, 5));
  ramp(arbiter, 0, 100, 0.0, 1.0, 100.0);
  for (std::int64_t k = 100; k < 102; ++k) {  // two late periods: the standby serves, no failover
    arbiter.open_period(k, 0);
    arbiter.offer({2, static_cast<std::uint64_t>(k), tau(100.0), 0});
    arbiter.applied(arbiter.close_period().torque);
  }
  ramp(arbiter, 102, 2000, 101.0, 1.0, 100.0);
  arbiter.finish();
  EXPECT_EQ(arbiter.event_count(), 0);
  EXPECT_EQ(arbiter.served_by_standby(), 2U);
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
