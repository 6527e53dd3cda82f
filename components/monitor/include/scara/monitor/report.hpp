#pragma once
// report.json and trace.csv: the run's outputs, the same schema for every clock mode.
// Schema (docs/report-schema.md, docs/report.schema.json); later work adds fields, never renames these:
//   {"schema_version", "provenance", "scenario", "controller", "trajectory", "clock", "duration_s",
//    "periods", "joints": [{"mape", "iae", "iae_mean", "tau_rms", "tau_tv_per_s"} × 4], ...}

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scara/common/atomic_file.hpp"  // write_file_atomically, for the report and its files
#include "scara/common/types.hpp"
#include "scara/loop/decision_record.hpp"
#include "scara/loop/run_figures.hpp"
#include "scara/monitor/loss_ledger.hpp"
#include "scara/common/latency_histogram.hpp"
#include "scara/monitor/provenance.hpp"
#include "scara/monitor/timing_monitor.hpp"
#include "scara/monitor/tracking_metrics.hpp"

namespace scara {

struct RunDescription {
  std::string scenario;
  std::string controller;
  int trajectory = 1;
  std::string clock;  // "inproc", "lockstep", "realtime"
  bool disturbance = true;
  Provenance provenance;  // gathered by the main (scara/provenance/gather.hpp)
};

/// The in-process part of report.json, with "schema_version" and "provenance".
nlohmann::json make_report(const RunDescription& run, const TrackingMetrics& metrics,
                           const ControlEffort& effort, std::int64_t periods);

/// Controller id → law kind ("fadsc", "dsc", ...): in-process from the command line, over DDS from
/// the launcher's record (launch.json "processes"."controllers"). An id not in it has kind null.
using ControllerKinds = std::map<std::int32_t, std::string>;

/// report.json "arbitration": {"final_active_id", "active_controller_final", "active_kind_final",
/// "served_by_standby", "promotion_requests", "slew_limited_periods", "source",
/// "events": [{"kind", "period", "t_s", "from", "to", "from_kind", "to_kind", "torque_step",
/// "last_from_period", "first_served_period", "missed_periods", "takeover_ms", "smoothness"}],
/// "swaps": [the swap events], "failovers": [the failover events]} (takeover_ms null without a
/// wall clock). `source` says where the record came from.
nlohmann::json arbitration_json(const loop::DecisionRecord& record, double period_s, bool wall_clock,
                                const ControllerKinds& kinds = {}, const std::string& source = "");
/// One event of "arbitration"."events" (also the plant's live status file's events).
nlohmann::json event_json(const loop::ArbitrationEvent& event, double period_s, bool wall_clock,
                          const ControllerKinds& kinds = {});
/// A swap's or failover's bumpless figures: the laws' own level, the largest |Δτ| after the switch
/// and their ratio, per joint (loop::Arbiter; docs/deployment.md "Bumpless under real timing").
nlohmann::json bumpless_json(const loop::ArbitrationEvent& event);
/// report.json "rejected_commands": {"non_finite", "stale_or_duplicate", "unknown_controller", "late",
/// "out_of_range"}.
nlohmann::json rejected_commands_json(const loop::RejectionCounts& rejected);
/// report.json "command_loss": {"hold_periods", "ramp_periods", "held_periods", "ramped_periods",
/// "stopped_periods", "safe_stop", "safe_stop_period", "safe_stop_t_s", "reason"} (null when no stop).
nlohmann::json command_loss_json(const loop::DecisionRecord& record, double period_s);

/// The plant's run figures in report.json, one writer for every mode: "deadline_misses",
/// "deadline_miss_detail", "deadline_miss_causes", "rejected_commands", "arbitration",
/// "command_loss", "diverged" (+ "diverged_at_s"), "safe_stop", "plant_solver_fallbacks",
/// "torque_rate_limited_periods"; and, when a clock drove the run (figures->clock is not
/// kInProcess), "release_slips", "lockstep_watchdog_expiries", "lockstep_state_resends", "loop_latency_us",
/// "controller_compute_us" (docs/report-schema.md "Keys only a clock has"). `figures` null (the
/// plant's final Metrics never came): every one of these keys is null, never a 0 that reads as "no
/// miss, no rejection".
void add_run_figures(nlohmann::json& report, const loop::RunFigures* figures, double period_s,
                     const ControllerKinds& kinds, const std::string& source);

/// The launcher's record of a run (OUT/launch.json, written by deploy/launch once every process but
/// the monitor has stopped; docs/report-schema.md): {"processes": {"controllers": [{"id", "kind",
/// "pid", "exit", "stopped_by_launcher"}], "failed", "interrupted_by_signal"}, "launcher_swaps",
/// "plant_status_final", "plant_status": live_plant.json as the launcher read it at the end}. The
/// controllers' kinds by id (empty for null or no record).
ControllerKinds kinds_of(const nlohmann::json& launch_record);
/// Adds the launcher's record to a report: "processes", and "arbitration"."launcher_swaps" and
/// "plant_status_final". When "arbitration" is null (the plant's final Metrics never came), it
/// comes from the plant's status file the record carries ("plant_status"), and "source" says so.
/// Does nothing for a null record.
void add_launch_record(nlohmann::json& report, const nlohmann::json& launch_record);
/// "arbitration" from the plant's status file (live_plant.json): its whole record when the status
/// is final, else what the live status has (the events so far); "source" says so. Null for null.
nlohmann::json arbitration_from_status(const nlohmann::json& plant_status, const ControllerKinds& kinds);

/// The JSON value of the file at `path`; null when it is missing, unreadable or not JSON (a file
/// written atomically is whole or not there: launch.json, live_plant.json).
nlohmann::json read_json_file(const std::string& path);

// Writes `report` to `path` atomically (temporary file, then rename). Throws std::runtime_error
// naming the path when it cannot be written.
void write_report(const std::string& path, const nlohmann::json& report);

/// What the monitor lost, from its ledger: "lost_samples", "lost_samples_detail" and "overload"
/// {verdict, lost_periods, trace_rows_missing, by_stream, max_lag_periods, reader_history_depth,
/// writer_history_depth} (docs/report-schema.md "Overload"). A depth < 0: not known (null).
void add_losses(nlohmann::json& report, const LossLedger& ledger, std::int64_t reader_history_depth,
                std::int64_t writer_history_depth);

// The timing part of report.json (docs/report-schema.md): "deadline_miss_sources", "miss_timeline"
// (at most `list_cap` events per source), "monitor_latency_us", "plant_wake_jitter_us", "arrivals".
// ("controller_compute_us" is the plant's figure: add_run_figures.)
nlohmann::json timing_report(const TimingMonitor& timing, std::size_t list_cap = 1000);
/// report.json "provenance": {"scenario": {"file", "sha256"}, "overrides", "commit": {"id", "dirty"},
/// "command_line", "versions": {"fastdds", "cyclonedds", "eigen", "compiler"}, "host", "started_utc"}
/// (null for a version the binary does not link, and for "dirty" when it is not known).
nlohmann::json provenance_json(const Provenance& provenance);
// Percentiles of a histogram in microseconds: {"p50", "p90", "p99", "p999", "max", "samples"}.
nlohmann::json percentiles_us(const LatencyHistogram& histogram);

// latency_histogram.csv: "bin_us,count", one line per non-empty bin (bin_us = the bin's lower edge).
void write_histogram_csv(const std::string& path, const LatencyHistogram& histogram);
// deadline_misses.csv: "t,period,source", every stored event in period order.
void write_misses_csv(const std::string& path, const MissTimeline& timeline);

// A trace row read back.
struct TraceRow {
  double t = 0.0;
  JointVector q = JointVector::Zero(), qd = JointVector::Zero(), tau = JointVector::Zero();
};
// Reads the complete rows of a trace.csv (a trailing partial row, as a killed writer may leave,
// is ignored). Returns no rows when the file is missing or has no header.
std::vector<TraceRow> read_trace(const std::string& path);

/// report.json when the monitor wrote none (it died): the tracking figures of the complete rows of
/// its trace.csv (`trace`), the plant's figures from its status file (`plant_status`,
/// live_plant.json: "periods", "deadline_misses", arbitration_from_status), the
/// launcher's record; "complete" false and a "note" that says so. Validates against
/// docs/report.schema.json like every other report.
nlohmann::json stand_in_report(const RunDescription& run, const std::vector<TraceRow>& trace, double period_s,
                               const nlohmann::json& plant_status, const nlohmann::json& launch_record);

// trace.csv: one row per control period, flushed as it goes so a killed writer leaves every
// complete row readable. Columns: t, q1..q4, qd1..qd4, tau1..tau4. Rows are collected in a
// buffer and handed to the kernel whole, in one write(2), every `rows_per_flush` rows: a
// killed writer loses at most those rows and never leaves a partial one.
class TraceWriter {
 public:
  // Throws std::runtime_error naming the path when it cannot be created.
  // `append`: keep the complete rows of an existing trace (a killed monitor's), cut a trailing
  // partial row, and append after them; otherwise start a new file.
  explicit TraceWriter(const std::string& path, int rows_per_flush = 100, bool append = false);
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  void write(double time_s, const JointVector& position, const JointVector& desired_position,
             const JointVector& torque);
  // Throws std::runtime_error naming the path and the errno text (disk full, ...). On a failed
  // write the file is cut back to its last complete row (so no partial row stays behind), the
  // writer is failed() and every later write/flush is a no-op: the caller decides what to report.
  void flush();
  std::int64_t rows() const noexcept { return rows_; }
  // Rows this writer put on disk whole (the resumed rows of an append are not counted).
  std::int64_t rows_on_disk() const noexcept { return rows_on_disk_; }
  // Rows handed to write() but not (yet) on disk.
  std::int64_t rows_pending() const noexcept { return rows_ - rows_on_disk_; }
  bool failed() const noexcept { return failed_; }

 private:
  std::string path_;
  int descriptor_ = -1;
  int rows_per_flush_;
  int pending_rows_ = 0;
  std::int64_t rows_ = 0;
  std::int64_t rows_on_disk_ = 0;
  std::int64_t newlines_on_disk_ = 0;   // including the header's
  std::int64_t header_lines_ = 0;       // 1 when this writer wrote the header
  off_t complete_offset_ = 0;           // file offset just after the last complete line
  off_t offset_ = 0;
  bool failed_ = false;
  std::string buffer_;
};

}  // namespace scara
