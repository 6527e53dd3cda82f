// ControllerRunner (scara/controller/controller_runner.hpp): what every controller process does
// with its states and references, transition by transition, and against the in-process loop.
#include "scara/controller/controller_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../support/allocation_counter.hpp"
#include "test_support.hpp"

namespace scara {
namespace {

std::int64_t fake_now() noexcept {  // +10 ns a call: update() takes 10 ns
  static std::int64_t t = 0;
  return t += 10;
}

struct Recorded {
  std::vector<StateSample> states;
  std::vector<JointReference> references;
  std::vector<JointVector> torques;
};

// An in-process FADSC run of `periods`, with every state, reference and applied torque.
Recorded inproc_run(const Scenario& scenario, std::int64_t periods) {
  ScaraPlant plant(scenario.plant);
  auto law = make_controller("fadsc", scenario);
  Recorded r;
  JointVector previous = JointVector::Zero();
  run_closed_loop(plant, *law, make_trajectory(1, scenario), scenario, periods, [&](const LoopSample& s) {
    r.states.push_back({s.period, *s.state, previous, 1000 * s.period});
    r.references.push_back(*s.reference);
    r.torques.push_back(*s.torque);
    previous = *s.torque;
  });
  return r;
}

ControllerRunnerOptions options(std::vector<std::string> faults = {}, std::int64_t join = 0, int status_every = 500) {
  return {1, loop::FaultSchedule::parse(faults), join, status_every};
}

TEST(ControllerRunner, AnswersEveryStateAsTheInProcessLoopInEitherArrivalOrder) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 600);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, options(), scenario.control_period_s, &fake_now);
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto period = static_cast<std::int64_t>(k);
    ControllerRunner::Output out;
    if (k % 3 == 0) {  // the state first: parked until its reference
      EXPECT_EQ(runner.on_state(r.states[k]).answer, nullptr) << "period " << k;
      out = runner.on_reference(period, r.references[k]);
    } else {  // the reference ahead (trajgen's lookahead)
      EXPECT_EQ(runner.on_reference(period, r.references[k]).answer, nullptr);
      out = runner.on_state(r.states[k]);
    }
    ASSERT_NE(out.answer, nullptr) << "period " << k;
    EXPECT_EQ(out.answer->period, period);
    EXPECT_EQ(out.answer->torque, r.torques[k]) << "period " << k << ": bit for bit";
    EXPECT_EQ(out.answer->state_send_time_ns, 1000 * period) << "the state's stamp is echoed";
    EXPECT_EQ(out.answer->compute_time_ns, 10) << "timed by the runner's clock";
    EXPECT_EQ(out.status_due, (k + 1) % 500 == 0);
  }
  EXPECT_EQ(runner.answers(), r.states.size());
  EXPECT_EQ(runner.reference_waits(), 200U);
  EXPECT_EQ(runner.tracked_periods(), 0U) << "its answers were applied: tracking mode never acts";
}

TEST(ControllerRunner, FaultsDropSamplesSilenceCorruptAndHoldAnswers) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 20);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, options({"drop-state@2+1", "drop-reference@4+1", "silent:1@6+1", "nan:1@8+1", "late:1@10+2"}),
                          scenario.control_period_s, &fake_now);
  std::vector<const ControllerAnswer*> answered(20, nullptr);
  for (std::int64_t k = 0; k < 16; ++k) {
    const auto i = static_cast<std::size_t>(k);
    runner.on_reference(k, r.references[i]);
    const ControllerRunner::Output out = runner.on_state(r.states[i]);
    if (k == 11 || k == 12) {
      ASSERT_NE(out.release, nullptr) << "period " << k << ": the held answer goes out with the next state";
      EXPECT_EQ(out.release->period, k - 1);
    } else {
      EXPECT_EQ(out.release, nullptr) << "period " << k;
    }
    const bool none = k == 2 || k == 4 || k == 6 || k == 10 || k == 11;
    EXPECT_EQ(out.answer == nullptr, none) << "period " << k;
    if (k == 8) {
      ASSERT_NE(out.answer, nullptr);
      EXPECT_TRUE(std::isnan(out.answer->torque(0)));
    }
  }
  EXPECT_EQ(runner.answers(), 16U - 3U) << "dropped state, dropped reference, silent: no update(); late ones count";
}

ControllerRunnerOptions lockstep_options(std::vector<std::string> faults = {}, std::int64_t join = 0) {
  ControllerRunnerOptions o = options(std::move(faults), join);
  o.every_state_arrives = true;
  return o;
}

TEST(ControllerRunner, AReSentStateIsNeitherAnsweredTwiceNorASecondReferenceWait) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 4);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, lockstep_options(), scenario.control_period_s, &fake_now);
  runner.on_reference(0, r.references[0]);
  ASSERT_NE(runner.on_state(r.states[0]).answer, nullptr);
  EXPECT_EQ(runner.on_state(r.states[0]).answer, nullptr) << "the plant's re-send of an answered state";
  EXPECT_EQ(runner.on_state(r.states[1]).answer, nullptr) << "parked: reference 1 is not in";
  EXPECT_EQ(runner.on_state(r.states[1]).answer, nullptr) << "re-sent while parked";
  const ControllerRunner::Output out = runner.on_reference(1, r.references[1]);
  ASSERT_NE(out.answer, nullptr);
  EXPECT_EQ(out.answer->torque, r.torques[1]) << "bit for bit, re-sends or not";
  EXPECT_EQ(out.lost.count, 0);
  EXPECT_EQ(runner.answers(), 2U);
  EXPECT_EQ(runner.reference_waits(), 1U);
  EXPECT_EQ(runner.duplicate_states(), 2U);
  EXPECT_EQ(runner.states_received(), 4U) << "every arrival, re-sends included";
}

TEST(ControllerRunner, InLockstepAGapInTheStatesIsNamedAndNothingMoreIsAnswered) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 10);
  auto law = make_controller("fadsc", scenario);
  // lose-state: controller 1's reader loses states 3 and 4 (every copy); nobody else knows.
  ControllerRunner runner(*law, lockstep_options({"lose-state:1@3+2"}), scenario.control_period_s, &fake_now);
  for (std::int64_t k = 0; k < 10; ++k) runner.on_reference(k, r.references[static_cast<std::size_t>(k)]);
  for (std::int64_t k = 0; k < 3; ++k) {
    const ControllerRunner::Output out = runner.on_state(r.states[static_cast<std::size_t>(k)]);
    ASSERT_NE(out.answer, nullptr) << "period " << k;
    EXPECT_EQ(out.lost.count, 0);
  }
  for (const std::int64_t k : {3, 4, 3, 4}) {  // lost, and so is every re-send of them
    const ControllerRunner::Output out = runner.on_state(r.states[static_cast<std::size_t>(k)]);
    EXPECT_EQ(out.answer, nullptr) << "period " << k;
    EXPECT_EQ(out.lost.count, 0) << "no gap is seen until a later state arrives";
  }
  const ControllerRunner::Output gap = runner.on_state(r.states[5]);
  EXPECT_EQ(gap.answer, nullptr);
  EXPECT_EQ(gap.lost.first, 3);
  EXPECT_EQ(gap.lost.count, 2);
  EXPECT_EQ(runner.lost_states().first, 3);
  EXPECT_EQ(runner.lost_states().count, 2);
  EXPECT_EQ(runner.on_state(r.states[6]).answer, nullptr) << "once a state is lost, nothing more is answered";
  EXPECT_EQ(runner.on_reference(9, r.references[9]).answer, nullptr);
  EXPECT_EQ(runner.answers(), 3U);
}

TEST(ControllerRunner, OnTheRealtimeClockAGapIsAMissNotAStop) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 6);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, options({"lose-state:1@2+2"}), scenario.control_period_s, &fake_now);
  for (std::int64_t k = 0; k < 6; ++k) {
    runner.on_reference(k, r.references[static_cast<std::size_t>(k)]);
    const ControllerRunner::Output out = runner.on_state(r.states[static_cast<std::size_t>(k)]);
    EXPECT_EQ(out.answer != nullptr, k < 2 || k > 3) << "period " << k;
    EXPECT_EQ(out.lost.count, 0);
  }
  EXPECT_EQ(runner.answers(), 4U);
}

TEST(ControllerRunner, AScriptedSwapsFirstStateIsNoGapInLockstep) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 10);
  auto law = make_controller("dsc", scenario);
  ControllerRunner runner(*law, lockstep_options({}, 5), scenario.control_period_s, &fake_now);
  for (std::int64_t k = 7; k < 10; ++k) {  // it subscribed while the loop ran: its first state is 7
    runner.on_reference(k, r.references[static_cast<std::size_t>(k)]);
    const ControllerRunner::Output out = runner.on_state(r.states[static_cast<std::size_t>(k)]);
    EXPECT_NE(out.answer, nullptr) << "period " << k;
    EXPECT_EQ(out.lost.count, 0);
  }
}

TEST(ControllerRunner, AScriptedSwapsControllerAnswersFromItsJoinPeriodOn) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 10);
  auto law = make_controller("dsc", scenario);
  ControllerRunner runner(*law, options({}, 5), scenario.control_period_s, &fake_now);
  for (std::int64_t k = 0; k < 10; ++k) {
    runner.on_reference(k, r.references[static_cast<std::size_t>(k)]);
    EXPECT_EQ(runner.on_state(r.states[static_cast<std::size_t>(k)]).answer != nullptr, k >= 5) << "period " << k;
  }
  EXPECT_EQ(runner.answers(), 5U);
}

TEST(ControllerRunner, AnAppliedTorqueThatWasNotItsAnswerPutsTheLawInTrackingMode) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 10);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, options(), scenario.control_period_s, &fake_now);
  for (std::int64_t k = 0; k < 10; ++k) {
    StateSample s = r.states[static_cast<std::size_t>(k)];
    if (k > 0) s.applied_torque += JointVector::Constant(1.0);  // another law's torque was applied
    runner.on_reference(k, r.references[static_cast<std::size_t>(k)]);
    runner.on_state(s);
  }
  EXPECT_EQ(runner.tracked_periods(), 9U);
}

TEST(ControllerRunner, AStateAllocatesNothing) {
  const Scenario scenario = test::shipped_scenario("default");
  const Recorded r = inproc_run(scenario, 300);
  auto law = make_controller("fadsc", scenario);
  ControllerRunner runner(*law, options({"late:1@100+5", "silent:1@200+5"}), scenario.control_period_s, &fake_now);
  const long before = test::allocation_count();
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    runner.on_reference(static_cast<std::int64_t>(k), r.references[k]);
    runner.on_state(r.states[k]);
  }
  EXPECT_EQ(test::allocation_count(), before);
}

TEST(ControllerRunner, ANonPositivePeriodIsRefused) {
  const Scenario scenario = test::shipped_scenario("default");
  auto law = make_controller("dsc", scenario);
  EXPECT_THROW(ControllerRunner(*law, options(), 0.0, &fake_now), std::invalid_argument);
}

}  // namespace
}  // namespace scara
