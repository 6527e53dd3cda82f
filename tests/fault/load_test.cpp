// Holding up under load (issue 13, docs/fault-campaign.md "Under load"): the monitor never goes
// deaf after a stall, no process of a deployment outlives a SIGKILLed launcher, and a finished run
// leaves no shared-memory segment of its own in /dev/shm. Domains 210..219, one per test.
// Assertions are on counts, sequences and process lifetimes, never on speed: a loaded machine may
// slip more often, but every period must still be accounted for and recorded.
#include <dirent.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <set>

#include "fault_support.hpp"

namespace scara::test {
namespace {

constexpr std::int64_t kPeriods = 4000;  // 4 s at 1 kHz

// The CPU the plant runs on: the first of its own affinity (deploy/placement.yaml pins it), read
// from the plant's pid rather than assumed, so the hog lands where the plant is.
int plant_cpu(pid_t plant) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(plant, sizeof set, &set) != 0) return -1;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) return cpu;
  }
  return -1;
}

// A busy loop at SCHED_FIFO 90 pinned to `cpu` for `ms` (tests/fault/cpu_hog.cpp): above every
// process of the deployment, so whatever runs on that CPU (the plant and the active controller)
// does not run meanwhile; the plant wakes ~ms late and its schedule slips. It is started and armed
// first and spins only once `trigger` exists, so the spin falls where the test puts it however
// slowly the machine starts a process. Its own process group.
std::unique_ptr<Child> armed_hog(int cpu, int ms, const std::string& trigger, const std::string& log) {
  return std::make_unique<Child>(std::vector<std::string>{kBuild + "/tests/fault/scara_cpu_hog", "--cpu",
                                                          std::to_string(cpu), "--ms", std::to_string(ms),
                                                          "--trigger", trigger},
                                 log);
}

enum class Stall { kSigstopPlant, kScheduleSlip };

struct Run {
  std::string dir, log;
  int code = -1;
  std::int64_t at = 0;  // the plant's period count when the stall began
  nlohmann::json report;
  TraceCheck trace;
};

Run stalled_run(const std::string& name, int domain, Stall stall, bool secure) {
  Run r;
  r.dir = fresh_dir("load/" + name);
  std::vector<std::string> extra{"--controller", "fadsc", "--standby", "fadsc"};
  if (secure) {
    extra.push_back("--secure");  // material in build/security (deploy/security/setup, made on first use)
  }
  Child dds(launch(r.dir, domain, "realtime", "4", extra), r.dir + "/launch.log");
  EXPECT_TRUE(wait_for_text(r.dir + "/plant.log", "starting the loop", 90)) << read_file(r.dir + "/launch.log");
  const auto live = wait_for_periods(r.dir, 1000, 30);
  EXPECT_TRUE(live.is_object()) << read_file(r.dir + "/launch.log");
  if (!live.is_object()) return r;
  r.at = live["periods"].get<std::int64_t>();
  const auto pids = read_json(r.dir + "/pids.json");
  std::vector<pid_t> groups = run_pids(r.dir);
  groups.push_back(dds.pid());
  if (stall == Stall::kSigstopPlant) {
    const auto plant = pids["plant"].get<pid_t>();
    EXPECT_EQ(::kill(plant, SIGSTOP), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(::kill(plant, SIGCONT), 0);
  } else {
    const int cpu = plant_cpu(pids["plant"].get<pid_t>());
    EXPECT_GE(cpu, 0) << "the plant's affinity";
    const std::string trigger = r.dir + "/hog.go";
    auto hog = armed_hog(cpu, 300, trigger, r.dir + "/hog.log");
    EXPECT_TRUE(wait_for_text(r.dir + "/hog.log", "armed", 30)) << read_file(r.dir + "/hog.log");
    const auto armed = try_json(r.dir + "/live_plant.json");
    if (armed.is_object()) r.at = armed["periods"].get<std::int64_t>();
    std::ofstream(trigger).put('\n');
    EXPECT_EQ(hog->wait(30), 0) << read_file(r.dir + "/hog.log");
    const auto after = try_json(r.dir + "/live_plant.json");
    EXPECT_TRUE(after.is_object() && after["periods"].get<std::int64_t>() < kPeriods)
        << "the hog must end while the plant still runs";
  }
  r.code = dds.wait(150);
  EXPECT_NE(r.code, -1) << "the launcher hung";
  EXPECT_TRUE(nothing_left(groups));
  r.log = read_file(r.dir + "/launch.log");
  r.report = try_json(r.dir + "/report.json");
  r.trace = check_trace(r.dir + "/trace.csv");
  if (r.report.is_object()) {
    std::printf("[ load ] %s at period %lld: exit %d, periods %s, slips %s, misses %s, lost %s, trace rows %lld%s\n",
                name.c_str(), static_cast<long long>(r.at), r.code, r.report["periods"].dump().c_str(),
                r.report["release_slips"].dump().c_str(), r.report["deadline_misses"].dump().c_str(),
                r.report["lost_samples"].dump().c_str(), static_cast<long long>(r.trace.rows),
                r.trace.problem.empty() ? "" : (" PROBLEM " + r.trace.problem).c_str());
  }
  return r;
}

// The monitor recorded every period, the later ones included: one complete finite row per period
// the plant ran, none lost, the plant's final figures received; the stall is located (the plant's
// schedule slipped after the stall began, and the monitor saw the state arrive late).
void expect_every_later_period_recorded(const Run& r, Stall stall) {
  ASSERT_TRUE(r.report.is_object()) << r.log;
  const auto n = r.report["periods"].get<std::int64_t>();
  if (n != kPeriods) {  // a starved loop may stop safely on divergence; its periods must still all be there
    EXPECT_TRUE(r.report["diverged"].get<bool>() && r.report["safe_stop"].get<bool>()) << r.log;
  } else {
    EXPECT_EQ(r.code, 0) << r.log;
  }
  EXPECT_GT(n, r.at + 300) << "the run went on after the stall";
  EXPECT_TRUE(r.report["plant_final_report"].get<bool>()) << r.log;
  EXPECT_TRUE(r.trace.problem.empty()) << r.trace.problem;
  EXPECT_EQ(r.trace.rows, n) << "trace rows vs the plant's periods: the monitor stopped recording at row "
                             << r.trace.rows;
  EXPECT_EQ(r.report["lost_samples"], 0) << r.report["lost_samples_detail"].dump();
  EXPECT_EQ(r.report["coverage"]["trace_rows"].get<std::int64_t>(), n);
  EXPECT_TRUE(r.report["complete"].get<bool>());
  EXPECT_GE(r.report["release_slips"]["count"].get<std::int64_t>(), 1) << "the stall must show as a slip";
  if (stall == Stall::kSigstopPlant) {  // the stop is certain; a hog only delays what shares its CPU
    EXPECT_GE(r.report["deadline_miss_sources"]["state_late"].get<std::int64_t>(), 1);
    EXPECT_GE(r.report["plant_wake_jitter_us"]["max"].get<double>(), 200'000.0) << "a 300 ms stall, located";
  }
  // Every period the plant counted as missed is located by the monitor (none unlocated).
  EXPECT_EQ(r.report["deadline_miss_sources"]["plant"], r.report["deadline_misses"]);
}

TEST(Load, PlantSigstop300msTheMonitorRecordsEveryLaterPeriod) {
  expect_every_later_period_recorded(stalled_run("sigstop_plant", 210, Stall::kSigstopPlant, false), Stall::kSigstopPlant);
}

TEST(LoadSecure, PlantSigstop300msTheMonitorRecordsEveryLaterPeriod) {
  expect_every_later_period_recorded(stalled_run("sigstop_plant_secure", 211, Stall::kSigstopPlant, true), Stall::kSigstopPlant);
}

TEST(Load, ForcedScheduleSlipTheMonitorRecordsEveryLaterPeriod) {
  expect_every_later_period_recorded(stalled_run("slip", 212, Stall::kScheduleSlip, false), Stall::kScheduleSlip);
}

TEST(LoadSecure, ForcedScheduleSlipTheMonitorRecordsEveryLaterPeriod) {
  expect_every_later_period_recorded(stalled_run("slip_secure", 213, Stall::kScheduleSlip, true), Stall::kScheduleSlip);
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

TEST(Load, SigkillOfTheLauncherLeavesNoProcessOfTheDeploymentAfterFiveSeconds) {
  const std::string dir = fresh_dir("load/kill_launcher");
  Child dds(launch(dir, 214, "realtime", "30", {"--controller", "fadsc", "--standby", "fadsc"}), dir + "/launch.log");
  ASSERT_TRUE(wait_for_text(dir + "/plant.log", "starting the loop", 90)) << read_file(dir + "/launch.log");
  ASSERT_TRUE(wait_for_periods(dir, 500, 30).is_object()) << read_file(dir + "/launch.log");
  const std::vector<pid_t> nodes = run_pids(dir);
  ASSERT_GE(nodes.size(), 5U) << "monitor, trajgen, plant and two controllers";
  ASSERT_EQ(::kill(dds.pid(), SIGKILL), 0);  // the launcher only: its children are not signalled by us
  EXPECT_EQ(dds.wait(10), 128 + SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  std::vector<pid_t> left = nodes;
  while (!left.empty() && std::chrono::steady_clock::now() - killed < std::chrono::seconds(5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::erase_if(left, [](pid_t p) { return !alive(p); });
  }
  std::string names;
  for (const pid_t p : left) names += " " + std::to_string(p) + " (" + read_file("/proc/" + std::to_string(p) + "/comm") + ")";
  EXPECT_TRUE(left.empty()) << "alive 5 s after the launcher's SIGKILL:" << names;
  for (const pid_t p : left) ::kill(-p, SIGKILL);  // by process group, and only ours: nothing outlives the test
  EXPECT_TRUE(nothing_left(nodes));
  // Each node was told (PR_SET_PDEATHSIG) and stopped by itself: the monitor still wrote its report.
  EXPECT_TRUE(try_json(dir + "/report.json").is_object()) << read_file(dir + "/monitor.log");
}

// Fast DDS names its shared memory after the locator port or the writer's GUID. A data-sharing
// pool is fast_datasharing_<GUID prefix>_<entity>; the prefix carries the writer's process id
// (bytes 4..5 of the prefix on 2.9.1, little-endian); a port segment is fastrtps_port<N>, where
// the user/metatraffic ports of domain d lie in 7400 + 250 d .. 7400 + 250 d + 249.
std::vector<std::string> shm_entries() {
  std::vector<std::string> names;
  if (DIR* d = ::opendir("/dev/shm")) {
    while (const dirent* e = ::readdir(d)) names.emplace_back(e->d_name);
    ::closedir(d);
  }
  return names;
}

bool owned_by_run(const std::string& name, const std::set<pid_t>& pids, int domain) {
  const auto port_of = [](const std::string& n, const std::string& prefix) -> long {
    const auto at = n.find(prefix);
    return at == std::string::npos ? -1 : std::strtol(n.c_str() + at + prefix.size(), nullptr, 10);
  };
  const long port = port_of(name, "fastrtps_port");
  if (port >= 0) return port >= 7400 + 250 * domain && port < 7400 + 250 * (domain + 1);
  const std::string ds = "fast_datasharing_";
  if (name.rfind(ds, 0) == 0) {
    // 01.0f.HH.HH.PP.PP.xx.xx... : the process id's two low bytes at octets 4 and 5
    unsigned octet[6] = {};
    if (std::sscanf(name.c_str() + ds.size(), "%2x.%2x.%2x.%2x.%2x.%2x", &octet[0], &octet[1], &octet[2], &octet[3],
                    &octet[4], &octet[5]) != 6) {
      return false;
    }
    const unsigned low = octet[4] | (octet[5] << 8);
    for (const pid_t p : pids) {
      if ((static_cast<unsigned>(p) & 0xffffU) == low) return true;
    }
  }
  return false;
}

TEST(Load, AFinishedRunLeavesNoSharedMemorySegmentOfItsOwn) {
  const std::string dir = fresh_dir("load/shm");
  // What is there before the run is not the run's, whatever its name says: with pid_max 32768
  // process ids wrap, and a node of this run once got the pid of a process SIGKILLed half an hour
  // earlier whose two pools were still in /dev/shm (fresh-clone suite, this machine).
  const std::vector<std::string> listed = shm_entries();
  const std::set<std::string> before(listed.begin(), listed.end());
  Child dds(launch(dir, 215, "realtime", "2", {"--controller", "fadsc", "--standby", "dsc"}), dir + "/launch.log");
  ASSERT_EQ(dds.wait(150), 0) << read_file(dir + "/launch.log");
  const std::vector<pid_t> nodes = run_pids(dir);
  ASSERT_GE(nodes.size(), 5U);
  EXPECT_TRUE(nothing_left(nodes));
  const std::set<pid_t> pids(nodes.begin(), nodes.end());
  std::string left;
  for (const auto& name : shm_entries()) {
    if (before.count(name) == 0 && owned_by_run(name, pids, 215)) left += " " + name;
  }
  EXPECT_TRUE(left.empty()) << "segments of this run left in /dev/shm:" << left;
}

}  // namespace
}  // namespace scara::test
