// Faults injected by period (--fault) over DDS in lockstep equal the in-process run with the same
// faults to the last bit (report.json joints, trace.csv), and the events fall at the periods
// docs/loop-decisions.md predicts. Domains 90..94; every process in its own group, stopped by it.
#include <gtest/gtest.h>

#include <cmath>

#include "process.hpp"
#include "scara/monitor/report.hpp"

namespace scara::test {
namespace {

struct Runs {
  nlohmann::json dds, in;
  std::string dds_trace, in_trace;
  std::vector<TraceRow> dds_rows;  // dds_trace, parsed
};

Runs run_both(const std::string& name, int domain, const std::vector<std::string>& options) {
  const std::string dir = fresh_dir(name);
  Child in(inproc(dir + "/inproc", "4", options), dir + "/inproc.log");
  const int in_code = in.wait(60);
  EXPECT_TRUE(in_code == 0 || in_code == 3) << read_file(dir + "/inproc.log");
  Child dds(launch(dir + "/dds", domain, "lockstep", "4", options), dir + "/launch.log");
  EXPECT_NE(dds.wait(120), -1) << read_file(dir + "/launch.log");
  Runs runs;
  runs.in = read_json(dir + "/inproc/report.json");
  runs.dds = read_json(dir + "/dds/report.json");
  runs.in_trace = read_file(dir + "/inproc/trace.csv");
  runs.dds_trace = read_file(dir + "/dds/trace.csv");
  runs.dds_rows = read_trace(dir + "/dds/trace.csv");
  // The same run to the last bit.
  EXPECT_EQ(runs.dds["clock"], "lockstep");
  EXPECT_EQ(runs.dds["periods"], runs.in["periods"]);
  EXPECT_EQ(runs.dds["joints"], runs.in["joints"]) << "report.json joints differ";
  EXPECT_TRUE(runs.dds_trace == runs.in_trace) << "trace.csv differs";
  EXPECT_EQ(runs.dds["lost_samples"], 0);
  EXPECT_EQ(runs.dds["deadline_misses"], runs.in["deadline_misses"]);
  EXPECT_EQ(runs.dds["rejected_commands"], runs.in["rejected_commands"]);
  EXPECT_EQ(runs.dds["command_loss"], runs.in["command_loss"]);
  const auto& a = runs.dds["arbitration"]["events"];
  const auto& b = runs.in["arbitration"]["events"];
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    for (const char* key : {"kind", "period", "from", "to", "torque_step", "last_from_period", "first_served_period",
                            "missed_periods"}) {
      EXPECT_EQ(a[i][key], b[i][key]) << "event " << i << " " << key;
    }
  }
  EXPECT_EQ(runs.dds["arbitration"]["final_active_id"], runs.in["arbitration"]["final_active_id"]);
  EXPECT_EQ(runs.dds["arbitration"]["source"], "the plant's final Metrics (DDS)");
  return runs;
}

// The torque the plant applied in period k, from the run's trace.csv (scara::read_trace).
JointVector torque_row(const std::vector<TraceRow>& trace, int period) {
  return period < static_cast<int>(trace.size()) ? trace[static_cast<std::size_t>(period)].tau
                                                 : JointVector::Constant(std::nan(""));
}

double max_abs_torque(const std::vector<TraceRow>& trace, int period) {
  return torque_row(trace, period).cwiseAbs().maxCoeff();
}

TEST(LockstepFaults, SilentActiveWithStandbyFailsOverAfterFPeriods) {
  const Runs r = run_both("faults_silent_standby", 90, {"--standby", "fadsc", "--fault", "silent:1@2000+50"});
  const auto& events = r.dds["arbitration"]["events"];
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["kind"], "failover");
  EXPECT_EQ(events[0]["period"], 2005) << "P + failover_after_periods";
  EXPECT_EQ(events[0]["first_served_period"], 2000) << "the standby serves from the first silent period";
  EXPECT_EQ(events[0]["missed_periods"], 0);
  EXPECT_EQ(r.dds["deadline_misses"], 0);
  EXPECT_EQ(r.dds["arbitration"]["final_active_id"], 2) << "the resumed controller stays a standby";
}

TEST(LockstepFaults, SilentOnlyControllerHoldsRampsAndStops) {
  const Runs r = run_both("faults_silent_alone", 91, {"--fault", "silent:1@2000+500"});
  const int H = 20, R = 50;
  EXPECT_EQ(r.dds["command_loss"]["held_periods"], H);
  EXPECT_EQ(r.dds["command_loss"]["ramped_periods"], R);
  EXPECT_EQ(r.dds["command_loss"]["safe_stop"], true);
  EXPECT_EQ(r.dds["command_loss"]["safe_stop_period"], 2000 + H + R);
  EXPECT_EQ(r.dds["safe_stop"], true);
  EXPECT_EQ(r.dds["deadline_misses"], 500);
  // Lockstep has no clock: a silent controller's misses are the loop's, none the host's.
  EXPECT_EQ(r.dds["deadline_miss_causes"]["host"], 0);
  EXPECT_EQ(r.dds["deadline_miss_causes"]["loop"], 500);
  EXPECT_EQ(torque_row(r.dds_rows, 2000 + H - 1), torque_row(r.dds_rows, 1999)) << "held";
  EXPECT_LT(max_abs_torque(r.dds_rows, 2000 + H + 10), max_abs_torque(r.dds_rows, 1999)) << "ramping";
  for (int k = 2000 + H + R; k < 4000; k += 97) EXPECT_EQ(max_abs_torque(r.dds_rows, k), 0.0) << k;
  EXPECT_EQ(max_abs_torque(r.dds_rows, 3999), 0.0) << "latched: commands after the silence are ignored";
}

TEST(LockstepFaults, NonFiniteActiveWithStandbyFailsOver) {
  const Runs r = run_both("faults_nan_standby", 92, {"--standby", "fadsc", "--fault", "nan:1@3000+20"});
  EXPECT_EQ(r.dds["rejected_commands"]["non_finite"], 20);
  const auto& events = r.dds["arbitration"]["events"];
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["period"], 3005);
  EXPECT_EQ(r.dds["deadline_misses"], 0);
}

TEST(LockstepFaults, DroppedStatesAreHeldWithinH) {
  const Runs r = run_both("faults_drop_state", 93, {"--fault", "drop-state@3000+5"});
  EXPECT_EQ(r.dds["deadline_misses"], 5);
  EXPECT_EQ(r.dds["command_loss"]["held_periods"], 5);
  EXPECT_EQ(r.dds["command_loss"]["safe_stop"], false);
  EXPECT_EQ(torque_row(r.dds_rows, 3004), torque_row(r.dds_rows, 2999));
}

TEST(LockstepFaults, DroppedReferencesAreHeldWithinH) {
  const Runs r = run_both("faults_drop_reference", 94, {"--fault", "drop-reference@1500+3"});
  EXPECT_EQ(r.dds["deadline_misses"], 3);
  EXPECT_EQ(r.dds["command_loss"]["held_periods"], 3);
}

}  // namespace
}  // namespace scara::test
