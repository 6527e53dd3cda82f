// One-command deployment, hot swap and failover (docs/deployment.md), end to end through
// deploy/launch. Each test has its own DDS domain id (110..119); every process is started in its
// own process group and stopped by pid / process group, never by name. The tests assert
// behaviour (events recorded, loop complete, error bounded, no process left), never speed.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>

#include "process.hpp"

namespace scara::test {
namespace {

// Waits until the plant has run `periods` periods; returns the active controller id then.
int wait_for_periods(const std::string& dir, std::int64_t periods, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto live = live_plant(dir);
    if (live.is_object() && live["periods"].get<std::int64_t>() >= periods) return live["active_controller"].get<int>();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

pid_t pid_of_controller(const std::string& dir, int id) {
  const auto pids = read_json(dir + "/pids.json");
  for (const auto& c : pids["controllers"]) {
    if (c["id"].get<int>() == id && c["running"].get<bool>()) return c["pid"].get<pid_t>();
  }
  return -1;
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

double max_iae(const nlohmann::json& report) {
  double worst = 0.0;
  for (const auto& joint : report["joints"]) worst = std::max(worst, joint["iae"].get<double>());
  return worst;
}

TEST(Deployment, SwapFadscToDscToFadscKeepsTrackingBoundedAndIsRecorded) {
  const std::string dir = fresh_dir("deploy_swap");
  Child in(inproc(dir + "/inproc", "10"), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0);
  Child dds(launch(dir + "/dds", 110, "realtime", "10",
                   {"--controller", "fadsc", "--swap-at", "0.5:dsc", "--swap-at", "1.0:fadsc", "--settle", "500"}),
            dir + "/launch.log");
  ASSERT_EQ(dds.wait(150), 0) << read_file(dir + "/launch.log");
  const auto r = read_json(dir + "/dds/report.json");
  EXPECT_EQ(r["periods"], 10000);
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_FALSE(r["diverged"].get<bool>());
  const auto& swaps = r["arbitration"]["swaps"];
  ASSERT_EQ(swaps.size(), 2U) << r["arbitration"].dump(1) << read_file(dir + "/launch.log");
  EXPECT_EQ(swaps[0]["from_kind"], "fadsc");
  EXPECT_EQ(swaps[0]["to_kind"], "dsc");
  EXPECT_EQ(swaps[1]["from_kind"], "dsc");
  EXPECT_EQ(swaps[1]["to_kind"], "fadsc");
  EXPECT_EQ(r["arbitration"]["active_kind_final"], "fadsc");
  for (const auto& swap : swaps) {
    EXPECT_GT(swap["period"].get<std::int64_t>(), 500);
    EXPECT_TRUE(std::isfinite(swap["torque_step"].get<double>()));
    // "No miss beyond the background rate": at most a few of the 10 periods after the swap on a
    // busy shared machine (typically 0).
    EXPECT_LE(swap["missed_periods"].get<std::int64_t>(), 5);
  }
  // Each old process was stopped by the launcher after the handover.
  int stopped = 0;
  for (const auto& c : r["processes"]["controllers"]) stopped += c["stopped_by_launcher"].get<bool>() ? 1 : 0;
  EXPECT_EQ(stopped, 3);
  // Tracking stays bounded: the integrated error stays within a small multiple of the run
  // without swaps (the realtime misses of a loaded machine and two controller changes add to it).
  const auto b = read_json(dir + "/inproc/report.json");
  EXPECT_LE(max_iae(r), 8.0 * max_iae(b)) << "swapped " << max_iae(r) << " vs in-process " << max_iae(b);
  std::printf("[ swap ] %s\n", swaps.dump().c_str());
  std::printf("[ swap ] misses %lld in the run, max IAE %.4f (in-process %.4f)\n",
              static_cast<long long>(r["deadline_misses"].get<std::int64_t>()), max_iae(r), max_iae(b));
}

void failover_test(const std::string& name, int domain, bool kill_it) {
  const std::string dir = fresh_dir(name);
  const std::set<std::string> segments_before = shm_segments();
  Child dds(launch(dir, domain, "realtime", "4", {"--controller", "fadsc", "--standby", "fadsc"}),
            dir + "/launch.log");
  ASSERT_TRUE(wait_for_text(dir + "/plant.log", "starting the loop", 60)) << read_file(dir + "/launch.log");
  const int active = wait_for_periods(dir, 1000, 30);  // past standby_eligible_after
  ASSERT_GT(active, 0) << read_file(dir + "/launch.log");
  const pid_t victim = pid_of_controller(dir, active);
  ASSERT_GT(victim, 0);
  const std::int64_t at = live_plant(dir)["periods"].get<std::int64_t>();
  if (kill_it) {
    ASSERT_EQ(::kill(victim, SIGKILL), 0);
  } else {
    ASSERT_EQ(::kill(victim, SIGSTOP), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(::kill(victim, SIGCONT), 0);
  }
  const int code = dds.wait(120);
  const std::string log = read_file(dir + "/launch.log");
  if (kill_it) {
    EXPECT_EQ(code, 1) << log;  // a controller died: the run is reported as failed, but completes
    EXPECT_NE(log.find("killed by signal 9"), std::string::npos) << log;
  } else {
    EXPECT_EQ(code, 0) << log;
  }
  // The killed controller's data-sharing segments are gone with the run (the launcher's teardown).
  const std::vector<std::string> left = segments_left_since(segments_before);
  EXPECT_TRUE(left.empty()) << left.size() << " segment(s) left in /dev/shm, e.g. " << (left.empty() ? "" : left[0]);
  const auto r = read_json(dir + "/report.json");
  EXPECT_EQ(r["periods"], 4000);
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_FALSE(r["diverged"].get<bool>());
  // The standby took over from the victim after it was hit...
  const nlohmann::json* takeover = nullptr;
  for (const auto& e : r["arbitration"]["failovers"]) {
    if (e["from"].get<int>() == active && e["last_from_period"].get<std::int64_t>() >= at - 300) takeover = &e;
  }
  ASSERT_NE(takeover, nullptr) << r["arbitration"].dump(1);
  EXPECT_NE((*takeover)["to"].get<int>(), active);
  EXPECT_GE((*takeover)["takeover_ms"].get<double>(), 0.0);
  // ... and the victim never got control back (killed, or resumed and kept as a standby).
  for (const auto& e : r["arbitration"]["events"]) {
    if (e["period"].get<std::int64_t>() > (*takeover)["period"].get<std::int64_t>()) {
      EXPECT_NE(e["to"].get<int>(), active) << e.dump();
    }
  }
  EXPECT_NE(r["arbitration"]["active_controller_final"].get<int>(), active);
  std::printf("[ %s ] takeover %s\n", name.c_str(), takeover->dump().c_str());
  std::printf("[ %s ] misses in the run %lld, periods served by a standby %lld\n", name.c_str(),
              static_cast<long long>(r["deadline_misses"].get<std::int64_t>()),
              static_cast<long long>(r["arbitration"]["served_by_standby"].get<std::int64_t>()));
}

TEST(Deployment, SigkillOfTheActiveControllerFailsOverToTheStandby) { failover_test("deploy_sigkill", 111, true); }

TEST(Deployment, SigstopOfTheActiveFailsOverAndTheResumedOneStaysStandby) {
  failover_test("deploy_sigstop", 112, false);
}

// docs/dds.md "Observers off the critical path": the state write wakes only the controllers, a
// command write only the plant. The plant says how many readers each of its two state writers
// matched before period 0, each controller how many readers of its commands it ever matched, and
// the controllers' update() times come from the plant: one per period per controller in lockstep.
TEST(Deployment, OnlyTheControllersReadTheStateAndOnlyThePlantTheCommands) {
  const std::string dir = fresh_dir("deploy_critical_readers");
  Child dds(launch(dir, 115, "lockstep", "2", {"--controller", "fadsc", "--standby", "dsc"}), dir + "/launch.log");
  ASSERT_EQ(dds.wait(120), 0) << read_file(dir + "/launch.log");
  const std::string plant = read_file(dir + "/plant.log");
  EXPECT_NE(plant.find("(2 readers of the state, 2 of its observer copy)"), std::string::npos) << plant;
  const auto r = read_json(dir + "/report.json");
  const auto pids = read_json(dir + "/pids.json");
  ASSERT_EQ(pids["controllers"].size(), 2U) << pids.dump();
  for (const auto& c : pids["controllers"]) {
    const std::string log = read_file(c["log"].get<std::string>());
    EXPECT_NE(log.find("(1 command readers ever matched)"), std::string::npos) << log;
    const auto& compute = r["controller_compute_us"][std::to_string(c["id"].get<int>())];
    EXPECT_EQ(compute["samples"], 2000) << r["controller_compute_us"].dump();
    EXPECT_GT(compute["p50"].get<double>(), 0.0);
  }
}

void interrupt_test(const std::string& name, int domain, int sig) {
  const std::string dir = fresh_dir(name);
  Child dds(launch(dir, domain, "realtime", "30", {"--controller", "fadsc", "--standby", "dsc"}), dir + "/launch.log");
  ASSERT_TRUE(wait_for_text(dir + "/plant.log", "starting the loop", 60)) << read_file(dir + "/launch.log");
  ASSERT_GT(wait_for_periods(dir, 500, 30), 0);
  const auto pids = read_json(dir + "/pids.json");
  std::vector<pid_t> children;
  for (const char* node : {"monitor", "trajgen", "plant"}) children.push_back(pids[node].get<pid_t>());
  for (const auto& c : pids["controllers"]) children.push_back(c["pid"].get<pid_t>());
  ASSERT_EQ(children.size(), 5U);
  ASSERT_EQ(::kill(dds.pid(), sig), 0);  // the launcher only, as a terminal's Ctrl-C would
  EXPECT_EQ(dds.wait(60), 1);            // interrupted runs exit 1
  for (const pid_t pid : children) EXPECT_FALSE(process_exists(pid)) << "left behind: pid " << pid;
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  const auto r = read_json(dir + "/report.json");
  EXPECT_GT(r["periods"].get<std::int64_t>(), 0);
  EXPECT_LT(r["periods"].get<std::int64_t>(), 30000);
  EXPECT_TRUE(r.contains("arbitration"));
  EXPECT_EQ(r["processes"]["interrupted_by_signal"], sig);
}

TEST(Deployment, CtrlCOfTheLauncherStopsEveryChildAndWritesTheReport) { interrupt_test("deploy_sigint", 113, SIGINT); }

TEST(Deployment, SigtermOfTheLauncherStopsEveryChildAndWritesTheReport) {
  interrupt_test("deploy_sigterm", 114, SIGTERM);
}

}  // namespace
}  // namespace scara::test
