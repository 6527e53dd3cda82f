// The fault campaign, part 5 (docs/fault-campaign.md): the output folder read-only or full. CI runs
// as root, so permission bits would not stop a write: each test makes a private mount namespace
// (unshare --mount) with a read-only or size-limited tmpfs, which really yields EROFS / ENOSPC, and
// the mount disappears with the namespace. Without root the tests are skipped, saying why.
// Domains 165..167; processes started in their own process groups and stopped by them.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "fault_support.hpp"

namespace scara::test {
namespace {

const std::string kScenario = kSource + "/deploy/scenarios/default.yaml";

std::string node(const std::string& name) { return kBuild + "/components/nodes/" + name + "/scara_" + name; }

// `inner` (a shell command) run inside a private mount namespace after mounting a tmpfs at `dir`.
std::vector<std::string> in_namespace(const std::string& dir, const std::string& options, const std::string& inner) {
  return {"unshare", "--mount", "--propagation", "private", "--", "sh", "-c",
          "mkdir -p '" + dir + "' && mount -t tmpfs -o " + options + " tmpfs '" + dir + "' && " + inner};
}

#define SKIP_UNLESS_ROOT()                                                                              \
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for a private mount namespace with a tmpfs (CI is root)"

TEST(FaultOutput, ReadOnlyOutFolderLauncherRefusesBeforeAnyProcessStarts) {
  SKIP_UNLESS_ROOT();
  const std::string dir = fresh_dir("fault/out_readonly_launch");
  const std::string ro = dir + "/ro";
  std::string inner = "exec";
  for (const auto& a : launch(ro + "/run", 165, "realtime", "3")) inner += " '" + a + "'";
  Child child(in_namespace(ro, "ro,size=64k", inner), dir + "/launch.log");
  EXPECT_EQ(child.wait(60), 2);
  EXPECT_TRUE(nothing_left({child.pid()}));
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_NE(log.find("deploy/launch: --out " + ro + "/run: cannot write there (Read-only file system"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("no process started"), std::string::npos) << log;
  EXPECT_EQ(log.find("started scara_"), std::string::npos) << log;
}

TEST(FaultOutput, ReadOnlyOutFolderMonitorRefusesBeforeJoiningTheDomain) {
  SKIP_UNLESS_ROOT();
  const std::string dir = fresh_dir("fault/out_readonly_monitor");
  const std::string ro = dir + "/ro";
  Child child(in_namespace(ro, "ro,size=64k",
                           "exec '" + node("monitor") + "' --scenario '" + kScenario + "' --dds-config '" + kTopics +
                               "' --domain 166 --out '" + ro + "'"),
              dir + "/monitor.log");
  EXPECT_EQ(child.wait(60), 2);
  EXPECT_TRUE(nothing_left({child.pid()}));
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find("cannot open trace '" + ro + "/trace.csv': Read-only file system"), std::string::npos) << log;
  EXPECT_EQ(log.find("scara_monitor: domain"), std::string::npos) << "it must not have joined the domain\n" << log;
}

TEST(FaultOutput, FullOutFolderMidRunMonitorNamesFileErrorAndPeriodLoopNotStalled) {
  SKIP_UNLESS_ROOT();
  // Lockstep: the plant never runs more than 128 periods ahead of the monitor's progress, so a
  // monitor that stopped recording when the disk filled would stall it (watchdog, exit 5).
  const std::string dir = fresh_dir("fault/out_full");
  const std::string full = dir + "/full", after = dir + "/after", fallback = dir + "/fallback";
  std::filesystem::create_directories(after);
  std::filesystem::create_directories(fallback);
  const std::vector<std::string> common{"--scenario", kScenario, "--dds-config", kTopics, "--domain", "167"};
  const auto with = [&](std::vector<std::string> argv) {
    argv.insert(argv.begin() + 1, common.begin(), common.end());
    return argv;
  };
  std::string monitor = "'" + node("monitor") + "'";
  for (const auto& a : common) monitor += " '" + a + "'";
  monitor += " --clock lockstep --duration 3 --out '" + full + "' --fallback-out '" + fallback + "'";
  // 128 KiB: the trace (~250 bytes a row) fills it after ~500 of the 3000 periods. What was on the
  // full folder is copied out before the namespace (and its tmpfs) goes away.
  Child mon(in_namespace(full, "size=128k", monitor + "; code=$?; cp -a '" + full + "/.' '" + after + "/'; exit $code"),
            dir + "/monitor.log");
  ASSERT_TRUE(wait_for_text(dir + "/monitor.log", "writing to", 30)) << read_file(dir + "/monitor.log");
  Child trajgen(with({node("trajgen"), "--trajectory", "1"}), dir + "/trajgen.log");
  Child controller(with({node("controller"), "--kind", "fadsc", "--id", "1"}), dir + "/controller.log");
  Child plant(with({node("plant"), "--clock", "lockstep", "--duration", "3", "--expect-state-readers", "3",
                    "--expect-command-writers", "1", "--active-controller", "1"}),
              dir + "/plant.log");
  EXPECT_EQ(plant.wait(120), 0) << read_file(dir + "/plant.log");  // not stalled: all 3000 periods
  const int code = mon.wait(60);
  EXPECT_EQ(code, 6) << read_file(dir + "/monitor.log");  // an output file could not be written
  trajgen.stop();
  controller.stop();
  EXPECT_TRUE(nothing_left({mon.pid(), trajgen.pid(), controller.pid(), plant.pid()}));
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find("cannot write trace '" + full + "/trace.csv': No space left on device (from period "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("cannot write report '" + full + "/report.json.tmp': No space left on device; writing it to " +
                     fallback + " instead"),
            std::string::npos)
      << log;
  EXPECT_NE(read_file(dir + "/plant.log").find("3000 periods"), std::string::npos);
  // The report (in the fallback folder) says the trace is incomplete, and from which period.
  const auto r = try_json(fallback + "/report.json");
  ASSERT_TRUE(r.is_object()) << log;
  EXPECT_EQ(r["periods"], 3000);
  EXPECT_FALSE(r["complete"].get<bool>());
  EXPECT_FALSE(r["trace"]["complete"].get<bool>());
  EXPECT_NE(r["trace"]["error"].get<std::string>().find("No space left on device"), std::string::npos);
  const auto first = r["trace"]["first_missing_period"].get<std::int64_t>();
  EXPECT_GT(first, 0);
  EXPECT_LT(first, 3000);
  EXPECT_EQ(r["trace"]["rows"].get<std::int64_t>(), first);
  EXPECT_EQ(r["trace"]["rows_not_written"].get<std::int64_t>(), 3000 - first);
  EXPECT_EQ(r["coverage"]["metrics_periods"], 3000);  // the metrics still cover every period
  EXPECT_EQ(r["lost_samples"], 0);
  // On the full folder: the trace ends with a whole row at period first-1; no report.json, no
  // half-written temporary file.
  const TraceCheck t = check_trace(after + "/trace.csv");
  EXPECT_TRUE(t.problem.empty()) << t.problem;
  EXPECT_EQ(t.rows, first);
  EXPECT_FALSE(std::filesystem::exists(after + "/report.json"));
  EXPECT_FALSE(std::filesystem::exists(after + "/report.json.tmp"));
  std::printf("[ fault ] output full (tmpfs 128k, lockstep 3000 periods): monitor exit %d, trace ends at period %lld "
              "(%lld rows), %lld rows not written, plant completed\n",
              code, static_cast<long long>(first - 1), static_cast<long long>(t.rows),
              static_cast<long long>(r["trace"]["rows_not_written"].get<std::int64_t>()));
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("[error]") != std::string::npos) std::printf("[ fault ]   monitor: %s\n", line.c_str());
  }
}

}  // namespace
}  // namespace scara::test
