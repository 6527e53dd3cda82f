// Bumpless under real timing (docs/deployment.md "Bumpless under real timing"): no swap, failover
// or standby-served period jolts the arm, in realtime (idle and beside stress-ng --cpu 2), and the
// late fault that reproduces the realtime symptom gives the same run in lockstep as in-process.
// The bound of a switch: the largest |Δτ| after it over the laws' own level, max(2 p99, max) of
// |Δτ| before and after (the event's smoothness.ratio), at most 1 on every joint. Domains 131..138;
// every process is stopped by its own process group.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <sstream>
#include <thread>
#include <vector>

#include "bumpless_checks.hpp"
#include "process.hpp"

namespace scara::test {
namespace {

// The run's (last) failover event, or nullptr.
const nlohmann::json* failover_of(const nlohmann::json& report) {
  const nlohmann::json* failover = nullptr;
  for (const auto& e : report["arbitration"]["events"]) {
    if (e["kind"] == "failover") failover = &e;
  }
  return failover;
}

// stress-ng --cpu 2 beside the run, in its own process group (stopped by the destructor).
std::unique_ptr<Child> hog(const std::string& dir) {
  return std::make_unique<Child>(std::vector<std::string>{"stress-ng", "--cpu", "2", "--timeout", "120s", "--quiet"},
                                 dir + "/stress-ng.log", false);
}

// Realtime, 25 s, FADSC active and a DSC standby, 8 deploy/swap --to-id requests alternating
// between them, one every 2.8 s of the plant's periods (so that each switch has its 1000 periods
// before and, but for the last, its 1600 after). Each request goes to the controller that is not
// active at that moment: on this shared machine a host stall of F = 5 periods right after a switch
// makes the plant fail over back to the old active (a fresh-clone CI saw it 103 periods after a
// swap). That failover is the arbiter doing its job; it is an event like the swaps, and it too
// must be bumpless.
void alternating_swaps(const std::string& name, int domain, bool beside_stress) {
  const std::string dir = fresh_dir(name);
  std::unique_ptr<Child> stress = beside_stress ? hog(dir) : nullptr;
  Child run(launch(dir + "/run", domain, "realtime", "25", {"--controller", "fadsc", "--standby", "dsc"}),
            dir + "/launch.log");
  for (int n = 0; n < 8; ++n) {
    ASSERT_TRUE(wait_for_periods(dir + "/run", 1500 + 2800 * n, 90, run)) << read_file(dir + "/launch.log");
    const int to = live_plant(dir + "/run").value("active_controller", 1) == 2 ? 1 : 2;
    Child swap({"python3", kSource + "/deploy/swap", "--out", dir + "/run", "--to-id", std::to_string(to)},
               dir + "/swap-" + std::to_string(n) + ".log");
    ASSERT_EQ(swap.wait(60), 0) << read_file(dir + "/swap-" + std::to_string(n) + ".log");
  }
  ASSERT_EQ(run.wait(120), 0) << read_file(dir + "/launch.log");
  stress.reset();
  const nlohmann::json report = read_json(dir + "/run/report.json");
  EXPECT_EQ(report["periods"], 25000);
  const nlohmann::json& events = report["arbitration"]["events"];
  const auto swaps = std::count_if(events.begin(), events.end(), [](const nlohmann::json& e) { return e["kind"] == "swap"; });
  EXPECT_EQ(swaps, 8) << report["arbitration"].dump(1);
  const double joint4_bound = joint4_stick_slip_bound();
  for (const auto& e : events) {
    EXPECT_TRUE(e["kind"] == "swap" || e["kind"] == "failover") << e.dump(1);
    expect_bumpless(e, e["kind"].get<std::string>() + " at period " + e["period"].dump(), joint4_bound);
  }
  std::printf("[ bumpless ] %s: misses %s, slew-limited periods %s, failovers (host stalls) %zu\n", name.c_str(),
              report["deadline_misses"].dump().c_str(), report["arbitration"]["slew_limited_periods"].dump().c_str(),
              events.size() - static_cast<std::size_t>(swaps));
}

TEST(Bumpless, RealtimeSwapsBetweenRunningControllersNeverJoltTheArm) { alternating_swaps("bumpless/swaps", 131, false); }

TEST(Bumpless, RealtimeSwapsBesideStressNgNeverJoltTheArm) { alternating_swaps("bumpless/swaps_stress", 132, true); }

// Realtime, 15 s, DSC active and a FADSC standby (the worst wind-up case: FADSC would adapt to
// DSC's errors in the shadow), the active SIGKILLed at 12 s. Before the failover, standby-served
// periods (late answers) move the arm no more than DSC itself does in-process; the failover is
// bumpless.
void failover_after_dsc(const std::string& name, int domain, bool beside_stress) {
  const std::string dir = fresh_dir(name);
  Child in(inproc(dir + "/inproc", "15", {"--controller", "dsc"}), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0) << read_file(dir + "/inproc.log");
  std::unique_ptr<Child> stress = beside_stress ? hog(dir) : nullptr;
  Child run(launch(dir + "/run", domain, "realtime", "15", {"--controller", "dsc", "--standby", "fadsc"}),
            dir + "/launch.log");
  ASSERT_TRUE(wait_for_periods(dir + "/run", 12000, 90, run)) << read_file(dir + "/launch.log");
  const nlohmann::json pids = read_json(dir + "/run/pids.json");
  pid_t victim = -1;
  for (const auto& c : pids["controllers"]) {
    if (c["id"] == 1) victim = c["pid"].get<pid_t>();
  }
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  EXPECT_EQ(run.wait(120), 1) << "a controller died: the run completes and says so\n" << read_file(dir + "/launch.log");
  stress.reset();
  const nlohmann::json report = read_json(dir + "/run/report.json");
  const nlohmann::json* failover = failover_of(report);
  ASSERT_NE(failover, nullptr) << report["arbitration"].dump(1);
  EXPECT_EQ((*failover)["to"], 2);
  const std::int64_t switch_period = (*failover)["smoothness"]["switch_period"].get<std::int64_t>();
  EXPECT_GE(switch_period, 12000);
  // Before the failover: every standby-served period stayed within DSC's own changes.
  const auto realtime = trace_torques(dir + "/run/trace.csv");
  const auto alone = trace_torques(dir + "/inproc/trace.csv");
  const auto before = max_change(realtime, 100, switch_period);
  const auto dsc_alone = max_change(alone, 100, switch_period);
  for (int j = 0; j < 4; ++j) {
    EXPECT_LE(before[j], 2.0 * dsc_alone[j] + 2.0)
        << "joint " << j + 1 << ": periods 100 .. " << switch_period << " (served by the standby: "
        << report["arbitration"]["served_by_standby"] << ")";
  }
  // The 100 periods after the switch, against the laws' level; then the event's own 500-period
  // ratio, with joint 4's stick-slip allowance (the breakaway of the joint DSC left stuck is a
  // stick-slip event of the size FADSC makes on its own; docs/deployment.md).
  const auto after = max_change(realtime, switch_period, switch_period + 100);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_LE(after[j], (*failover)["smoothness"]["level"][j].get<double>()) << "joint " << j + 1;
  }
  std::printf("[ bumpless ] %s: 500-period ratio %s\n", name.c_str(), (*failover)["smoothness"]["ratio"].dump().c_str());
  expect_bumpless(*failover, name, joint4_stick_slip_bound());
  std::printf("[ bumpless ] %s: failover at %lld, served by standby %s, misses %s\n", name.c_str(),
              static_cast<long long>(switch_period), report["arbitration"]["served_by_standby"].dump().c_str(),
              report["deadline_misses"].dump().c_str());
}

TEST(Bumpless, RealtimeFailoverOntoAFadscStandbyAfterDscRan12sIsBumpless) {
  failover_after_dsc("bumpless/failover", 133, false);
}

TEST(Bumpless, RealtimeFailoverBesideStressNgIsBumpless) { failover_after_dsc("bumpless/failover_stress", 134, true); }

// Realtime, the failover of the deterministic test below (the active DSC falls silent at period
// 10000 for good, FADSC takes over): ratio <= 1 on joints 1-3. Joint 4, stuck in DSC's static
// friction for 10 s, must break away once FADSC drives it, some 200 periods after the switch, and
// then stick-slips as FADSC does on its own: every such event is a |dtau| of 45-60 N·m, so its
// 500-period ratio compares two events of the same size (0.61 in-process, up to 1.12 over a sweep
// of the switch period; docs/deployment.md). Asserted for joint 4: ratio <= 1 or no |dtau| beyond
// the stick-slip bound f_s - f_c, and the 100 periods after the switch within the level.
void realtime_failover_after_10s(const std::string& name, int domain, bool beside_stress) {
  const std::string dir = fresh_dir(name);
  std::unique_ptr<Child> stress = beside_stress ? hog(dir) : nullptr;
  Child run(launch(dir + "/run", domain, "realtime", "15",
                   {"--controller", "dsc", "--standby", "fadsc", "--fault", "silent:1@10000+5000"}),
            dir + "/launch.log");
  ASSERT_EQ(run.wait(120), 0) << read_file(dir + "/launch.log");
  stress.reset();
  const nlohmann::json report = read_json(dir + "/run/report.json");
  const nlohmann::json* failover = failover_of(report);
  ASSERT_NE(failover, nullptr) << report["arbitration"].dump(1);
  const nlohmann::json& s = (*failover)["smoothness"];
  const auto tau = trace_torques(dir + "/run/trace.csv");
  expect_bumpless(*failover, name, joint4_stick_slip_bound());
  const std::int64_t at = s["switch_period"].get<std::int64_t>();
  EXPECT_LE(max_change(tau, at, at + 100)[3], s["level"][3].get<double>())
      << "joint 4, the 100 periods after the switch " << s.dump(1);
  std::printf("[ bumpless ] %s: ratio %s\n", name.c_str(), s["ratio"].dump().c_str());
}

TEST(Bumpless, RealtimeFailoverOntoFadscAfterDscRan10s) { realtime_failover_after_10s("bumpless/failover_10s_rt", 138, false); }

// The stick-slip bound the realtime tests allow joint 4 (bumpless_checks.hpp) holds for every law
// on its own: over 30 s in-process on both trajectories, no joint-4 |dtau| after period 1000
// exceeds f_s - f_c (FADSC reaches 61.0 N·m, CTC 41.8, DSC, which leaves the joint stuck, 4.7).
TEST(Bumpless, EveryLawsOwnJoint4StickSlipStaysWithinTheStickSlipBound) {
  const std::string dir = fresh_dir("bumpless/stick_slip_bound");
  const double bound = joint4_stick_slip_bound();
  EXPECT_NEAR(bound, 84.0, 1e-9) << "f_s - f_c of joint 4 in deploy/scenarios/default.yaml";
  for (const std::string law : {"fadsc", "dsc", "ctc"}) {
    for (const std::string trajectory : {"1", "2"}) {
      const std::string out = dir + "/" + law + "-" + trajectory;
      Child in(inproc(out, "30", {"--controller", law, "--trajectory", trajectory}), out + ".log");
      ASSERT_EQ(in.wait(60), 0) << read_file(out + ".log");
      const auto tau = trace_torques(out + "/trace.csv");
      const double worst = max_change(tau, 1000, static_cast<std::int64_t>(tau.size()))[3];
      std::printf("[ bumpless ] %s, trajectory %s: joint 4's largest |dtau| %.2f N·m (bound %.1f)\n", law.c_str(),
                  trajectory.c_str(), worst, bound);
      EXPECT_LE(worst, bound) << law << " trajectory " << trajectory;
    }
  }
}

// The deterministic modes: lockstep equals in-process to the last bit, and the bound holds.
void lockstep_equals_inproc(const std::string& name, int domain, const std::string& duration,
                            const std::vector<std::string>& options, const std::string& expected_kind) {
  const std::string dir = fresh_dir(name);
  Child in(inproc(dir + "/inproc", duration, options), dir + "/inproc.log");
  ASSERT_EQ(in.wait(90), 0) << read_file(dir + "/inproc.log");
  Child run(launch(dir + "/lockstep", domain, "lockstep", duration, options), dir + "/launch.log");
  ASSERT_EQ(run.wait(240), 0) << read_file(dir + "/launch.log");
  const nlohmann::json a = read_json(dir + "/inproc/report.json");
  const nlohmann::json b = read_json(dir + "/lockstep/report.json");
  EXPECT_EQ(a["joints"], b["joints"]) << "lockstep equals in-process to the last bit";
  EXPECT_EQ(a["rejected_commands"], b["rejected_commands"]);
  EXPECT_EQ(a["arbitration"]["served_by_standby"], b["arbitration"]["served_by_standby"]);
  EXPECT_EQ(a["arbitration"]["slew_limited_periods"], b["arbitration"]["slew_limited_periods"]);
  EXPECT_TRUE(read_file(dir + "/inproc/trace.csv") == read_file(dir + "/lockstep/trace.csv")) << "trace.csv differs";
  for (const nlohmann::json* r : {&a, &b}) {
    const nlohmann::json& events = (*r)["arbitration"]["events"];
    ASSERT_EQ(events.size(), 1U) << events.dump(1);
    EXPECT_EQ(events[0]["kind"], expected_kind);
    expect_bumpless(events[0], (*r)["clock"].get<std::string>() + " " + expected_kind);
  }
  EXPECT_EQ(a["arbitration"]["events"][0]["smoothness"]["ratio"], b["arbitration"]["events"][0]["smoothness"]["ratio"]);
}

TEST(Bumpless, LateOldAnswersDuringABlendLockstepEqualsInprocAndTheBoundHolds) {
  // The swap is at 3000 (J + S); its blend lasts to 3500; the old active's answers 3100 .. 3119 come late.
  lockstep_equals_inproc("bumpless/late_blend", 135, "6",
                         {"--controller", "fadsc", "--swap-at", "2:dsc", "--fault", "late:1@3100+20"}, "swap");
}

TEST(Bumpless, LateActiveAnswersServedByAStandbyLockstepEqualsInprocAndTheBoundHolds) {
  // 20 late answers of the active DSC: FADSC serves from 5000 and takes over after 5 periods.
  lockstep_equals_inproc("bumpless/late_standby", 136, "8",
                         {"--controller", "dsc", "--standby", "fadsc", "--fault", "late:1@5000+20"}, "failover");
}

TEST(Bumpless, FailoverOntoFadscAfterDscRan10sLockstepEqualsInprocAndTheBoundHolds) {
  lockstep_equals_inproc("bumpless/failover_10s", 137, "15",
                         {"--controller", "dsc", "--standby", "fadsc", "--fault", "silent:1@10000+5000"}, "failover");
}

}  // namespace
}  // namespace scara::test
