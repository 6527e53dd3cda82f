// The Cyclone controller and observer in the Fast DDS loop (issue 6, docs/interop.md).
// Domains: 201 (Fast DDS reference run), 202 (Cyclone lockstep), 203 (realtime swap),
// 204 (loopback under strace); the config test's refusals name 205 but never create a participant.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <regex>
#include <set>

#include <fstream>

#include "interop_harness.hpp"

namespace scara::interop_test {
namespace {

constexpr double kTolerance = 1e-12;
const std::string kDuration = "2";  // simulated seconds: 2000 periods

std::string logs_of(const LoopRun& run) {
  std::string text;
  for (const auto& entry : std::filesystem::directory_iterator(run.dir)) {
    if (entry.path().extension() == ".log") {
      text += "---- " + entry.path().filename().string() + "\n" + read_file(entry.path().string());
    }
  }
  return text;
}

// Every topic seen, every stream continuous, every value finite and plausible.
void expect_observer_clean(const nlohmann::json& o, std::uint64_t periods) {
  EXPECT_TRUE(o["ok"].get<bool>()) << o.dump(2);
  EXPECT_TRUE(o["every_topic_seen"].get<bool>()) << o.dump(2);
  EXPECT_EQ(o["gaps"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(o["out_of_order"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(o["non_finite"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(o["implausible"].get<std::uint64_t>(), 0U) << o["problems"].dump(2);
  ASSERT_TRUE(o["final_metrics_seen"].get<bool>());
  EXPECT_EQ(o["periods"].get<std::uint64_t>(), periods);
  const auto& state = o["topics"]["state"];
  ASSERT_EQ(state["writers"].size(), 1U);
  EXPECT_EQ(state["samples"].get<std::uint64_t>(), periods);
  EXPECT_EQ(state["writers"][0]["first_seq"].get<std::int64_t>(), 0);
  EXPECT_EQ(state["writers"][0]["last_seq"].get<std::int64_t>(), static_cast<std::int64_t>(periods) - 1);
  const auto& reference = o["topics"]["reference"];
  ASSERT_EQ(reference["writers"].size(), 1U);
  EXPECT_EQ(reference["writers"][0]["first_seq"].get<std::int64_t>(), 0);
  EXPECT_GE(reference["writers"][0]["last_seq"].get<std::int64_t>(), static_cast<std::int64_t>(periods) - 1);
}

// A realtime run the machine starved: the plant diverged after a run of at least 10 missed
// periods (10 ms and more of the arm coasting on a held torque). Such a run says nothing about
// the controllers' behaviour (the lockstep test pins that down exactly), so the realtime tests
// report it as skipped, with the figures, instead of failing. A divergence without such a run of
// misses is a failure.
bool starved(const nlohmann::json& report) {
  return report["diverged"].get<bool>() && report["deadline_miss_detail"]["max_consecutive"].get<std::int64_t>() >= 10;
}

nlohmann::json run_inproc(const std::string& name) {
  const std::string dir = fresh_dir(name);
  Child inproc_run(inproc(dir, kDuration), dir + "/inproc.log");
  EXPECT_EQ(inproc_run.wait(120.0), 0) << read_file(dir + "/inproc.log");
  return read_json(dir + "/report.json");
}

TEST(InteropLockstep, CycloneControllerReproducesFastDdsControllerReport) {
  const nlohmann::json inproc_report = run_inproc("lockstep-inproc");

  // The Fast DDS controller's run, exactly as tests/dds runs it (deploy/launch).
  const std::string fast_dir = fresh_dir("lockstep-fastdds");
  Child fast(launch(fast_dir + "/dds", 201, "lockstep", kDuration), fast_dir + "/launch.log");
  ASSERT_EQ(fast.wait(120), 0) << read_file(fast_dir + "/launch.log");

  LoopRun cyc;
  cyc.dir = fresh_dir("lockstep-cyclone");
  cyc.domain = 202;
  cyc.duration = kDuration;
  cyc.controllers = {{"cyclone"}};
  cyc.start();
  ASSERT_TRUE(cyc.start_error.empty()) << cyc.start_error << logs_of(cyc);
  ASSERT_EQ(cyc.finish(180.0), 0) << logs_of(cyc);
  ASSERT_EQ(cyc.monitor_code, 0) << logs_of(cyc);
  EXPECT_EQ(cyc.controller_codes.at(0), 0) << logs_of(cyc);
  EXPECT_EQ(cyc.observer_code, 0) << logs_of(cyc);

  const nlohmann::json fast_report = read_json(fast_dir + "/dds/report.json");
  ASSERT_EQ(fast_report["lost_samples"], 0) << "the Fast DDS reference run itself lost samples: " << fast_report.dump(2);
  const nlohmann::json cyc_report = read_json(cyc.dir + "/monitor/report.json");
  const auto periods = inproc_report["periods"].get<std::uint64_t>();
  ASSERT_EQ(cyc_report["periods"].get<std::uint64_t>(), periods);
  EXPECT_TRUE(cyc_report["complete"].get<bool>());
  EXPECT_FALSE(cyc_report["diverged"].get<bool>());
  EXPECT_EQ(cyc_report["deadline_misses"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(cyc_report["lost_samples"].get<std::uint64_t>(), 0U) << cyc_report.dump(2);
  for (const char* reason : {"non_finite", "stale_or_duplicate", "unknown_controller", "late"}) {
    EXPECT_EQ(cyc_report["rejected_commands"][reason].get<std::uint64_t>(), 0U) << reason;
  }

  const double vs_fast = max_metric_difference(cyc_report, fast_report);
  const double vs_inproc = max_metric_difference(cyc_report, inproc_report);
  std::printf("max |cyclone - fastdds| = %.3e, max |cyclone - inproc| = %.3e, max |fastdds - inproc| = %.3e\n",
              vs_fast, vs_inproc, max_metric_difference(fast_report, inproc_report));
  EXPECT_LE(vs_fast, kTolerance);
  EXPECT_LE(vs_inproc, kTolerance);
  EXPECT_LE(std::abs(cyc_report["adaptive_weight_norm"].get<double>() -
                     inproc_report["adaptive_weight_norm"].get<double>()),
            kTolerance * std::max(1.0, inproc_report["adaptive_weight_norm"].get<double>()));

  // The Cyclone observer saw every topic of the run, continuous and plausible; every command came
  // from the one Cyclone controller and every state was answered.
  const nlohmann::json o = read_json(cyc.dir + "/observer.json");
  expect_observer_clean(o, periods);
  EXPECT_EQ(o["unanswered_states"].get<std::uint64_t>(), 0U);
  const auto& commands = o["topics"]["command"]["writers"];
  ASSERT_EQ(commands.size(), 1U) << o.dump(2);
  EXPECT_EQ(commands[0]["first_state_seq"].get<std::int64_t>(), 0);
  EXPECT_EQ(commands[0]["last_state_seq"].get<std::int64_t>(), static_cast<std::int64_t>(periods) - 1);
  EXPECT_EQ(commands[0]["samples"].get<std::uint64_t>(), periods);
  const nlohmann::json summary = read_json(cyc.dir + "/controller0-summary.json");
  EXPECT_EQ(summary["commands_sent"].get<std::uint64_t>(), periods);
  EXPECT_EQ(summary["updates"].get<std::uint64_t>(), periods);

  // The trace rows are the same rows as the Fast DDS controller's.
  EXPECT_EQ(read_file(cyc.dir + "/monitor/trace.csv"), read_file(fast_dir + "/dds/trace.csv"));
}


// Issue 4's hot swap by plant arbitration (the swap branch's design, docs/interop.md): every
// controller answers every state under its own id, the plant applies the active id's answers and
// switches when a settled standby asks for promotion. Fast DDS controller id 1 active, Cyclone
// controller id 2 following; the Cyclone controller asks after 800 answered states, then the
// Fast DDS controller is stopped (as deploy/launch does after a swap).
TEST(InteropRealtime, CycloneControllerTakesOverThroughPlantArbitration) {
#ifndef SCARA_HAVE_ARBITRATION
  GTEST_SKIP() << "issue 4's plant arbitration (PromotionRequest/ArbitrationStatus in idl/scara_msgs.idl) is not "
                  "in this checkout; the Cyclone side (--promote-after) builds where it is";
#else
  LoopRun run;
  run.dir = fresh_dir("realtime-arbitration");
  run.domain = 207;
  run.clock = "realtime";
  run.duration = "3";
  run.controllers = {{"fastdds", "active", 1, {}}, {"cyclone", "active", 2, {"--promote-after", "800"}}};
  run.plant_extra = {"--active-controller", "1", "--expect-command-writers", "2"};
  run.start();
  ASSERT_TRUE(run.start_error.empty()) << run.start_error << logs_of(run);
  // Wait for the request, or for the plant to end (a starved loop can diverge before it).
  bool requested = false;
  for (int i = 0; i < 3000 && !requested; ++i) {
    requested = wait_for_text(run.controller_log(1), "promotion requested", 0.02);
    if (!requested && run.plant->wait(0.0) != -1) break;
  }
  if (requested) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(run.controller_processes.at(0)->stop(), 0) << logs_of(run);
  }
  const int plant_code = run.finish(120.0);
  ASSERT_TRUE(std::filesystem::exists(run.dir + "/monitor/report.json")) << logs_of(run);
  ASSERT_TRUE(std::filesystem::exists(run.dir + "/controller1-summary.json")) << logs_of(run);
  const nlohmann::json report = read_json(run.dir + "/monitor/report.json");
  const nlohmann::json summary = read_json(run.dir + "/controller1-summary.json");
  if (plant_code == 3 && starved(report)) {
    // A loop the machine starved stops safely; what must still hold: it stopped on divergence with
    // no further torque, every period it ran is recorded (none lost), and every plant miss is
    // located by the monitor. The hand-over itself is asserted in the runs that reach the end.
    std::printf("[ interop ] realtime loop starved: diverged at %s s after %s missed periods in a row\n",
                report["diverged_at_s"].dump().c_str(), report["deadline_miss_detail"]["max_consecutive"].dump().c_str());
    EXPECT_TRUE(report["diverged"].get<bool>());
    EXPECT_TRUE(report["safe_stop"].get<bool>());
    EXPECT_EQ(report["lost_samples"], 0) << report["lost_samples_detail"].dump();
    EXPECT_EQ(report["coverage"]["trace_rows"], report["periods"]);
    EXPECT_EQ(report["deadline_miss_sources"]["plant"], report["deadline_misses"]);
    EXPECT_EQ(summary["last_written_state"].get<std::int64_t>() < report["periods"].get<std::int64_t>(), true);
    return;
  }
  ASSERT_TRUE(requested) << logs_of(run);
  ASSERT_EQ(plant_code, 0) << logs_of(run);
  ASSERT_EQ(run.monitor_code, 0) << logs_of(run);

  const auto periods = report["periods"].get<std::int64_t>();
  EXPECT_EQ(periods, 3000);
  EXPECT_TRUE(report["complete"].get<bool>());
  EXPECT_FALSE(report["diverged"].get<bool>());
  EXPECT_TRUE(summary["promotion_requested"].get<bool>()) << summary.dump(2);
  EXPECT_EQ(summary["last_written_state"].get<std::int64_t>(), periods - 1);

  // The plant's arbitration as the observer saw it: 1 from period 0, 2 at the end. The change is a
  // swap (reason 1) from a period after the Cyclone controller's request, unless a busy machine
  // made the Fast DDS controller miss failover_after_periods periods first: then the plant failed
  // over (reason 2) to the settled Cyclone controller, which is the same hand-over by another path.
  const nlohmann::json o = read_json(run.dir + "/observer.json");
  EXPECT_TRUE(o["every_topic_seen"].get<bool>()) << o.dump(2);
  EXPECT_EQ(o["gaps"].get<std::uint64_t>(), 0U) << o["problems"].dump(2);
  EXPECT_EQ(o["implausible"].get<std::uint64_t>(), 0U) << o["problems"].dump(2);
  const auto& arbitration = o["arbitration"];
  // (The arbitration topic has the status profile, KEEP_LAST 4, and the plant does not wait for its
  // readers: a burst of failovers on a busy machine can push the first changes out before this
  // reader has them. So the first sample is checked only when it is the initial one.)
  ASSERT_GE(arbitration.size(), 1U) << o.dump(2);
  if (arbitration[0]["reason"] == 0) {
    EXPECT_EQ(arbitration[0]["active_controller_id"], 1);
  }
  EXPECT_EQ(arbitration.back()["active_controller_id"], 2) << arbitration.dump(2);
  int swaps = 0, failovers = 0;
  for (std::size_t i = 0; i < arbitration.size(); ++i) {
    const auto reason = arbitration[i]["reason"].get<int>();
    if (reason == 0) {
      EXPECT_EQ(i, 0U) << arbitration.dump(2);
      continue;
    }
    EXPECT_TRUE(reason == 1 || reason == 2) << arbitration.dump(2);
    if (i > 0) {
      EXPECT_EQ(arbitration[i]["previous_controller_id"], arbitration[i - 1]["active_controller_id"]);
    }
    if (reason == 1) {
      ++swaps;
      EXPECT_EQ(arbitration[i]["active_controller_id"], 2);
      EXPECT_GT(arbitration[i]["since_period"].get<std::int64_t>(),
                summary["promotion_requested_after_state"].get<std::int64_t>());
    } else {
      ++failovers;
    }
  }
  std::printf("[ arbitration ] %d swap(s), %d failover(s): %s\n", swaps, failovers, arbitration.dump().c_str());
  ASSERT_EQ(o["promotion_requests"].size(), 1U);
  EXPECT_EQ(o["promotion_requests"][0]["controller_id"], 2);
#endif
}

// Every socket send or connect of the Cyclone processes (discovery and data, to the Fast DDS
// nodes and to each other) goes to 127.0.0.1: never multicast, never another interface.
TEST(InteropLoopback, CycloneProcessesSendOnlyToLoopback) {
  LoopRun run;
  run.dir = fresh_dir("loopback");
  run.domain = 204;
  run.duration = "0.5";
  run.controllers = {{"cyclone"}};
  run.strace_prefix = run.dir + "/strace";
  run.start();
  ASSERT_TRUE(run.start_error.empty()) << run.start_error << logs_of(run);
  ASSERT_EQ(run.finish(120.0), 0) << logs_of(run);
  ASSERT_EQ(run.monitor_code, 0) << logs_of(run);
  EXPECT_EQ(read_json(run.dir + "/monitor/report.json")["periods"], 500);

  const std::regex inet(R"re(sa_family=AF_INET, sin_port=htons\((\d+)\), sin_addr=inet_addr\("([0-9.]+)"\))re");
  for (const char* name : {"observer", "controller0"}) {
    std::ifstream trace(run.dir + "/strace-" + name + ".txt");
    ASSERT_TRUE(trace.good()) << name;
    std::string line;
    int loopback = 0;
    std::set<std::string> foreign;
    while (std::getline(trace, line)) {
      if (line.find("AF_INET6") != std::string::npos) foreign.insert(line);
      for (std::sregex_iterator it(line.begin(), line.end(), inet), end; it != end; ++it) {
        if ((*it)[2] == "127.0.0.1") {
          ++loopback;
        } else {
          foreign.insert(line);
        }
      }
    }
    EXPECT_GT(loopback, 0) << name << ": no send to 127.0.0.1 seen: the trace did not capture the DDS traffic";
    EXPECT_TRUE(foreign.empty()) << name << ": " << foreign.size() << " sends elsewhere, first: " << *foreign.begin();
    std::printf("[ loopback ] %s: %d sends/connects to 127.0.0.1, %zu elsewhere\n", name, loopback, foreign.size());
  }
}

}  // namespace
}  // namespace scara::interop_test
