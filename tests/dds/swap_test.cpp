// Hot swap as a first-class operation (docs/deployment.md "Hot swap"): a scripted --swap-at is a
// period, the same in lockstep, realtime and in-process; lockstep with a swap equals in-process
// to the last bit. Domains 120..129; every process is stopped by its own process group.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "process.hpp"

namespace scara::test {
namespace {

struct SwapRun {
  nlohmann::json report;
  std::string trace;
};

SwapRun lockstep_run(const std::string& dir, int domain, const std::vector<std::string>& options) {
  Child dds(launch(dir, domain, "lockstep", "6", options), dir + ".log");
  EXPECT_EQ(dds.wait(120), 0) << read_file(dir + ".log");
  return {read_json(dir + "/report.json"), read_file(dir + "/trace.csv")};
}

TEST(Swap, LockstepSwapHappensAtJoinPlusSettleOnEveryRunAndEqualsInproc) {
  const std::string dir = fresh_dir("swap/lockstep");
  const std::vector<std::string> options{"--controller", "fadsc", "--swap-at", "3:dsc"};
  Child in(inproc(dir + "/inproc", "6", options), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0) << read_file(dir + "/inproc.log");
  const nlohmann::json inproc_report = read_json(dir + "/inproc/report.json");
  const std::string inproc_trace = read_file(dir + "/inproc/trace.csv");
  const SwapRun first = lockstep_run(dir + "/first", 120, options);
  const SwapRun second = lockstep_run(dir + "/second", 121, options);
  for (const SwapRun* run : {&first, &second}) {
    const nlohmann::json& swaps = run->report["arbitration"]["swaps"];
    ASSERT_EQ(swaps.size(), 1U) << run->report["arbitration"].dump(2);
    EXPECT_EQ(swaps[0]["period"], 4000) << "J + S = round(3 s / 1 ms) + 1000";
    EXPECT_EQ(swaps[0]["from"], 1);
    EXPECT_EQ(swaps[0]["to"], 2);
    EXPECT_EQ(swaps[0]["from_kind"], "fadsc");
    EXPECT_EQ(swaps[0]["to_kind"], "dsc");
    EXPECT_EQ(run->report["arbitration"]["launcher_swaps"][0]["result"], "done");
    EXPECT_EQ(run->report["joints"], inproc_report["joints"]) << "lockstep equals in-process to the last bit";
    EXPECT_EQ(run->report["arbitration"]["events"][0]["torque_step"], inproc_report["arbitration"]["events"][0]["torque_step"]);
    EXPECT_TRUE(run->trace == inproc_trace) << "trace.csv differs from the in-process one";
  }
  EXPECT_EQ(inproc_report["arbitration"]["events"][0]["period"], 4000);
}

struct Command {
  int code = -1;
  std::string output;
};

// One deploy/swap invocation, its exit status and what it printed.
Command swap_command(const std::string& dir, const std::string& name, std::vector<std::string> args) {
  std::vector<std::string> argv{"python3", kSource + "/deploy/swap", "--out", dir};
  argv.insert(argv.end(), args.begin(), args.end());
  Child c(argv, dir + "/" + name + ".log");
  Command r;
  r.code = c.wait(120);
  r.output = read_file(dir + "/" + name + ".log");
  return r;
}

// The plant's live status once it has run `periods` periods (null after the timeout).
nlohmann::json live_after(const std::string& dir, std::int64_t periods, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      const nlohmann::json live = read_json(dir + "/live_plant.json");
      if (live.value("periods", 0) >= periods) return live;
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return nullptr;
}

TEST(Swap, ToIdMakesARunningStandbyActiveAndListShowsEveryControllersState) {
  // Lockstep, so that a loaded machine changes nothing but the wall time; long enough in sim
  // time for five deploy/swap invocations, then stopped by SIGTERM (the launcher's clean stop).
  const std::string dir = fresh_dir("swap/to_id");
  Child dds(launch(dir, 122, "lockstep", "600", {"--controller", "fadsc", "--standby", "dsc"}), dir + "/launch.log");
  ASSERT_TRUE(live_after(dir, 500, 90).is_object()) << read_file(dir + "/launch.log");

  const Command before = swap_command(dir, "list-before", {"--list"});
  EXPECT_EQ(before.code, 0) << before.output;
  EXPECT_NE(before.output.find("  1  fadsc"), std::string::npos) << before.output;
  EXPECT_NE(before.output.find("active"), std::string::npos) << before.output;
  EXPECT_NE(before.output.find("  2  dsc"), std::string::npos) << before.output;
  EXPECT_NE(before.output.find("standby"), std::string::npos) << before.output;

  const Command wrong_id = swap_command(dir, "wrong-id", {"--to-id", "7"});
  EXPECT_EQ(wrong_id.code, 2) << wrong_id.output;
  EXPECT_NE(wrong_id.output.find("--to-id 7: no running controller has that id (running: 1 (fadsc), 2 (dsc))"),
            std::string::npos) << wrong_id.output;
  const Command wrong_kind = swap_command(dir, "wrong-kind", {"--to", "pid"});
  EXPECT_EQ(wrong_kind.code, 2) << wrong_kind.output;
  EXPECT_NE(wrong_kind.output.find("--to pid: not a registered control law (known: dsc, fadsc, ctc;"), std::string::npos)
      << wrong_kind.output;
  const Command already = swap_command(dir, "already", {"--to-id", "1"});
  EXPECT_EQ(already.code, 2) << already.output;
  EXPECT_NE(already.output.find("already the active one"), std::string::npos) << already.output;

  const Command to_id = swap_command(dir, "to-id", {"--to-id", "2"});
  EXPECT_EQ(to_id.code, 0) << to_id.output << read_file(dir + "/launch.log");
  EXPECT_NE(to_id.output.find("done: id 1 (fadsc) -> id 2 (dsc)"), std::string::npos) << to_id.output;
  const Command after = swap_command(dir, "list-after", {"--list"});
  EXPECT_NE(after.output.find("active id 2"), std::string::npos) << after.output;
  EXPECT_NE(after.output.find("standby, eligible"), std::string::npos) << "the old active still runs\n" << after.output;

  EXPECT_EQ(dds.stop(30), 1) << "stopped by SIGTERM: the launcher's interrupted run exits 1\n" << read_file(dir + "/launch.log");
  const nlohmann::json report = read_json(dir + "/report.json");
  const nlohmann::json& swaps = report["arbitration"]["swaps"];
  ASSERT_EQ(swaps.size(), 1U) << report["arbitration"].dump(2);
  EXPECT_EQ(swaps[0]["from"], 1);
  EXPECT_EQ(swaps[0]["to"], 2);
  EXPECT_EQ(report["arbitration"]["launcher_swaps"][0]["result"], "done");
  EXPECT_EQ(report["arbitration"]["launcher_swaps"][0]["source"], "deploy/swap --to-id");
}

}  // namespace
}  // namespace scara::test
