// PeriodCore (loop/period_core.hpp): the period both drivers run, transition by transition, fed
// with made-up answers; its plant is compared with a plant stepped by hand.
#include "scara/loop/period_core.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "../support/allocation_counter.hpp"
#include "scara/scenario/scenario.hpp"

namespace scara::loop {
namespace {

Scenario scenario() { return load_scenario_file(std::string(SCARA_SOURCE_DIR) + "/deploy/scenarios/default.yaml"); }

PeriodParameters params(std::vector<ScheduledPromotion> promotions = {}) {
  const Scenario s = scenario();
  PeriodParameters p;
  p.arbiter.controller_ids = {1, 2};
  p.arbiter.standby_eligible_after = 1;
  p.arbiter.failover_after_periods = 3;
  p.command_loss = s.loop.command_loss;
  p.promotions = std::move(promotions);
  p.period_s = s.control_period_s;
  return p;
}

JointVector tau(double v) { return JointVector::Constant(v); }

// One period in which every listed id answers with torque = its id.
const PeriodOutcome& period(PeriodCore& core, std::int64_t k, const std::vector<std::int32_t>& answering) {
  core.open(k, 0);
  for (const std::int32_t id : answering) core.offer({id, static_cast<std::uint64_t>(k), tau(id), 0});
  return core.close();
}

TEST(PeriodCore, CloseAppliesTheActivesAnswerAndStepsThePlantHoldingIt) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant), by_hand(s.plant);
  PeriodCore core(plant, params());
  core.reset(s.initial_state);
  by_hand.reset(s.initial_state);
  for (std::int64_t k = 0; k < 50; ++k) {
    const JointState before = core.state();
    const PeriodOutcome& o = period(core, k, {1, 2});
    EXPECT_EQ(o.period, k);
    EXPECT_DOUBLE_EQ(o.time_s, static_cast<double>(k) * s.control_period_s);
    EXPECT_EQ(o.state.position, before.position) << "the outcome carries the state k was decided on";
    EXPECT_EQ(o.applied_controller_id(), 1);
    EXPECT_EQ(o.applied.torque, tau(1));
    EXPECT_EQ(core.last_applied(), tau(1)) << "state k + 1 carries τ_k";
    EXPECT_FALSE(o.failed_over());
    by_hand.step(tau(1), s.control_period_s);
    EXPECT_EQ(core.state().position, by_hand.state().position) << "period " << k;
    EXPECT_EQ(core.state().velocity, by_hand.state().velocity) << "period " << k;
  }
}

TEST(PeriodCore, WhileWaitingForTheFirstAnswerTheBrakesAreClosedAndNothingIsApplied) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  PeriodCore core(plant, params());
  core.reset(s.initial_state);
  const PeriodOutcome& o = period(core, 0, {});
  EXPECT_EQ(o.applied.mode, CommandMode::kWaiting);
  EXPECT_EQ(o.applied_controller_id(), -1);
  EXPECT_TRUE(core.plant().braked());
  EXPECT_EQ(core.last_applied(), JointVector::Zero());
  period(core, 1, {1});
  EXPECT_FALSE(core.plant().braked()) << "the first answer opens the brakes";
}

TEST(PeriodCore, OpenAsksAScheduledPromotionBeforeThePeriodOpens) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  PeriodCore core(plant, params({{3, 2}}));
  core.reset(s.initial_state);
  for (std::int64_t k = 0; k < 3; ++k) EXPECT_EQ(period(core, k, {1, 2}).applied_controller_id(), 1);
  EXPECT_TRUE(core.open(3, 0)) << "the promotion scheduled for period 3 takes effect as it opens";
  EXPECT_EQ(core.arbiter().active(), 2);
  core.offer({1, 3, tau(1), 0});
  core.offer({2, 3, tau(2), 0});
  const PeriodOutcome& o = core.close();
  EXPECT_EQ(o.opened_with, 2);
  EXPECT_EQ(o.applied_controller_id(), 2);
  EXPECT_FALSE(o.failed_over());
}

TEST(PeriodCore, AFailoverWhileClosingIsFlaggedWithWhoOpenedAndWhoIsActiveNext) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  PeriodCore core(plant, params());
  core.reset(s.initial_state);
  for (std::int64_t k = 0; k < 5; ++k) period(core, k, {1, 2});
  int failovers = 0;
  for (std::int64_t k = 5; k < 12; ++k) {
    const PeriodOutcome& o = period(core, k, {2});  // the active falls silent
    if (o.failed_over()) {
      ++failovers;
      EXPECT_EQ(o.opened_with, 1);
      EXPECT_EQ(o.active_after, 2);
    }
  }
  EXPECT_EQ(failovers, 1);
  EXPECT_EQ(core.arbiter().active(), 2);
  const DecisionRecord record = core.finish();
  EXPECT_EQ(record.final_active_id, 2);
  EXPECT_GT(record.served_by_standby, 0U);
  ASSERT_FALSE(record.events.empty());
  EXPECT_EQ(record.events.back().kind, EventKind::kFailover);
}

TEST(PeriodCore, ResetStartsTheRunOver) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  PeriodCore core(plant, params());
  core.reset(s.initial_state);
  for (std::int64_t k = 0; k < 20; ++k) period(core, k, {1});
  core.reset(s.initial_state);
  EXPECT_EQ(core.state().position, s.initial_state.position);
  EXPECT_EQ(core.last_applied(), JointVector::Zero());
  EXPECT_EQ(core.arbiter().misses(), 0U);
  EXPECT_EQ(period(core, 0, {}).applied.mode, CommandMode::kWaiting) << "the command-loss policy starts over";
}

TEST(PeriodCore, InconsistentParametersAreRefusedNamingTheInput) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  try {
    PeriodCore core(plant, params({{10, 7}}));
    FAIL() << "an id the arbiter does not accept";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller id 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("period 10"), std::string::npos) << e.what();
  }
  PeriodParameters zero = params();
  zero.period_s = 0.0;
  EXPECT_THROW(PeriodCore(plant, zero), std::invalid_argument);
}

TEST(PeriodCore, APeriodAllocatesNothing) {
  const Scenario s = scenario();
  ScaraPlant plant(s.plant);
  PeriodCore core(plant, params({{500, 2}}));
  core.reset(s.initial_state);
  const std::vector<std::int32_t> none, both{1, 2}, second{2};
  const long before = test::allocation_count();
  // Waiting, both answering, a scheduled swap at 500 (1 → 2), only 2 from 1500, then nobody
  // (the command-loss policy holds, ramps and stops).
  for (std::int64_t k = 0; k < 2000; ++k) period(core, k, k < 10 ? none : (k < 1500 ? both : second));
  for (std::int64_t k = 2000; k < 2100; ++k) period(core, k, none);
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_EQ(core.arbiter().active(), 2);
}

}  // namespace
}  // namespace scara::loop
