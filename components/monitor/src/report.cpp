#include "scara/monitor/report.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <limits>
#include <vector>
#include <sstream>
#include <stdexcept>

namespace scara {

namespace {
std::vector<double> joint_list(const JointVector& v) { return std::vector<double>(v.data(), v.data() + kJointCount); }
}  // namespace

nlohmann::json bumpless_json(const loop::ArbitrationEvent& e) {
  // The laws' own level: max(2 p99, max) of |Δτ| over the 1000 periods before the switch and over
  // the 1000 from 600 after it, per joint; the ratio is the largest |Δτ| of the 500 periods from the
  // switch over that level (loop/arbiter.hpp; docs/deployment.md "Bumpless under real timing").
  std::vector<double> level, ratio;
  for (int j = 0; j < kJointCount; ++j) {
    double l = std::max(2.0 * e.level_p99_before(j), e.level_max_before(j));
    if (e.level_settled_samples > 0) l = std::max({l, 2.0 * e.level_p99_settled(j), e.level_max_settled(j)});
    level.push_back(l);
    ratio.push_back(l > 0.0 ? e.max_change_after_switch(j) / l : std::numeric_limits<double>::quiet_NaN());
  }
  const auto joints = joint_list;
  return {{"switch_period", e.switch_period},
          {"level", level},
          {"max_change_after_switch", joints(e.max_change_after_switch)},
          {"after_switch_periods", e.after_switch_samples},
          {"ratio", ratio},
          {"p99_change_before_switch", joints(e.level_p99_before)},
          {"max_change_before_switch", joints(e.level_max_before)},
          {"before_switch_periods", e.level_before_samples},
          {"p99_change_settled", joints(e.level_p99_settled)},
          {"max_change_settled", joints(e.level_max_settled)},
          {"settled_periods", e.level_settled_samples}};
}

namespace {
nlohmann::json kind_of(const ControllerKinds& kinds, std::int32_t id) {
  const auto it = kinds.find(id);
  return it == kinds.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second);
}

// A swap's smoothness: the largest |Δτ| after the swap against the loop's own p99 before it, per joint.
nlohmann::json swap_smoothness_json(const loop::ArbitrationEvent& e) {
  std::vector<double> ratio;
  for (int j = 0; j < kJointCount; ++j) {
    ratio.push_back(e.p99_change_before(j) > 0.0 ? e.max_change_after(j) / e.p99_change_before(j)
                                                 : std::numeric_limits<double>::quiet_NaN());
  }
  return {{"blend_periods", e.blend_periods},
          {"step", joint_list(e.step)},
          {"max_change_after", joint_list(e.max_change_after)},
          {"p99_change_before", joint_list(e.p99_change_before)},
          {"before_periods", e.before_samples},
          {"after_periods", 100},
          {"max_after_over_p99_before", ratio}};
}
}  // namespace

nlohmann::json event_json(const loop::ArbitrationEvent& e, double period_s, bool wall_clock,
                          const ControllerKinds& kinds) {
  nlohmann::json smoothness = e.kind == loop::EventKind::kSwap ? swap_smoothness_json(e) : nlohmann::json(nullptr);
  if (e.switch_period >= 0) {
    if (smoothness.is_null()) smoothness = nlohmann::json::object();
    smoothness.update(bumpless_json(e));
  }
  return {{"smoothness", smoothness},
          {"kind", loop::to_string(e.kind)},
          {"period", e.period},
          {"t_s", static_cast<double>(e.period) * period_s},
          {"from", e.from},
          {"to", e.to},
          {"from_kind", kind_of(kinds, e.from)},
          {"to_kind", kind_of(kinds, e.to)},
          {"torque_step", e.torque_step},
          {"last_from_period", e.last_from_period},
          {"first_served_period", e.first_served_period},
          {"missed_periods", e.missed_periods},
          {"blend_periods", e.blend_periods},
          {"takeover_ms", wall_clock && e.takeover_ns >= 0 ? nlohmann::json(static_cast<double>(e.takeover_ns) / 1e6)
                                                           : nlohmann::json(nullptr)}};
}

nlohmann::json arbitration_json(const loop::DecisionRecord& f, double period_s, bool wall_clock,
                                const ControllerKinds& kinds, const std::string& source) {
  nlohmann::json events = nlohmann::json::array(), swaps = nlohmann::json::array(),
                 failovers = nlohmann::json::array();
  for (const loop::ArbitrationEvent& e : f.events) {
    events.push_back(event_json(e, period_s, wall_clock, kinds));
    (e.kind == loop::EventKind::kSwap ? swaps : failovers).push_back(events.back());
  }
  return {{"final_active_id", f.final_active_id},
          {"active_controller_final", f.final_active_id},
          {"active_kind_final", kind_of(kinds, f.final_active_id)},
          {"served_by_standby", f.served_by_standby},
          {"promotion_requests", f.promotion_requests},
          {"slew_limited_periods", f.slew_limited_periods},
          {"source", source},
          {"events", events},
          {"swaps", swaps},
          {"failovers", failovers}};
}

void add_run_figures(nlohmann::json& report, const loop::RunFigures* figures, double period_s,
                     const ControllerKinds& kinds, const std::string& source) {
  const bool clock = figures == nullptr || figures->clock != loop::RunClock::kInProcess;
  const auto figure = [&](auto&& value) { return figures ? nlohmann::json(value) : nlohmann::json(nullptr); };
  static const loop::RunFigures kNone;  // the shape of the keys when there are no figures (all null)
  const loop::RunFigures& f = figures ? *figures : kNone;
  const loop::DecisionRecord& d = f.decisions;
  report["diverged"] = figure(f.diverged);
  if (f.diverged) report["diverged_at_s"] = f.diverged_at_s;
  report["safe_stop"] = figure(f.safe_stop);
  report["plant_solver_fallbacks"] = figure(f.plant_solver_fallbacks);
  report["torque_rate_limited_periods"] = figure(f.torque_rate_limited_periods);
  report["deadline_misses"] = figure(d.misses);
  report["deadline_miss_detail"] = figure(nlohmann::json{{"max_consecutive", d.max_consecutive_misses},
                                                         {"last_period", d.last_miss_period},
                                                         {"answered_after_longest_gap", clock ? nlohmann::json(f.answered_after_longest_gap)
                                                                                                : nlohmann::json(nullptr)}});
  // The plant's classification of its misses (loop/miss_cause.hpp): host + loop = deadline_misses.
  report["deadline_miss_causes"] = figure(nlohmann::json{{"host", f.miss_causes.host}, {"loop", f.miss_causes.loop}});
  report["rejected_commands"] = figure(rejected_commands_json(d.rejected));
  report["arbitration"] = figure(arbitration_json(d, period_s, f.clock == loop::RunClock::kRealtime, kinds, source));
  report["command_loss"] = figure(command_loss_json(d, period_s));
  if (!clock) return;
  report["release_slips"] = figure(nlohmann::json{{"count", f.release_slips}, {"slipped_periods", f.slipped_periods}});
  report["lockstep_watchdog_expiries"] = figure(f.watchdog_expiries);
  report["lockstep_state_resends"] = figure(f.lockstep_state_resends);
  // The same percentile object for the loop latency and each controller's update() times.
  const auto percentiles = [](const loop::LatencySummary& l) {
    const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
    return nlohmann::json{{"p50", us(l.p50_ns)},   {"p90", us(l.p90_ns)}, {"p99", us(l.p99_ns)},
                          {"p999", us(l.p999_ns)}, {"max", us(l.max_ns)}, {"samples", l.samples}};
  };
  report["loop_latency_us"] = figure(percentiles(f.latency));
  nlohmann::json compute = nlohmann::json::object();  // over the commands the plant accepted
  for (const loop::ComputeSummary& c : f.compute) compute[std::to_string(c.controller_id)] = percentiles(c.time);
  report["controller_compute_us"] = figure(compute);
}

ControllerKinds kinds_of(const nlohmann::json& launch) {
  ControllerKinds kinds;
  if (!launch.is_object() || !launch.contains("processes")) return kinds;
  for (const auto& c : launch["processes"].value("controllers", nlohmann::json::array())) {
    kinds[c.at("id").get<std::int32_t>()] = c.at("kind").get<std::string>();
  }
  return kinds;
}

namespace {
// The kinds of a record's ids, filled into an "arbitration" object written without them.
void add_kinds(nlohmann::json& arbitration, const ControllerKinds& kinds) {
  const auto kind = [&](const nlohmann::json& id) { return id.is_number_integer() ? kind_of(kinds, id.get<std::int32_t>())
                                                                                  : nlohmann::json(nullptr); };
  for (const char* list : {"events", "swaps", "failovers"}) {
    for (auto& e : arbitration[list]) {
      e["from_kind"] = kind(e["from"]);
      e["to_kind"] = kind(e["to"]);
    }
  }
  arbitration["active_kind_final"] = kind(arbitration["active_controller_final"]);
}
}  // namespace

nlohmann::json arbitration_from_status(const nlohmann::json& status, const ControllerKinds& kinds) {
  if (!status.is_object()) return nullptr;
  nlohmann::json a;
  if (status.value("final", false) && status.contains("arbitration")) {
    a = status["arbitration"];  // the plant's whole record, written there at its end
  } else {
    a = {{"final_active_id", status.value("active_controller", -1)},
         {"active_controller_final", status.value("active_controller", -1)},
         {"served_by_standby", status.value("served_by_standby", 0)},
         {"promotion_requests", status.value("promotion_requests", 0)},
         {"slew_limited_periods", status.value("slew_limited_periods", 0)},
         {"events", status.value("events", nlohmann::json::array())},
         {"swaps", nlohmann::json::array()},
         {"failovers", nlohmann::json::array()}};
    for (const auto& e : a["events"]) (e.value("kind", "") == "swap" ? a["swaps"] : a["failovers"]).push_back(e);
  }
  a["source"] = "the plant's status file (its final Metrics never reached the monitor)";
  add_kinds(a, kinds);
  return a;
}

void add_launch_record(nlohmann::json& report, const nlohmann::json& launch) {
  if (!launch.is_object()) return;
  report["processes"] = launch.value("processes", nlohmann::json(nullptr));
  auto& arbitration = report["arbitration"];
  if (arbitration.is_null()) arbitration = arbitration_from_status(launch.value("plant_status", nlohmann::json()), kinds_of(launch));
  if (!arbitration.is_object()) return;
  arbitration["launcher_swaps"] = launch.value("launcher_swaps", nlohmann::json::array());
  arbitration["plant_status_final"] = launch.value("plant_status_final", false);
}

namespace {
nlohmann::json span_json(const PeriodSpan& span) {
  return {{"count", span.count}, {"first", span.first}, {"last", span.last}};
}
}  // namespace

void add_losses(nlohmann::json& report, const LossLedger& ledger, std::int64_t reader_history_depth,
                std::int64_t writer_history_depth) {
  const auto depth = [](std::int64_t d) { return d >= 0 ? nlohmann::json(d) : nlohmann::json(nullptr); };
  report["lost_samples"] = ledger.lost_samples();
  report["lost_samples_detail"] = {{"state", ledger.state().count},
                                   {"reference", ledger.reference().count},
                                   {"decision", ledger.decision().count},
                                   {"first_missing_state", ledger.state().first}};
  report["overload"] = {
      {"verdict", ledger.overloaded() ? "overloaded" : "kept_up"},
      {"lost_periods", span_json(ledger.any())},
      {"trace_rows_missing", span_json(ledger.rows_missing())},
      {"by_stream", {{"state", span_json(ledger.state())},
                     {"reference", span_json(ledger.reference())},
                     {"decision", span_json(ledger.decision())}}},
      {"max_lag_periods", ledger.max_lag_periods()},
      {"reader_history_depth", depth(reader_history_depth)},
      {"writer_history_depth", depth(writer_history_depth)}};
}

nlohmann::json stand_in_report(const RunDescription& run, const std::vector<TraceRow>& trace, double period_s,
                               const nlohmann::json& plant_status, const nlohmann::json& launch) {
  TrackingMetrics metrics;
  ControlEffort effort;
  for (const TraceRow& row : trace) {
    metrics.add(row.q - row.qd, period_s);
    effort.add(row.tau, period_s);
  }
  const nlohmann::json status = plant_status.is_object() ? plant_status : nlohmann::json::object();
  nlohmann::json report = make_report(run, metrics, effort, status.value("periods", std::int64_t{0}));
  add_run_figures(report, nullptr, period_s, {}, "");
  report["complete"] = false;
  report["plant_final_report"] = false;
  report["note"] = "the monitor wrote no report; figures from the plant's status file and the " +
                   std::to_string(trace.size()) + " complete rows of its trace.csv";
  report["deadline_misses"] = status.value("deadline_misses", nlohmann::json(nullptr));
  report["arbitration"] = arbitration_from_status(plant_status, kinds_of(launch));
  report["adaptive_weight_norm"] = 0.0;  // the applied answers' ||phi|| went with the monitor
  const auto rows = static_cast<std::int64_t>(trace.size());
  const std::int64_t periods = report["periods"].get<std::int64_t>();
  // The periods past the last complete row are the ones the monitor lost by dying.
  LossLedger lost;  // the periods past the last complete row: their states went with the monitor
  for (std::int64_t k = rows; k < periods; ++k) lost.settle(static_cast<std::uint64_t>(k), false, true, true);
  add_losses(report, lost, -1, -1);
  report["overload"]["verdict"] = "not_recorded";  // a dead monitor's losses say nothing about load
  report["overload"]["max_lag_periods"] = nullptr;
  const TimingMonitor no_timing(TimingMonitor::Config{.event_capacity = 0});
  const nlohmann::json timing = timing_report(no_timing);  // the monitor's timing went with it: empty
  for (const auto& [key, value] : timing.items()) report[key] = value;
  report["trace"] = {{"complete", false}, {"rows", rows}, {"error", "the monitor died"},
                     {"first_missing_period", rows < periods ? rows : -1}, {"rows_not_written", 0}};
  report["coverage"] = {{"mode", "run"}, {"joined_at_period", 0}, {"first_period", 0}, {"resumed_rows", 0},
                        {"rows_recorded", rows}, {"trace_rows", rows},
                        {"not_in_trace", periods > rows ? periods - rows : 0}, {"metrics_periods", rows}};
  report["monitor_lost"] = {{"before_join", 0}, {"gap_periods", nullptr}, {"state_gaps", 0}, {"reference_gaps", 0}};
  add_launch_record(report, launch);
  return report;
}

nlohmann::json rejected_commands_json(const loop::RejectionCounts& r) {
  return {{"non_finite", r.non_finite},
          {"stale_or_duplicate", r.stale},
          {"unknown_controller", r.unknown_controller},
          {"late", r.late},
          {"out_of_range", r.out_of_range}};
}

nlohmann::json command_loss_json(const loop::DecisionRecord& f, double period_s) {
  const bool stopped = f.stop_period >= 0;
  const int budget = f.command_loss.hold_periods + f.command_loss.ramp_periods;
  return {{"hold_periods", f.command_loss.hold_periods},
          {"ramp_periods", f.command_loss.ramp_periods},
          {"held_periods", f.held_periods},
          {"ramped_periods", f.ramped_periods},
          {"stopped_periods", f.stopped_periods},
          {"waiting_periods", f.waiting_periods},
          {"safe_stop", stopped},
          {"safe_stop_period", stopped ? nlohmann::json(f.stop_period) : nlohmann::json(nullptr)},
          {"safe_stop_t_s", stopped ? nlohmann::json(static_cast<double>(f.stop_period) * period_s) : nlohmann::json(nullptr)},
          {"reason", stopped ? nlohmann::json("no accepted command for " + std::to_string(budget) +
                                              " periods (hold " + std::to_string(f.command_loss.hold_periods) +
                                              ", ramp " + std::to_string(f.command_loss.ramp_periods) +
                                              "): torque off, latched")
                             : nlohmann::json(nullptr)}};
}

nlohmann::json provenance_json(const Provenance& p) {
  const auto optional = [](const auto& value) { return value ? nlohmann::json(*value) : nlohmann::json(nullptr); };
  return {{"scenario", {{"file", p.scenario_file}, {"sha256", p.scenario_sha256}}},
          {"overrides", p.overrides},
          {"commit", {{"id", p.commit}, {"dirty", optional(p.commit_dirty)}}},
          {"command_line", p.command_line},
          {"versions", {{"fastdds", optional(p.fastdds)}, {"cyclonedds", optional(p.cyclonedds)},
                        {"eigen", p.eigen}, {"compiler", p.compiler}}},
          {"host", p.host},
          {"started_utc", p.started_utc}};
}

nlohmann::json make_report(const RunDescription& run, const TrackingMetrics& metrics,
                           const ControlEffort& effort, std::int64_t periods) {
  nlohmann::json joints = nlohmann::json::array();
  const JointVector iae_mean = metrics.iae_mean();
  const JointVector tau_rms = effort.rms();
  const JointVector tau_tv = effort.total_variation_per_s();
  for (int j = 0; j < kJointCount; ++j) {
    joints.push_back({{"mape", metrics.mape()(j)}, {"iae", metrics.iae()(j)}, {"iae_mean", iae_mean(j)},
                      {"tau_rms", tau_rms(j)}, {"tau_tv_per_s", tau_tv(j)}});
  }
  return {{"schema_version", kReportSchemaVersion}, {"provenance", provenance_json(run.provenance)},
          {"scenario", run.scenario},   {"controller", run.controller},
          {"trajectory", run.trajectory}, {"clock", run.clock},
          {"disturbance", run.disturbance}, {"duration_s", metrics.duration_s()},
          {"periods", periods},          {"joints", joints}};
}


nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  nlohmann::json value = nlohmann::json::parse(in, nullptr, false);
  return value.is_discarded() ? nlohmann::json(nullptr) : value;
}

void write_report(const std::string& path, const nlohmann::json& report) {
  // 17 significant digits so that a report read back reproduces every double exactly.
  write_file_atomically(path, report.dump(2) + "\n", "report");
}

namespace {
constexpr const char* kTraceHeader = "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4\n";

// Length of the prefix of `text` that ends with its last newline (0: none).
std::size_t complete_prefix(const std::string& text) {
  const auto at = text.rfind('\n');
  return at == std::string::npos ? 0 : at + 1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TraceWriter::TraceWriter(const std::string& path, int rows_per_flush, bool append)
    : path_(path), rows_per_flush_(rows_per_flush < 1 ? 1 : rows_per_flush) {
  buffer_.reserve(static_cast<std::size_t>(rows_per_flush_ + 1) * 320);
  const std::string existing = append ? slurp(path) : std::string();
  const std::size_t keep = complete_prefix(existing);
  if (append && keep > 0 && existing.compare(0, std::strlen(kTraceHeader), kTraceHeader) == 0) {
    descriptor_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
    if (::ftruncate(descriptor_, static_cast<off_t>(keep)) != 0 ||
        ::lseek(descriptor_, 0, SEEK_END) < 0) {
      throw std::runtime_error("cannot cut the partial row of trace '" + path + "': " + std::strerror(errno));
    }
    offset_ = complete_offset_ = static_cast<off_t>(keep);
    return;
  }
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
  header_lines_ = 1;
  buffer_ = kTraceHeader;
  flush();
}

std::vector<TraceRow> read_trace(const std::string& path) {
  std::vector<TraceRow> rows;
  const std::string text = slurp(path);
  const std::size_t end = complete_prefix(text);
  std::size_t at = text.find('\n');
  if (at == std::string::npos || at + 1 > end) return rows;
  ++at;  // past the header
  while (at < end) {
    const std::size_t line_end = text.find('\n', at);
    const std::string line = text.substr(at, line_end - at);
    at = line_end + 1;
    double v[13];
    int n = 0;
    const char* p = line.c_str();
    char* next = nullptr;
    for (; n < 13; ++n) {
      v[n] = std::strtod(p, &next);
      if (next == p) break;
      p = next;
      if (*p == ',') ++p;
    }
    if (n != 13) continue;  // not a full row
    TraceRow row;
    row.t = v[0];
    for (int j = 0; j < kJointCount; ++j) {
      row.q(j) = v[1 + j];
      row.qd(j) = v[5 + j];
      row.tau(j) = v[9 + j];
    }
    rows.push_back(row);
  }
  return rows;
}


nlohmann::json percentiles_us(const LatencyHistogram& h) {
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
  return {{"p50", us(h.percentile_ns(0.50))},   {"p90", us(h.percentile_ns(0.90))},
          {"p99", us(h.percentile_ns(0.99))},   {"p999", us(h.percentile_ns(0.999))},
          {"max", us(h.max_ns())},              {"samples", h.count()}};
}

nlohmann::json timing_report(const TimingMonitor& timing, std::size_t list_cap) {
  nlohmann::json sources = nlohmann::json::object();
  nlohmann::json lists = nlohmann::json::object();
  for (int s = 0; s < kMissSourceCount; ++s) {
    const auto source = static_cast<MissSource>(s);
    sources[source_name(source)] = timing.timeline().count(source);
    lists[source_name(source)] = nlohmann::json::array();
  }
  std::array<std::size_t, kMissSourceCount> listed{};
  for (const MissEvent& e : timing.timeline().events()) {
    auto& n = listed[static_cast<std::size_t>(e.source)];
    if (n++ >= list_cap) continue;
    nlohmann::json item = {{"t", e.t_s}, {"period", e.period}, {"mono_ns", e.mono_ns}};
    if (e.detail_ns != 0) item["interarrival_ms"] = static_cast<double>(e.detail_ns) / 1e6;
    lists[source_name(e.source)].push_back(item);
  }
  nlohmann::json truncated = nlohmann::json::object();
  for (int s = 0; s < kMissSourceCount; ++s) {
    const auto source = static_cast<MissSource>(s);
    const std::uint64_t count = timing.timeline().count(source);
    truncated[source_name(source)] = count > list_cap ? count - list_cap : 0;
  }
  sources["plant_unlocated"] = timing.unlocated_plant_misses();
  sources["plant_before_join"] = timing.plant_misses_before_join();
  sources["plant_longest_run"] = timing.timeline().longest_run(MissSource::kPlant);
  sources["state_late_periods"] = timing.late_state_periods();
  sources["dds_deadline_status"] = nullptr;  // not used: misfires at 1-2 ms periods in Fast DDS 2.9.1
  const auto stream = [](const StreamWatch& w) {
    return nlohmann::json{{"first_seq", w.started() ? static_cast<std::int64_t>(w.first_seq()) : -1},
                          {"last_seq", w.started() ? static_cast<std::int64_t>(w.last_seq()) : -1},
                          {"received", w.received()},
                          {"gaps", w.missing()},
                          {"late", w.late()},
                          {"late_after_ms", static_cast<double>(w.late_after_ns()) / 1e6},
                          {"out_of_order", w.out_of_order()},
                          {"interarrival_us", percentiles_us(w.interarrival())}};
  };
  return {{"deadline_miss_sources", sources},
          {"miss_timeline", {{"events", lists}, {"truncated", truncated},
                             {"stored", timing.timeline().events().size()},
                             {"dropped", timing.timeline().dropped()}}},
          {"monitor_latency_us", percentiles_us(timing.latency())},
          {"plant_wake_jitter_us", percentiles_us(timing.wake_late())},
          {"arrivals", {{"state", stream(timing.states())}, {"reference", stream(timing.references())}}}};
}

void write_histogram_csv(const std::string& path, const LatencyHistogram& h) {
  std::string text = "bin_us,count\n";
  char line[64];
  const auto& bins = h.bins();
  for (std::size_t i = 0; i < bins.size(); ++i) {
    if (bins[i] == 0) continue;
    const double lower_us = static_cast<double>(static_cast<std::int64_t>(i) * h.bin_width_ns()) / 1e3;
    std::snprintf(line, sizeof line, "%g,%llu\n", lower_us, static_cast<unsigned long long>(bins[i]));
    text += line;
  }
  write_file_atomically(path, text);
}

void write_misses_csv(const std::string& path, const MissTimeline& timeline) {
  std::vector<MissEvent> events = timeline.events();
  std::stable_sort(events.begin(), events.end(), [](const MissEvent& a, const MissEvent& b) { return a.period < b.period; });
  std::string text = "t,period,source\n";
  char line[96];
  for (const MissEvent& e : events) {
    std::snprintf(line, sizeof line, "%.6f,%lld,%s\n", e.t_s, static_cast<long long>(e.period), source_name(e.source));
    text += line;
  }
  write_file_atomically(path, text);
}

TraceWriter::~TraceWriter() {
  try {
    flush();
  } catch (const std::exception&) {
    // Nothing to report to from a destructor; an explicit flush() reports the error.
  }
  if (descriptor_ >= 0) ::close(descriptor_);
}

void TraceWriter::write(double time_s, const JointVector& q, const JointVector& qd, const JointVector& tau) {
  if (failed_) return;
  char row[512];
  int length = std::snprintf(row, sizeof row, "%.17g", time_s);
  const auto append = [&](const JointVector& values) {
    for (int j = 0; j < kJointCount; ++j) {
      length += std::snprintf(row + length, sizeof row - static_cast<std::size_t>(length), ",%.17g", values(j));
    }
  };
  append(q);
  append(qd);
  append(tau);
  row[length++] = '\n';
  buffer_.append(row, static_cast<std::size_t>(length));
  ++rows_;
  if (++pending_rows_ >= rows_per_flush_) flush();
}

void TraceWriter::flush() {
  if (failed_) return;
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t result = ::write(descriptor_, buffer_.data() + written, buffer_.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      // Cut a partial row the short write may have left, so the file ends with a whole row.
      if (offset_ != complete_offset_ && ::ftruncate(descriptor_, complete_offset_) == 0) offset_ = complete_offset_;
      failed_ = true;
      buffer_.clear();
      pending_rows_ = 0;
      throw std::runtime_error("cannot write trace '" + path_ + "': " + reason);
    }
    const char* chunk = buffer_.data() + written;
    for (ssize_t i = 0; i < result; ++i) {
      if (chunk[i] == '\n') {
        ++newlines_on_disk_;
        complete_offset_ = offset_ + static_cast<off_t>(i) + 1;
      }
    }
    offset_ += static_cast<off_t>(result);
    written += static_cast<std::size_t>(result);
    rows_on_disk_ = newlines_on_disk_ - header_lines_;
  }
  buffer_.clear();
  pending_rows_ = 0;
}

}  // namespace scara
