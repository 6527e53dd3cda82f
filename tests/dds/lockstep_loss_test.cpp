// Best-effort state readers in lockstep (docs/dds.md "Lockstep speed", issue 31): the plant
// re-sends a state until every expected answer is in (loop/lockstep_resend.hpp), so a reader that
// matched late loses nothing; a state that is lost for good is reported by name, never absorbed.
// Domains 171..173; every process in its own group, stopped by it.
#include <gtest/gtest.h>

#include <memory>

#include "process.hpp"
#include "scara/monitor/report.hpp"

namespace scara::test {
namespace {

// A state lost on the link for good (lose-state: controller 1's reader loses every copy of period
// 2000; the plant does not know): the plant re-sends it 8 times, its watchdog gives up on the
// controller, and when state 2001 arrives the controller stops, naming the topic and the period.
TEST(LockstepLoss, AStateLostForGoodStopsTheControllerNamingTopicAndPeriod) {
  const std::string dir = fresh_dir("lockstep_loss/lost");
  Child in(inproc(dir + "/inproc", "3"), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0) << read_file(dir + "/inproc.log");
  Child dds(launch(dir + "/dds", 171, "lockstep", "3", {"--fault", "lose-state:1@2000+1"}), dir + "/launch.log");
  const int code = dds.wait(120);
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_EQ(code, 1) << log;  // a process failed: the run is reported as failed
  const std::string named = "the state of period 2000 never arrived on scara/joint_state";
  EXPECT_NE(read_file(dir + "/dds/controller.log").find(named), std::string::npos) << read_file(dir + "/dds/controller.log");
  EXPECT_NE(log.find(named), std::string::npos) << "the launcher quotes it: " << log;
  EXPECT_NE(log.find("exit status 7"), std::string::npos) << log;
  const auto r = read_json(dir + "/dds/report.json");
  EXPECT_EQ(r["lockstep_state_resends"], 8) << "every re-send of period 2000, and no other";
  EXPECT_GE(r["lockstep_watchdog_expiries"].get<int>(), 1);
  // Up to the loss, the run is the in-process run, row for row.
  const std::vector<TraceRow> got = read_trace(dir + "/dds/trace.csv");
  const std::vector<TraceRow> want = read_trace(dir + "/inproc/trace.csv");
  ASSERT_GE(got.size(), 2000U);
  for (std::size_t k = 0; k < 2000; ++k) {
    ASSERT_EQ(got[k].tau, want[k].tau) << "period " << k;
  }
}

TEST(LockstepLoss, TheInProcessLoopRefusesALinkFaultByName) {
  const std::string dir = fresh_dir("lockstep_loss/inproc");
  Child in(inproc(dir + "/inproc", "1", {"--fault", "lose-state:1@10+1"}), dir + "/inproc.log");
  EXPECT_EQ(in.wait(60), 2);
  const std::string log = read_file(dir + "/inproc.log");
  EXPECT_NE(log.find("'lose-state:1@10+1'"), std::string::npos) << log;
  EXPECT_NE(log.find("in-process loop does not have"), std::string::npos) << log;
}

// The start-up window of a best-effort reader (issue 31: 1 of 15 such runs stalled at period 32
// before the re-send): fifteen 1 s lockstep runs beside stress-ng --cpu 2, each complete, lossless
// and equal to the in-process run.
TEST(LockstepLoss, FifteenBestEffortStartsBesideStressNgAllRunAndEqualInProcess) {
  const std::string dir = fresh_dir("lockstep_loss/starts");
  Child in(inproc(dir + "/inproc", "1"), dir + "/inproc.log");
  ASSERT_EQ(in.wait(60), 0) << read_file(dir + "/inproc.log");
  const auto want = read_json(dir + "/inproc/report.json");
  const std::string want_trace = read_file(dir + "/inproc/trace.csv");
  auto stress = std::make_unique<Child>(std::vector<std::string>{"stress-ng", "--cpu", "2", "--timeout", "300s", "--quiet"},
                                        dir + "/stress-ng.log", false);
  long long resends = 0;
  for (int i = 0; i < 15; ++i) {
    const std::string run = dir + "/run" + std::to_string(i);
    Child dds(launch(run, 172, "lockstep", "1"), run + ".log");
    ASSERT_EQ(dds.wait(120), 0) << "run " << i << ": " << read_file(run + ".log");
    const auto r = read_json(run + "/report.json");
    EXPECT_EQ(r["periods"], 1000) << "run " << i;
    EXPECT_EQ(r["lost_samples"], 0) << "run " << i;
    EXPECT_EQ(r["lockstep_watchdog_expiries"], 0) << "run " << i;
    EXPECT_EQ(r["joints"], want["joints"]) << "run " << i;
    EXPECT_TRUE(read_file(run + "/trace.csv") == want_trace) << "run " << i << ": trace.csv differs";
    resends += r["lockstep_state_resends"].get<long long>();
  }
  stress.reset();
  std::printf("[ starts ] 15 lockstep runs beside stress-ng, %lld state re-sends in all\n", resends);
}

}  // namespace
}  // namespace scara::test
