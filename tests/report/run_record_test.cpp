// One run record (issue 26 item 2): the plant's figures travel over the IDL's Metrics unchanged
// (every event the arbiter keeps, through a real serialization), and report.json is written by
// one library for every mode: the in-process keys are the distributed ones minus the keys only a
// clock has, the launcher's record is folded in by that library, and the stand-in comes from it.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "scara/dds/run_figures_msg.hpp"
#include "scara/monitor/report.hpp"
#include "scara_msgsPubSubTypes.h"

namespace {

using scara::loop::ArbitrationEvent;
using scara::loop::EventKind;
using scara::loop::RunFigures;

// Figures with every field set to a value of its own, and the arbiter's full cap of events.
RunFigures distinct_figures() {
  RunFigures f;
  f.clock = scara::loop::RunClock::kRealtime;
  f.final_report = true;
  f.periods = 6000;
  f.sim_time_s = 6.0;
  auto& d = f.decisions;
  d.misses = 11;
  d.max_consecutive_misses = 4;
  d.last_miss_period = 5000;
  d.longest_gap_end = 4999;  // not on the wire (the arbiter's working figure): stays -1 after a round trip
  d.served_by_standby = 3;
  d.promotion_requests = 2;
  d.slew_limited_periods = 7;
  d.final_active_id = 2;
  d.rejected = {1, 2, 3, 4, 5};
  d.command_loss.hold_periods = 21;
  d.command_loss.ramp_periods = 51;
  d.held_periods = 8;
  d.ramped_periods = 9;
  d.stopped_periods = 10;
  d.waiting_periods = 12;
  d.stop_period = 5900;
  for (int i = 0; i < scara::loop::kMaxControllers; ++i) {  // the IDL's bound, every field distinct
    const std::int64_t base = 1000 * (i + 1);
    f.compute.push_back({8 - i, {static_cast<std::uint64_t>(6000 - i), base + 1, base + 2, base + 3, base + 4, base + 5}});
  }
  for (int i = 0; i < scara::loop::kMaxEvents; ++i) {
    ArbitrationEvent e;
    e.kind = i % 2 == 0 ? EventKind::kSwap : EventKind::kFailover;
    e.period = 100 + i;
    e.from = 1 + i % 3;
    e.to = 2 + i % 3;
    e.torque_step = 0.5 * i;
    e.last_from_period = 99 + i;
    e.first_served_period = i % 2 == 0 ? -1 : 100 + i;
    e.missed_periods = static_cast<std::uint64_t>(i);
    e.takeover_ns = i % 2 == 0 ? -1 : 250000 + i;
    e.blend_periods = 10;
    e.before_samples = 1000;
    e.switch_period = 100 + i;
    e.level_before_samples = 1000;
    e.after_switch_samples = 500;
    e.level_settled_samples = 1000 - i;
    for (int j = 0; j < scara::kJointCount; ++j) {
      e.step(j) = i + 0.1 * j;
      e.max_change_after(j) = i + 0.2 * j;
      e.p99_change_before(j) = i + 0.3 * j + 1.0;
      e.level_p99_before(j) = i + 0.4 * j + 1.0;
      e.level_max_before(j) = i + 0.5 * j + 1.0;
      e.max_change_after_switch(j) = i + 0.6 * j;
      e.level_p99_settled(j) = i + 0.7 * j + 1.0;
      e.level_max_settled(j) = i + 0.8 * j + 1.0;
    }
    d.events.push_back(e);
  }
  f.answered_after_longest_gap = 1000;
  f.diverged = true;
  f.diverged_at_s = 5.9;
  f.safe_stop = true;
  f.plant_solver_fallbacks = 13;
  f.torque_rate_limited_periods = 14;
  f.release_slips = 15;
  f.slipped_periods = 16;
  f.miss_causes.host = 5;
  f.miss_causes.loop = 6;
  f.watchdog_expiries = 17;
  f.lockstep_state_resends = 18;
  f.latency = {5990, 80000, 90000, 99000, 99900, 123456};
  return f;
}

nlohmann::json report_of(const RunFigures& f) {
  nlohmann::json report = nlohmann::json::object();
  scara::add_run_figures(report, &f, 1e-3, {{1, "fadsc"}, {2, "dsc"}, {3, "ctc"}}, "test");
  return report;
}

TEST(RunRecord, MetricsCarriesEveryFigureAndAllTheArbitersEventsThroughTheWire) {
  const RunFigures sent = distinct_figures();
  scara::msg::Metrics message;
  scara::dds::to_msg(sent, 42, message);
  ASSERT_EQ(message.events().size(), static_cast<std::size_t>(scara::loop::kMaxEvents));
  ASSERT_EQ(message.compute().size(), static_cast<std::size_t>(scara::loop::kMaxControllers));
  // Through the real CDR serialization of the generated type, as a reader receives it.
  scara::msg::MetricsPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&message, &payload));
  scara::msg::Metrics received;
  ASSERT_TRUE(type.deserialize(&payload, &received));
  EXPECT_EQ(received.send_time_ns(), 42);
  EXPECT_EQ(received.seq(), sent.periods);
  const RunFigures back = scara::dds::from_msg(received);
  // Every field the report writes, compared through the one writer.
  EXPECT_EQ(report_of(back), report_of(sent));
  EXPECT_EQ(back.decisions.events.size(), sent.decisions.events.size());
  EXPECT_EQ(back.clock, sent.clock);
  EXPECT_EQ(back.final_report, sent.final_report);
  EXPECT_EQ(back.sim_time_s, sent.sim_time_s);
}

TEST(RunRecord, InProcessHasTheDistributedKeysButThoseOnlyAClockHas) {
  RunFigures in_process = distinct_figures();
  in_process.clock = scara::loop::RunClock::kInProcess;
  const nlohmann::json inproc = report_of(in_process);
  const nlohmann::json lockstep = report_of(distinct_figures());
  const std::set<std::string> clock_only = {"release_slips", "lockstep_watchdog_expiries", "lockstep_state_resends",
                                             "loop_latency_us", "controller_compute_us"};
  for (const auto& [key, value] : lockstep.items()) {
    EXPECT_EQ(inproc.contains(key), clock_only.count(key) == 0) << key;
  }
  for (const auto& [key, value] : inproc.items()) EXPECT_TRUE(lockstep.contains(key)) << key;
  EXPECT_TRUE(inproc["deadline_miss_detail"]["answered_after_longest_gap"].is_null());
  // Without the plant's final figures every one of them is null, never a 0.
  nlohmann::json none = nlohmann::json::object();
  scara::add_run_figures(none, nullptr, 1e-3, {}, "");
  for (const auto& [key, value] : lockstep.items()) {
    if (key == "diverged_at_s") continue;  // only when diverged
    EXPECT_TRUE(none.contains(key) && none[key].is_null()) << key;
  }
}

TEST(RunRecord, ArbitrationListsSwapsAndFailoversWithTheirKinds) {
  const nlohmann::json a = report_of(distinct_figures())["arbitration"];
  EXPECT_EQ(a["events"].size(), 64u);
  EXPECT_EQ(a["swaps"].size(), 32u);
  EXPECT_EQ(a["failovers"].size(), 32u);
  EXPECT_EQ(a["swaps"][0]["from_kind"], "fadsc");
  EXPECT_EQ(a["swaps"][0]["to_kind"], "dsc");
  EXPECT_EQ(a["failovers"][0]["to_kind"], "ctc");
  EXPECT_EQ(a["active_controller_final"], 2);
  EXPECT_EQ(a["active_kind_final"], "dsc");
  EXPECT_EQ(a["source"], "test");
  EXPECT_DOUBLE_EQ(a["failovers"][0]["takeover_ms"].get<double>(), 0.250001);  // realtime: measured
}

const nlohmann::json kLaunchRecord = {
    {"processes",
     {{"controllers",
       {{{"id", 1}, {"kind", "fadsc"}, {"pid", 10}, {"exit", 0}, {"stopped_by_launcher", true}},
        {{"id", 2}, {"kind", "dsc"}, {"pid", 11}, {"exit", -9}, {"stopped_by_launcher", false}}}},
      {"failed", {{{"process", "scara_controller id 2"}, {"exit", -9}}}},
      {"interrupted_by_signal", nullptr}}},
    {"launcher_swaps", {{{"result", "done"}}}},
    {"plant_status_final", true}};

// Moved from tests/launcher/test_teardown.py (the launcher no longer completes the report).
TEST(RunRecord, TheLaunchersRecordGivesKindsAndFates) {
  RunFigures f = distinct_figures();
  f.decisions.events.resize(2);  // a swap 1 -> 2, then a failover 2 -> 3
  f.decisions.events[1].from = 1;
  f.decisions.events[1].to = 2;
  nlohmann::json report = nlohmann::json::object();
  scara::add_run_figures(report, &f, 1e-3, scara::kinds_of(kLaunchRecord), "the plant's final Metrics (DDS)");
  scara::add_launch_record(report, kLaunchRecord);
  const nlohmann::json& a = report["arbitration"];
  EXPECT_EQ(a["source"], "the plant's final Metrics (DDS)");
  EXPECT_EQ(a["failovers"][0]["from_kind"], "fadsc");
  EXPECT_EQ(a["failovers"][0]["to_kind"], "dsc");
  EXPECT_EQ(a["active_kind_final"], "dsc");
  EXPECT_TRUE(a["plant_status_final"].get<bool>());
  EXPECT_EQ(a["launcher_swaps"], nlohmann::json::array({{{"result", "done"}}}));
  EXPECT_EQ(report["processes"]["failed"], nlohmann::json::array({{{"process", "scara_controller id 2"}, {"exit", -9}}}));
  EXPECT_TRUE(report["processes"]["interrupted_by_signal"].is_null());
  nlohmann::json untouched = {{"arbitration", nullptr}};
  scara::add_launch_record(untouched, nullptr);
  EXPECT_FALSE(untouched.contains("processes"));
}

TEST(RunRecord, WithoutTheMonitorsReportThePlantsStatusStandsInAndSaysSo) {
  RunFigures f = distinct_figures();
  f.decisions.events.resize(1);
  const nlohmann::json live = {{"final", true},
                               {"periods", 120},
                               {"deadline_misses", 3},
                               {"active_controller", 1},
                               {"arbitration", scara::arbitration_json(f.decisions, 1e-3, false)}};
  std::vector<scara::TraceRow> trace(100);
  trace[50].q(0) = 0.25;  // the tracking figures come from the rows there are
  nlohmann::json launch = kLaunchRecord;
  launch["processes"]["interrupted_by_signal"] = 2;
  scara::RunDescription run{"paper", "fadsc", 1, "lockstep", true, {}};
  const nlohmann::json report = scara::stand_in_report(run, trace, 1e-3, live, launch);
  EXPECT_FALSE(report["complete"].get<bool>());
  EXPECT_EQ(report["periods"], 120);
  EXPECT_EQ(report["deadline_misses"], 3);
  EXPECT_NE(report["note"].get<std::string>().find("the monitor wrote no report"), std::string::npos);
  EXPECT_NE(report["arbitration"]["source"].get<std::string>().find("status file"), std::string::npos);
  EXPECT_EQ(report["arbitration"]["events"][0]["to_kind"], "dsc");
  EXPECT_EQ(report["processes"]["interrupted_by_signal"], 2);
  EXPECT_DOUBLE_EQ(report["joints"][0]["mape"].get<double>(), 0.25);
  EXPECT_EQ(report["lost_samples"], 20);
  EXPECT_EQ(report["trace"]["rows"], 100);
  // A plant status that is not final (the plant died too): the events it had so far.
  const nlohmann::json live_only = {{"periods", 80}, {"active_controller", 2}, {"served_by_standby", 1},
                                    {"promotion_requests", 0}, {"slew_limited_periods", 0},
                                    {"events", {scara::event_json(f.decisions.events[0], 1e-3, false)}}};
  const nlohmann::json not_final = scara::stand_in_report(run, trace, 1e-3, live_only, nullptr);
  EXPECT_EQ(not_final["arbitration"]["final_active_id"], 2);
  EXPECT_EQ(not_final["arbitration"]["swaps"].size(), 1u);
  EXPECT_NE(not_final["arbitration"]["source"].get<std::string>().find("status file"), std::string::npos);
  EXPECT_FALSE(not_final.contains("processes"));
  // Over DDS without the plant's final Metrics: the launcher's record brings its status file.
  nlohmann::json without_final = {{"arbitration", nullptr}};
  scara::add_launch_record(without_final, {{"plant_status", live_only}, {"processes", launch["processes"]}});
  EXPECT_EQ(without_final["arbitration"]["events"].size(), 1u);
  EXPECT_EQ(without_final["arbitration"]["active_kind_final"], "dsc");
  EXPECT_FALSE(without_final["arbitration"]["plant_status_final"].get<bool>());
}

}  // namespace
