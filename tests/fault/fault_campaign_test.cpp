// The fault campaign, part 1 (docs/fault-campaign.md): during a realtime run of the deployment
// (deploy/launch --clock realtime, active fadsc + standby fadsc, 4 s), each process in turn is
// SIGKILLed, or SIGSTOPped for 200 ms and then SIGCONTed, by its pid. Each test asserts what the
// system does, that the monitor's trace lost no valid sample when the monitor survived (one
// complete, finite row per period the plant ran: periods 0..N-1), that the error lines name the
// process and the signal, and that no process group of the run is left. Then a rogue publisher
// floods the command topic with non-finite, stale, unknown-id and out-of-range commands.
// Domains 150..162. Assertions are on counts, sequences and trace integrity, never on speed.
#include <signal.h>

#include <cstdio>

#include "fault_support.hpp"

namespace scara::test {
namespace {

constexpr std::int64_t kPeriods = 4000;  // 4 s at 1 kHz

enum class Victim { kPlant, kTrajgen, kMonitor, kActive, kStandby };

const char* victim_name(Victim v) {
  switch (v) {
    case Victim::kPlant: return "plant";
    case Victim::kTrajgen: return "trajgen";
    case Victim::kMonitor: return "monitor";
    case Victim::kActive: return "active controller";
    case Victim::kStandby: return "standby controller";
  }
  return "?";
}

struct Outcome {
  std::string dir, log;
  int code = -1;
  double exit_after_s = 0.0;  // signal -> launcher exit (printed; only bounded very loosely)
  std::int64_t at = 0;        // the plant's period count when the fault was injected
  int victim_id = -1, active = -1;
  pid_t victim = -1;
  nlohmann::json report;
  TraceCheck trace;
};

Outcome inject(const std::string& name, int domain, Victim victim, int sig, int stop_ms = 200) {
  Outcome o;
  o.dir = fresh_dir("fault/" + name);
  Child dds(launch(o.dir, domain, "realtime", "4", {"--controller", "fadsc", "--standby", "fadsc"}),
            o.dir + "/launch.log");
  EXPECT_TRUE(wait_for_text(o.dir + "/plant.log", "starting the loop", 60)) << read_file(o.dir + "/launch.log");
  const auto live = wait_for_periods(o.dir, 1000, 30);  // past standby_eligible_after: the standby may serve
  EXPECT_TRUE(live.is_object()) << read_file(o.dir + "/launch.log");
  if (!live.is_object()) return o;
  o.at = live["periods"].get<std::int64_t>();
  o.active = live["active_controller"].get<int>();
  const auto pids = read_json(o.dir + "/pids.json");
  switch (victim) {
    case Victim::kPlant: o.victim = pids["plant"].get<pid_t>(); break;
    case Victim::kTrajgen: o.victim = pids["trajgen"].get<pid_t>(); break;
    case Victim::kMonitor: o.victim = pids["monitor"].get<pid_t>(); break;
    case Victim::kActive:
    case Victim::kStandby:
      for (const auto& c : pids["controllers"]) {
        const bool is_active = c["id"].get<int>() == o.active;
        if (is_active == (victim == Victim::kActive)) {
          o.victim = c["pid"].get<pid_t>();
          o.victim_id = c["id"].get<int>();
        }
      }
      break;
  }
  EXPECT_GT(o.victim, 0);
  if (o.victim <= 0) return o;
  const std::vector<pid_t> groups = [&] {
    auto g = run_pids(o.dir);
    g.push_back(dds.pid());
    return g;
  }();
  const auto hit = std::chrono::steady_clock::now();
  if (sig == SIGKILL) {
    EXPECT_EQ(::kill(o.victim, SIGKILL), 0);
  } else {
    EXPECT_EQ(::kill(o.victim, SIGSTOP), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(stop_ms));
    EXPECT_EQ(::kill(o.victim, SIGCONT), 0);
  }
  o.code = dds.wait(150);
  o.exit_after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - hit).count();
  EXPECT_NE(o.code, -1) << "the launcher hung";
  if (o.code == -1) dds.stop();
  EXPECT_TRUE(nothing_left(groups));
  o.log = read_file(o.dir + "/launch.log");
  o.report = try_json(o.dir + "/report.json");
  o.trace = check_trace(o.dir + "/trace.csv", /*allow_partial_last=*/victim == Victim::kMonitor && sig == SIGKILL);
  const auto& r = o.report;
  std::printf("[ fault ] %s %s at period %lld: launcher exit %d (%.1f s after the signal); periods %s, misses %s "
              "(longest run %s), lost samples %s, trace rows %lld%s, failovers %s, served by standby %s\n",
              victim_name(victim), sig == SIGKILL ? "SIGKILL" : "SIGSTOP", static_cast<long long>(o.at), o.code,
              o.exit_after_s, r.is_object() ? r["periods"].dump().c_str() : "-",
              r.is_object() ? r.value("deadline_misses", nlohmann::json()).dump().c_str() : "-",
              r.is_object() && r.contains("deadline_miss_detail") && r["deadline_miss_detail"].is_object()
                  ? r["deadline_miss_detail"]["max_consecutive"].dump().c_str() : "-",
              r.is_object() ? r.value("lost_samples", nlohmann::json()).dump().c_str() : "-",
              static_cast<long long>(o.trace.rows), o.trace.problem.empty() ? "" : (" PROBLEM " + o.trace.problem).c_str(),
              r.is_object() && r.contains("arbitration") ? std::to_string(r["arbitration"]["failovers"].size()).c_str() : "-",
              r.is_object() && r.contains("arbitration") ? r["arbitration"]["served_by_standby"].dump().c_str() : "-");
  std::istringstream lines(read_file(o.dir + "/launch.log"));
  for (std::string line; std::getline(lines, line);) {
    if (line.find("unexpectedly") != std::string::npos || line.find("failed (") != std::string::npos) {
      std::printf("[ fault ]   launcher: %s\n", line.c_str());
    }
  }
  return o;
}

// A run the plant completed (or, on a starved 2-core machine, stopped safely on divergence after
// counted misses: then its figures must still be right for the periods that ran).
std::int64_t periods_run(const nlohmann::json& r) {
  const auto n = r["periods"].get<std::int64_t>();
  if (n != kPeriods) {
    EXPECT_TRUE(r["diverged"].get<bool>() && r["safe_stop"].get<bool>()) << r.dump(1).substr(0, 2000);
  }
  return n;
}

// "No valid sample was lost from the trace": one complete finite row per period the plant ran.
void expect_full_trace(const Outcome& o) {
  ASSERT_TRUE(o.report.is_object()) << o.log;
  const auto n = periods_run(o.report);
  EXPECT_TRUE(o.trace.problem.empty()) << o.trace.problem;
  EXPECT_EQ(o.trace.rows, n) << "trace rows vs the plant's periods";
  EXPECT_EQ(o.report["lost_samples"], 0);
  EXPECT_EQ(o.report["coverage"]["trace_rows"].get<std::int64_t>(), n);
  EXPECT_TRUE(o.report["plant_final_report"].get<bool>());
}

std::string unexpected_line(const std::string& what, pid_t pid, const std::string& how) {
  return what + " (pid " + std::to_string(pid) + ") ended unexpectedly: " + how;
}

TEST(FaultCampaign, SigkillPlantLauncherStopsEveryoneAndMonitorReportsTheFinalReportMissing) {
  const Outcome o = inject("kill_plant", 150, Victim::kPlant, SIGKILL);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.log.find(unexpected_line("scara_plant", o.victim, "killed by signal 9 (SIGKILL)")), std::string::npos)
      << o.log;
  EXPECT_NE(o.log.find("without its final report; stopping every process"), std::string::npos) << o.log;
  // At once: not after the monitor's 15 s + 6 s waits for final figures that cannot come.
  EXPECT_LT(o.exit_after_s, 15.0);
  ASSERT_TRUE(o.report.is_object()) << o.log;
  EXPECT_FALSE(o.report["plant_final_report"].get<bool>());
  EXPECT_FALSE(o.report["complete"].get<bool>());
  // The plant's own figures are unknown without its final report: null, not 0 (issue 13).
  for (const char* key : {"deadline_misses", "rejected_commands", "loop_latency_us", "deadline_miss_detail",
                          "release_slips"}) {
    EXPECT_TRUE(o.report[key].is_null()) << key << ": " << o.report[key].dump();
  }
  const std::string monitor_log = read_file(o.dir + "/monitor.log");
  EXPECT_NE(monitor_log.find("stopped before the plant's final report arrived"), std::string::npos) << monitor_log;
  // The trace holds every period the monitor could complete, contiguous from 0, all finite.
  EXPECT_TRUE(o.trace.problem.empty()) << o.trace.problem;
  EXPECT_GE(o.trace.rows, o.at - 300);  // the rows recorded up to the kill (a few may still be in the ring)
  EXPECT_EQ(o.report["coverage"]["trace_rows"].get<std::int64_t>(), o.trace.rows);
}

TEST(FaultCampaign, SigstopPlantShowsLateStatesAndRecoversWithTheFullTrace) {
  const Outcome o = inject("stop_plant", 151, Victim::kPlant, SIGSTOP);
  ASSERT_TRUE(o.report.is_object()) << o.log;
  // After SIGCONT the plant re-anchors its schedule instead of running the ~200 overdue periods
  // back to back (which the controllers could not answer: the held torques made the arm diverge).
  // The stop is one slip of about 200 periods; further small slips can come from the machine's load.
  EXPECT_EQ(o.code, 0) << o.log;
  EXPECT_FALSE(o.report["diverged"].get<bool>()) << o.log;
  EXPECT_GE(o.report["release_slips"]["count"].get<std::int64_t>(), 1);
  EXPECT_GE(o.report["release_slips"]["slipped_periods"].get<std::int64_t>(), 150);
  EXPECT_LT(o.report["deadline_misses"].get<std::int64_t>(), 150) << "the stop must not come back as a burst of misses";
  expect_full_trace(o);
  EXPECT_TRUE(o.report["complete"].get<bool>());
  // Located in time: one late state arrival carries the stop (~200 ms), the plant woke that late.
  EXPECT_GE(o.report["deadline_miss_sources"]["state_late"].get<std::int64_t>(), 1);
  EXPECT_GE(o.report["arrivals"]["state"]["interarrival_us"]["max"].get<double>(), 150'000.0);
  EXPECT_GE(o.report["plant_wake_jitter_us"]["max"].get<double>(), 150'000.0);
  EXPECT_EQ(o.report["deadline_miss_sources"]["state_gap"], 0);
}

TEST(FaultCampaign, SigkillTrajgenStarvesTheControllersMissesAreCountedAndReported) {
  const Outcome o = inject("kill_trajgen", 152, Victim::kTrajgen, SIGKILL);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.log.find(unexpected_line("scara_trajgen", o.victim, "killed by signal 9 (SIGKILL)")), std::string::npos)
      << o.log;
  ASSERT_TRUE(o.report.is_object()) << o.log;
  const auto n = o.report["periods"].get<std::int64_t>();
  EXPECT_TRUE(o.report["plant_final_report"].get<bool>());
  // Without references the controllers cannot answer: after the lookahead every period is a miss
  // (the plant holds the last torque) until the run ends or the arm diverges and stops safely.
  const auto misses = o.report["deadline_misses"].get<std::int64_t>();
  EXPECT_GE(misses, n - o.at - 400) << "periods after the kill should be misses";
  EXPECT_GE(o.report["deadline_miss_detail"]["max_consecutive"].get<std::int64_t>(), (n - o.at) / 2);
  if (n != kPeriods) {
    EXPECT_TRUE(o.report["diverged"].get<bool>() && o.report["safe_stop"].get<bool>());
  }
  // The trace: every period that had a reference, contiguous from 0; the rest counted as lost.
  EXPECT_TRUE(o.trace.problem.empty()) << o.trace.problem;
  EXPECT_GE(o.trace.rows, o.at);
  EXPECT_EQ(o.report["lost_samples_detail"]["reference"].get<std::int64_t>(), n - o.trace.rows);
  EXPECT_FALSE(o.report["complete"].get<bool>() && o.trace.rows < n);
}

TEST(FaultCampaign, SigstopTrajgenCostsCountedMissesThenTheCommandLossStop) {
  const Outcome o = inject("stop_trajgen", 153, Victim::kTrajgen, SIGSTOP);
  ASSERT_TRUE(o.report.is_object()) << o.log;
  expect_full_trace(o);
  // The lookahead (32 periods) covers the start of the stop; the rest of ~200 ms is missed, far
  // beyond the command-loss budget (H + R = 70 periods): the plant holds, ramps and latches a stop
  // (docs/loop-decisions.md) instead of holding one torque for the rest of the stall.
  const auto longest = o.report["deadline_miss_detail"]["max_consecutive"].get<std::int64_t>();
  EXPECT_GE(longest, 100);
  const auto& loss = o.report["command_loss"];
  const auto budget = loss["hold_periods"].get<std::int64_t>() + loss["ramp_periods"].get<std::int64_t>();
  if (longest > budget) {
    EXPECT_TRUE(loss["safe_stop"].get<bool>()) << loss.dump();
    EXPECT_GE(loss["safe_stop_period"].get<std::int64_t>(), o.at);
    EXPECT_TRUE(o.report["safe_stop"].get<bool>());
    EXPECT_EQ(o.code, 3) << "a latched stop is the plant's safe-stop status (docs/exit-codes.md)";
  }
  EXPECT_EQ(o.report["deadline_miss_sources"]["plant"], o.report["deadline_misses"]);
}

TEST(FaultCampaign, SigkillMonitorLoopCarriesOnTraceReadableToTheLastCompleteRow) {
  const Outcome o = inject("kill_monitor", 154, Victim::kMonitor, SIGKILL);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.log.find(unexpected_line("scara_monitor", o.victim, "killed by signal 9 (SIGKILL)")),
            std::string::npos)
      << o.log;
  // The plant ran to the end: its own status file has the final figures.
  const auto live = try_json(o.dir + "/live_plant.json");
  ASSERT_TRUE(live.is_object());
  EXPECT_TRUE(live["final"].get<bool>());
  ASSERT_TRUE(o.report.is_object()) << o.log;  // the launcher's minimal report from the plant's status
  EXPECT_FALSE(o.report["complete"].get<bool>());
  EXPECT_NE(o.report.value("note", std::string()).find("the monitor wrote no report"), std::string::npos);
  EXPECT_EQ(o.report["periods"], live["periods"]);
  EXPECT_TRUE(o.trace.problem.empty()) << o.trace.problem;
  EXPECT_GE(o.trace.rows, o.at - 400);
}

TEST(FaultCampaign, SigstopMonitorWithinTheHistoryLosesNoSample) {
  const Outcome o = inject("stop_monitor", 155, Victim::kMonitor, SIGSTOP);
  ASSERT_TRUE(o.report.is_object()) << o.log;
  if (o.code != 0) {
    EXPECT_TRUE(o.report["diverged"].get<bool>()) << o.log;
  }
  expect_full_trace(o);
  EXPECT_TRUE(o.report["complete"].get<bool>());
}

TEST(FaultCampaign, SigstopMonitorBeyondTheHistoryCountsAndLocatesTheLostSamples) {
  // 600 ms > the writers' KEEP_LAST 256 periods: some samples are gone before the monitor reads.
  const Outcome o = inject("stop_monitor_long", 156, Victim::kMonitor, SIGSTOP, 600);
  ASSERT_TRUE(o.report.is_object()) << o.log;
  const auto n = o.report["periods"].get<std::int64_t>();
  const auto lost = o.report["lost_samples_detail"]["state"].get<std::int64_t>();
  const auto rows = o.report["coverage"]["trace_rows"].get<std::int64_t>();
  // Every period is a recorded row or a counted lost one (a period may lack its state, its
  // reference or both); the loss is located after the stop.
  const auto lost_any = o.report["lost_samples"].get<std::int64_t>();
  EXPECT_LE(rows + lost, n);
  EXPECT_GE(rows + lost_any, n);
  EXPECT_EQ(o.trace.rows, o.report["lost_samples_detail"]["first_missing_state"].get<std::int64_t>())
      << "the trace is contiguous up to the first lost period";
  EXPECT_GT(lost, 0);
  EXPECT_GE(o.report["lost_samples_detail"]["first_missing_state"].get<std::int64_t>(), o.at - 300);
  EXPECT_FALSE(o.report["complete"].get<bool>() && lost > 0);
  EXPECT_EQ(o.code == 0, lost == 0) << "a run with lost samples must not end with status 0\n" << o.log;
  std::printf("[ fault ] monitor SIGSTOP 600 ms: %lld rows + %lld lost states = %lld periods, first missing %s\n",
              static_cast<long long>(rows), static_cast<long long>(lost), static_cast<long long>(n),
              o.report["lost_samples_detail"]["first_missing_state"].dump().c_str());
}

void expect_failover(const Outcome& o) {
  const nlohmann::json* takeover = nullptr;
  for (const auto& e : o.report["arbitration"]["failovers"]) {
    if (e["from"].get<int>() == o.victim_id && e["last_from_period"].get<std::int64_t>() >= o.at - 300) takeover = &e;
  }
  ASSERT_NE(takeover, nullptr) << o.report["arbitration"].dump(1);
  EXPECT_NE(o.report["arbitration"]["active_controller_final"].get<int>(), o.victim_id);
  std::printf("[ fault ]   takeover %s\n", takeover->dump().c_str());
}

TEST(FaultCampaign, SigkillActiveControllerStandbyTakesOver) {
  const Outcome o = inject("kill_active", 157, Victim::kActive, SIGKILL);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.log.find("scara_controller id " + std::to_string(o.victim_id) + " (fadsc, pid " +
                       std::to_string(o.victim) + ") ended unexpectedly: killed by signal 9 (SIGKILL)"),
            std::string::npos)
      << o.log;
  expect_full_trace(o);
  expect_failover(o);
}

TEST(FaultCampaign, SigstopActiveControllerStandbyTakesOverAndKeepsControl) {
  const Outcome o = inject("stop_active", 158, Victim::kActive, SIGSTOP);
  if (o.code != 0) {
    EXPECT_TRUE(o.report["diverged"].get<bool>()) << o.log;
  }
  expect_full_trace(o);
  expect_failover(o);
}

TEST(FaultCampaign, SigkillStandbyControllerIsReportedAndTheActiveCarriesOn) {
  const Outcome o = inject("kill_standby", 159, Victim::kStandby, SIGKILL);
  EXPECT_EQ(o.code, 1);  // a controller died: reported as a failure although the loop went on
  EXPECT_NE(o.log.find("scara_controller id " + std::to_string(o.victim_id) + " (fadsc, pid " +
                       std::to_string(o.victim) + ") ended unexpectedly: killed by signal 9 (SIGKILL)"),
            std::string::npos)
      << o.log;
  expect_full_trace(o);
  for (const auto& e : o.report["arbitration"]["events"]) EXPECT_NE(e["to"].get<int>(), o.victim_id) << e.dump();
}

TEST(FaultCampaign, SigstopStandbyControllerChangesNothing) {
  const Outcome o = inject("stop_standby", 160, Victim::kStandby, SIGSTOP);
  if (o.code != 0) {
    EXPECT_TRUE(o.report["diverged"].get<bool>()) << o.log;
  }
  expect_full_trace(o);
  for (const auto& e : o.report["arbitration"]["events"]) EXPECT_NE(e["to"].get<int>(), o.victim_id) << e.dump();
}

// Part 3: a rogue floods the command topic during a realtime run. Out-of-range commands are
// rejected (loop.command_torque_bound), not saturated: with the default scenario's infinite torque
// limits a saturation would apply them, and even a finite limit would hand the arm to the rogue.
TEST(FaultCampaign, RogueFloodIsCountedNeverAppliedAndTheLoopKeepsTracking) {
  const std::string dir = fresh_dir("fault/rogue_flood");
  Child in(inproc(dir + "/inproc", "4"), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0);
  Child rogue({kBuild + "/tests/dds/scara_rogue_commander", "--dds-config", kTopics, "--domain", "162", "--flood", "1",
               "--out-of-range", "1e6"},
              dir + "/rogue.log");
  ASSERT_TRUE(wait_for_text(dir + "/rogue.log", "ready", 30)) << read_file(dir + "/rogue.log");
  Child dds(launch(dir + "/dds", 162, "realtime", "4", {"--expect-command-writers", "2"}), dir + "/launch.log");
  const int code = dds.wait(150);
  const auto groups = [&] {
    auto g = run_pids(dir + "/dds");
    g.push_back(dds.pid());
    return g;
  }();
  EXPECT_EQ(rogue.stop(), 0) << read_file(dir + "/rogue.log");
  EXPECT_TRUE(nothing_left(groups));
  EXPECT_TRUE(group_gone(rogue.pid()));
  const auto r = try_json(dir + "/dds/report.json");
  ASSERT_TRUE(r.is_object()) << read_file(dir + "/launch.log");
  const auto& rejected = r["rejected_commands"];
  std::printf("[ fault ] rogue flood (6 bad commands per state, 1e6 N m): exit %d, periods %lld, misses %lld, rejected %s, "
              "max MAPE %.4g (in-process %.4g)\n",
              code, static_cast<long long>(r["periods"].get<std::int64_t>()),
              static_cast<long long>(r["deadline_misses"].get<std::int64_t>()), rejected.dump().c_str(), max_mape(r),
              max_mape(read_json(dir + "/inproc/report.json")));
  if (code != 0) {
    EXPECT_TRUE(r["diverged"].get<bool>() && r["safe_stop"].get<bool>()) << read_file(dir + "/launch.log");
  }
  const auto n = r["periods"].get<std::int64_t>();
  // Counted: per state the rogue answered, 1e6, NaN and +inf from the accepted id, two from the
  // unknown id, one stale. The base is what the rogue sent (its log), not the periods: how many states it got to
  // answer depends on its CPU share on a loaded machine, which is no verdict on the plant.
  const std::string rogue_log = read_file(dir + "/rogue.log");
  const auto answered_at = rogue_log.find("answered ");
  ASSERT_NE(answered_at, std::string::npos) << rogue_log;
  const std::int64_t sent = std::atoll(rogue_log.c_str() + answered_at + 9);
  EXPECT_GT(sent, n / 10) << rogue_log;
  // How many of them reach the plant is the machine's business: the plant's realtime command
  // reader is BEST_EFFORT, KEEP_LAST 256, and a host stall of a few tens of milliseconds under a
  // compile beside the suite dropped 8 % of the flood before the listener took it (3330 of 3600
  // counted; 90 % was asserted until then). What must hold on any machine: every kind is counted,
  // and never more than the rogue sent of it (a command is never counted twice).
  const std::pair<const char*, std::int64_t> per_state[] = {
      {"out_of_range", 1}, {"non_finite", 2}, {"unknown_controller", 2}, {"stale_or_duplicate", 1}};
  for (const auto& [kind, multiplicity] : per_state) {
    EXPECT_GT(rejected[kind].get<std::int64_t>(), 0) << kind;
    EXPECT_LE(rejected[kind].get<std::int64_t>(), multiplicity * sent) << kind;
  }
  // Never applied: a 1e6 N m torque for one period would drive the arm past divergence_velocity.
  EXPECT_FALSE(r["diverged"].get<bool>());
  const TraceCheck t = check_trace(dir + "/dds/trace.csv");
  EXPECT_TRUE(t.problem.empty()) << t.problem;
  EXPECT_EQ(t.rows, n);
  for (const auto& row : [&] {
         std::vector<std::string> rows;
         std::istringstream in_(read_file(dir + "/dds/trace.csv"));
         std::string line;
         std::getline(in_, line);
         while (std::getline(in_, line)) rows.push_back(line);
         return rows;
       }()) {
    std::stringstream fields(row);
    std::string field;
    for (int i = 0; std::getline(fields, field, ','); ++i) {
      if (i >= 9) {
        ASSERT_LE(std::abs(std::atof(field.c_str())), 1e4) << row;
      }
    }
  }
  // Keeps tracking: MAPE bounded by a small multiple of the undisturbed in-process run.
  EXPECT_LE(max_mape(r), 5.0 * max_mape(read_json(dir + "/inproc/report.json")));
}

}  // namespace
}  // namespace scara::test
