// Hot swap as a first-class operation (docs/deployment.md "Hot swap"): a scripted --swap-at is a
// period, the same in lockstep, realtime and in-process; lockstep with a swap equals in-process
// to the last bit. Domains 120..129; every process is stopped by its own process group.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace scara::test
