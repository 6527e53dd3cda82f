// The in-process loop with N controllers, the arbiter, the command-loss policy and faults by
// period: exact periods and torques (the semantics lockstep over DDS reproduces).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "scara/inproc/closed_loop.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace scara {
namespace {

struct LoopRun {
  LoopResult result;
  std::vector<JointVector> torque;
  std::vector<std::int32_t> applied_id;
  std::vector<loop::CommandMode> mode;
};

LoopRun run_loop(const std::vector<std::string>& kinds, const std::vector<std::string>& faults, std::int64_t periods,
        std::int64_t swap_join = -1, const std::string& swap_kind = "dsc", std::int64_t settle = 1000) {
  const Scenario scenario = load_scenario_file(SCARA_SOURCE_DIR "/deploy/scenarios/default.yaml");
  std::vector<std::unique_ptr<TrackingController>> owned;
  std::vector<LoopController> controllers;
  for (const auto& kind : kinds) {
    owned.push_back(make_controller(kind, scenario));
    controllers.push_back({static_cast<std::int32_t>(controllers.size() + 1), owned.back().get(), 0, -1});
  }
  if (swap_join >= 0) {
    owned.push_back(make_controller(swap_kind, scenario));
    controllers.push_back({static_cast<std::int32_t>(controllers.size() + 1), owned.back().get(), swap_join,
                           swap_join + settle});
  }
  const LoopDecisions decisions = make_loop_decisions(scenario, controllers, loop::FaultSchedule::parse(faults));
  ScaraPlant plant(scenario.plant);
  const TrajectoryGenerator trajectory = make_trajectory(1, scenario);
  LoopRun r;
  r.result = run_closed_loop(plant, controllers, decisions, trajectory, scenario.initial_state, scenario.control_period_s,
                             periods, [&](const LoopSample& s) {
                               r.torque.push_back(*s.torque);
                               r.applied_id.push_back(s.controller_id);
                               r.mode.push_back(s.mode);
                             });
  return r;
}

TEST(InprocFaults, OneControllerNoFaultEqualsTheSingleControllerLoop) {
  const Scenario scenario = load_scenario_file(SCARA_SOURCE_DIR "/deploy/scenarios/default.yaml");
  auto controller = make_controller("fadsc", scenario);
  ScaraPlant plant(scenario.plant);
  const LoopResult single = run_closed_loop(plant, *controller, make_trajectory(1, scenario), scenario, 3000);
  const LoopRun n = run_loop({"fadsc"}, {}, 3000);
  EXPECT_EQ(single.metrics.iae(), n.result.metrics.iae());
  EXPECT_EQ(n.result.decisions.misses, 0u);
}

TEST(InprocFaults, StandbyDoesNotChangeTheRunUntilItServes) {
  const LoopRun one = run_loop({"fadsc"}, {}, 3000);
  const LoopRun two = run_loop({"fadsc", "dsc"}, {}, 3000);
  EXPECT_EQ(one.result.metrics.iae(), two.result.metrics.iae());
  EXPECT_EQ(two.result.decisions.served_by_standby, 0u);
}

TEST(InprocFaults, SilentActiveStandbyServesFromTheFirstPeriodAndTakesOverAfterF) {
  const LoopRun r = run_loop({"fadsc", "fadsc"}, {"silent:1@2000+50"}, 2600);
  EXPECT_EQ(r.applied_id[1999], 1);
  for (int k = 2000; k < 2005; ++k) EXPECT_EQ(r.applied_id[static_cast<std::size_t>(k)], 2) << k;
  ASSERT_EQ(r.result.decisions.events.size(), 1u);
  EXPECT_EQ(r.result.decisions.events[0].kind, loop::EventKind::kFailover);
  EXPECT_EQ(r.result.decisions.events[0].period, 2005);
  EXPECT_EQ(r.applied_id[2100], 2) << "the resumed controller stays a standby";
  EXPECT_EQ(r.result.decisions.final_active_id, 2);
  EXPECT_EQ(r.result.decisions.misses, 0u);
}

TEST(InprocFaults, SilentOnlyControllerHoldThenRampThenLatchedStop) {
  const int H = 20, R = 50;
  const LoopRun r = run_loop({"fadsc"}, {"silent:1@2000+500"}, 3000);
  const JointVector last = r.torque[1999];
  for (int k = 2000; k < 2000 + H; ++k) {
    EXPECT_EQ(r.mode[static_cast<std::size_t>(k)], loop::CommandMode::kHeld) << k;
    EXPECT_EQ(r.torque[static_cast<std::size_t>(k)], last) << k;
  }
  for (int n = H + 1; n <= H + R; ++n) {
    const auto k = static_cast<std::size_t>(2000 + n - 1);
    EXPECT_EQ(r.mode[k], loop::CommandMode::kRamped) << k;
    EXPECT_EQ(r.torque[k], last * (static_cast<double>(H + R - n) / R)) << k;
  }
  for (std::size_t k = 2000 + H + R; k < 3000; ++k) {
    EXPECT_EQ(r.mode[k], loop::CommandMode::kStopped) << k;
    EXPECT_EQ(r.torque[k], JointVector::Zero()) << k;
  }
  EXPECT_EQ(r.result.decisions.stop_period, 2000 + H + R);
  EXPECT_EQ(r.result.decisions.misses, 500u);
  EXPECT_FALSE(r.result.diverged) << "the brakes hold the arm: it does not fall";
}

TEST(InprocFaults, NonFiniteAnswersAreRejectedAndTheStandbyServes) {
  const LoopRun r = run_loop({"fadsc", "fadsc"}, {"nan:1@3000+20"}, 3200);
  EXPECT_EQ(r.result.decisions.rejected.non_finite, 20u);
  EXPECT_EQ(r.applied_id[3000], 2);
  ASSERT_EQ(r.result.decisions.events.size(), 1u);
  EXPECT_EQ(r.result.decisions.events[0].period, 3005);
  EXPECT_TRUE(r.torque[3010].allFinite());
}

TEST(InprocFaults, DroppedStatesLeaveThePeriodsUnanswered) {
  const LoopRun r = run_loop({"fadsc"}, {"drop-state@3000+5"}, 3100);
  EXPECT_EQ(r.result.decisions.misses, 5u);
  for (int k = 3000; k < 3005; ++k) EXPECT_EQ(r.mode[static_cast<std::size_t>(k)], loop::CommandMode::kHeld);
  EXPECT_EQ(r.mode[3005], loop::CommandMode::kApplied);
}

TEST(InprocFaults, SwapInProcessTakesEffectAtJoinPlusSettle) {
  const LoopRun r = run_loop({"fadsc"}, {}, 3000, 1000, "dsc", 500);
  ASSERT_EQ(r.result.decisions.events.size(), 1u);
  EXPECT_EQ(r.result.decisions.events[0].kind, loop::EventKind::kSwap);
  EXPECT_EQ(r.result.decisions.events[0].period, 1500);
  EXPECT_EQ(r.applied_id[1499], 1);
  EXPECT_EQ(r.applied_id[1500], 2);
  EXPECT_EQ(r.result.decisions.final_active_id, 2);
}

}  // namespace
}  // namespace scara
