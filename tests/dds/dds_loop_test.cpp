// The distributed loop over Fast DDS, end to end through deploy/launch. Each test has its own DDS
// domain id; every process is started in its own process group and stopped by it.
// The tests assert behaviour (equality with the in-process run, counts, addresses), never speed.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>

#include "process.hpp"

namespace scara::test {
namespace {

constexpr double kTolerance = 1e-12;

std::string scenario_copy(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = read_file(kSource + "/deploy/scenarios/default.yaml");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << text;
  return path;
}

void expect_same_run(const nlohmann::json& dds, const nlohmann::json& in) {
  EXPECT_EQ(dds["periods"], in["periods"]);
  EXPECT_LE(max_metric_difference(dds, in), kTolerance);
  EXPECT_NEAR(dds["duration_s"].get<double>(), in["duration_s"].get<double>(), kTolerance);
  EXPECT_NEAR(dds["adaptive_weight_norm"].get<double>(), in["adaptive_weight_norm"].get<double>(), 1e-9);
  EXPECT_EQ(dds["diverged"], in["diverged"]);
  EXPECT_EQ(dds["plant_solver_fallbacks"], in["plant_solver_fallbacks"]);
}

void run_lockstep_vs_inproc(const std::string& name, int domain, std::vector<std::string> options,
                            const std::string& scenario = "default") {
  const std::string dir = fresh_dir(name);
  std::vector<std::string> both = options;
  both.insert(both.end(), {"--scenario", scenario});
  Child in(inproc(dir + "/inproc", "2", both), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0) << read_file(dir + "/inproc.log");
  Child dds(launch(dir + "/dds", domain, "lockstep", "2", both), dir + "/launch.log");
  ASSERT_EQ(dds.wait(90), 0) << read_file(dir + "/launch.log");
  const auto a = read_json(dir + "/dds/report.json");
  const auto b = read_json(dir + "/inproc/report.json");
  EXPECT_EQ(a["clock"], "lockstep");
  EXPECT_EQ(a["lost_samples"], 0);
  EXPECT_EQ(a["deadline_misses"], 0);
  expect_same_run(a, b);
  std::printf("[ %s ] max |lockstep - inproc| over the metrics: %.3g\n", name.c_str(), max_metric_difference(a, b));
  // The trace rows are the same rows.
  EXPECT_EQ(read_file(dir + "/dds/trace.csv"), read_file(dir + "/inproc/trace.csv"));
  for (const char* node : {"plant", "controller", "trajgen", "monitor"}) {
    EXPECT_TRUE(std::ifstream(dir + "/dds/" + node + ".log").good()) << node;
  }
}

TEST(DdsLoop, LockstepEqualsInprocFadsc) {
  run_lockstep_vs_inproc("lockstep_fadsc", 21, {"--controller", "fadsc", "--trajectory", "1"});
}

TEST(DdsLoop, LockstepEqualsInprocDscTriangleSaturated) {
  // Finite torque limits: the plant saturates, identically in both runs.
  const std::string dir = fresh_dir("lockstep_dsc_scenario");
  const std::string scenario =
      scenario_copy(dir, "torque_limit: [.inf, .inf, .inf, .inf]", "torque_limit: [40.0, 40.0, 150.0, 40.0]");
  run_lockstep_vs_inproc("lockstep_dsc", 22, {"--controller", "dsc", "--trajectory", "2"}, scenario);
}

TEST(DdsLoop, RealtimeFiveSecondsCountsMisses) {
  const std::string dir = fresh_dir("realtime");
  Child dds(launch(dir, 31, "realtime", "5"), dir + "/launch.log");
  ASSERT_EQ(dds.wait(120), 0) << read_file(dir + "/launch.log");
  const auto r = read_json(dir + "/report.json");
  EXPECT_EQ(r["clock"], "realtime");
  EXPECT_EQ(r["periods"], 5000);
  EXPECT_TRUE(r["complete"].get<bool>());
  const auto misses = r["deadline_misses"].get<std::int64_t>();
  // Every period is either answered in time (one latency sample) or a counted miss.
  EXPECT_EQ(r["loop_latency_us"]["samples"].get<std::int64_t>() + misses, 5000);
  for (const char* q : {"p50", "p90", "p99", "p999", "max"}) EXPECT_GT(r["loop_latency_us"][q].get<double>(), 0.0);
  EXPECT_LE(r["loop_latency_us"]["p50"].get<double>(), r["loop_latency_us"]["max"].get<double>());
  EXPECT_TRUE(r.contains("lost_samples"));
  if (misses == 0 && r["lost_samples"] == 0) {
    // With no miss the realtime run is the lockstep (and so the in-process) run.
    Child in(inproc(dir + "/inproc", "5"), dir + "/inproc.log");
    ASSERT_EQ(in.wait(60), 0);
    expect_same_run(r, read_json(dir + "/inproc/report.json"));
  }
  std::printf("[ realtime ] misses %lld, latency p50 %.1f p99 %.1f max %.1f us, lost %lld\n",
              static_cast<long long>(misses), r["loop_latency_us"]["p50"].get<double>(),
              r["loop_latency_us"]["p99"].get<double>(), r["loop_latency_us"]["max"].get<double>(),
              static_cast<long long>(r["lost_samples"].get<std::int64_t>()));
}

TEST(DdsLoop, PausedControllerMissesAboutFiftyAndRecovers) {
  const std::string dir = fresh_dir("sigstop");
  Child dds(launch(dir, 41, "realtime", "3"), dir + "/launch.log");
  // Wait until the loop runs, then pause the controller (by its pid) for 50 ms.
  bool running = false;
  for (int i = 0; i < 3000 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    running = read_file(dir + "/plant.log").find("starting the loop") != std::string::npos;
  }
  ASSERT_TRUE(running) << read_file(dir + "/launch.log") << read_file(dir + "/plant.log");
  const auto pids = read_json(dir + "/pids.json");
  const pid_t controller = pids["controller"].get<pid_t>();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_EQ(::kill(controller, SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(::kill(controller, SIGCONT), 0);
  ASSERT_EQ(dds.wait(90), 0) << read_file(dir + "/launch.log");
  const auto r = read_json(dir + "/report.json");
  const auto longest = r["deadline_miss_detail"]["max_consecutive"].get<std::int64_t>();
  const auto misses = r["deadline_misses"].get<std::int64_t>();
  std::printf("[ sigstop ] longest run of misses %lld, total misses %lld, rejected late %lld\n",
              static_cast<long long>(longest), static_cast<long long>(misses),
              static_cast<long long>(r["rejected_commands"]["late"].get<std::int64_t>()));
  EXPECT_GE(longest, 30);
  EXPECT_LE(longest, 80);
  EXPECT_GE(misses, longest);
  // Recovered: after the pause the controller answers again. The pause ends ~1.05 s into the 3 s
  // run, so ~1900 periods follow it; most of them must be answered (the rest are the sporadic
  // misses of a shared 2-core machine, counted but not asserted).
  EXPECT_GE(r["deadline_miss_detail"]["answered_after_longest_gap"].get<std::int64_t>(), 1000);
  EXPECT_EQ(r["periods"], 3000);
  EXPECT_EQ(r["loop_latency_us"]["samples"].get<std::int64_t>() + misses, 3000);
}

TEST(DdsLoop, EveryPacketStaysOnLoopback) {
  const std::string dir = fresh_dir("loopback");
  std::vector<std::string> argv{"strace", "-f", "-qq", "-e", "trace=sendto,sendmsg,connect", "-o",
                                dir + "/strace.txt"};
  const auto loop = launch(dir + "/run", 51, "lockstep", "0.5");
  argv.insert(argv.end(), loop.begin(), loop.end());
  Child traced(argv, dir + "/launch.log");
  ASSERT_EQ(traced.wait(120), 0) << read_file(dir + "/launch.log");
  std::ifstream trace(dir + "/strace.txt");
  ASSERT_TRUE(trace.good());
  const std::regex inet(R"re(sa_family=AF_INET, sin_port=htons\((\d+)\), sin_addr=inet_addr\("([0-9.]+)"\))re");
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
    if (line.find("239.255.") != std::string::npos) foreign.insert(line);
  }
  EXPECT_GT(loopback, 0) << "no send to 127.0.0.1 seen: the trace did not capture the DDS traffic";
  EXPECT_TRUE(foreign.empty()) << foreign.size() << " syscalls to other addresses, first: " << *foreign.begin();
  std::printf("[ loopback ] %d sends/connects to 127.0.0.1, %zu elsewhere\n", loopback, foreign.size());
  EXPECT_EQ(read_json(dir + "/run/report.json")["periods"], 500);
}

TEST(DdsLoop, BadCommandsAreRejectedCountedAndNeverApplied) {
  const std::string dir = fresh_dir("rogue");
  Child rogue({kBuild + "/tests/dds/scara_rogue_commander", "--dds-config", kTopics, "--domain", "61"},
              dir + "/rogue.log");
  Child in(inproc(dir + "/inproc", "1"), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0);
  // The plant waits for two command writers, the controller and the rogue, and for four state
  // readers: the rogue reads states too, and counted as one of three it let the lockstep loop
  // start before the controller's reader had matched (beside stress-ng the controller then never
  // got state 0, the 5 s watchdog expired and the arm stopped for lack of commands).
  Child dds(launch(dir + "/dds", 61, "lockstep", "1", {"--expect-command-writers", "2", "--expect-state-readers", "4"}),
            dir + "/launch.log");
  const int code = dds.wait(90);
  EXPECT_EQ(rogue.stop(), 0) << read_file(dir + "/rogue.log");
  ASSERT_EQ(code, 0) << read_file(dir + "/launch.log");
  const auto r = read_json(dir + "/dds/report.json");
  const auto& rejected = r["rejected_commands"];
  std::printf("[ rogue ] rejected: %s\n", rejected.dump().c_str());
  EXPECT_GT(rejected["non_finite"].get<std::int64_t>(), 100);
  EXPECT_GT(rejected["unknown_controller"].get<std::int64_t>(), 100);
  EXPECT_GT(rejected["stale_or_duplicate"].get<std::int64_t>(), 100);
  // None was applied: the run is the in-process run to the last bit of every metric.
  expect_same_run(r, read_json(dir + "/inproc/report.json"));
}

TEST(DdsLoop, DivergedPlantStopsSafelyAndReports) {
  const std::string dir = fresh_dir("diverge");
  const std::string scenario =
      scenario_copy(dir, "divergence_velocity: 1000.0", "divergence_velocity: 2.0");
  Child in(inproc(dir + "/inproc", "2", {"--scenario", scenario}), dir + "/inproc.log");
  EXPECT_EQ(in.wait(60), 3);  // scara_inproc's "diverged"
  Child dds(launch(dir + "/dds", 71, "lockstep", "2", {"--scenario", scenario}), dir + "/launch.log");
  EXPECT_NE(dds.wait(90), 0);  // a diverged run is a failed run
  const auto r = read_json(dir + "/dds/report.json");
  const auto b = read_json(dir + "/inproc/report.json");
  EXPECT_TRUE(r["diverged"].get<bool>());
  EXPECT_TRUE(r["safe_stop"].get<bool>());
  EXPECT_NEAR(r["diverged_at_s"].get<double>(), b["diverged_at_s"].get<double>(), kTolerance);
  expect_same_run(r, b);
  EXPECT_NE(read_file(dir + "/dds/plant.log").find("stopped safely"), std::string::npos);
}

TEST(DdsNode, RefusesToStartWithoutProfilesFile) {
  const std::string dir = fresh_dir("no_profiles");
  Child plant({kBuild + "/components/nodes/plant/scara_plant", "--scenario", kSource + "/deploy/scenarios/default.yaml",
               "--dds-config", kTopics, "--domain", "81", "--discovery-timeout", "1"},
              dir + "/plant.log", /*with_profiles=*/false);
  EXPECT_EQ(plant.wait(30), 2);
  EXPECT_NE(read_file(dir + "/plant.log").find("FASTRTPS_DEFAULT_PROFILES_FILE is not set"), std::string::npos)
      << read_file(dir + "/plant.log");
}

TEST(DdsNode, RejectsBadConfigNamingTheKey) {
  const std::string dir = fresh_dir("bad_config");
  std::string text = read_file(kTopics);
  text.replace(text.find("domain_id: 42"), 13, "domain_id: 999");
  std::ofstream(dir + "/topics.yaml") << text;
  Child plant({kBuild + "/components/nodes/plant/scara_plant", "--scenario", kSource + "/deploy/scenarios/default.yaml",
               "--dds-config", dir + "/topics.yaml"},
              dir + "/plant.log");
  EXPECT_EQ(plant.wait(30), 2);
  EXPECT_NE(read_file(dir + "/plant.log").find("'domain_id': must be in 0..232"), std::string::npos)
      << read_file(dir + "/plant.log");
}

}  // namespace
}  // namespace scara::test
