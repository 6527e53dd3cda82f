#pragma once
// scara_monitor's node: subscribes to the loop's observer topics, rebuilds the in-process run's
// per-period rows (state k, reference k, the plant's decision k) in period order, feeds the
// TrackingMetrics core and the TraceWriter, and writes report.json with the in-process schema
// plus the distributed figures. The plant's final Metrics sample (authoritative for periods,
// deadline misses, rejected commands and loop latency) ends the run.
// Not on the real-time path: it reads the plant's copy of each state, written once the period
// closed, and never the commands (what was applied is the decision; the compute times are the
// plant's final figures), so no monitor wake-up competes with the loop's critical path (docs/dds.md,
// "Observers off the critical path"). Listeners store samples under a mutex; the main thread does
// the rest. Timing (TimingMonitor core): deadline misses by source with their times, latency and
// wake-up jitter histograms -> report.json, latency_histogram.csv,
// deadline_misses.csv. Live view: status.json rewritten atomically every second and one status
// line in the log. It may join late (--watch, or a restarted monitor with --resume): it starts at
// the oldest period the writers' histories still hold and says so (docs/report-schema.md).
// What the plant applied is the plant's word, not a guess: a row is complete with state k,
// reference k and the plant's LoopDecision k (whose answer it applied, or held/ramped/stopped, and
// the torque), and the trace's torque is that decision's. The main loop writes live_monitor.json
// (rows, current tracking error, active controller) every 250 ms for deploy/launch's status line.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/take_listener.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/monitor/loss_ledger.hpp"
#include "scara/monitor/report.hpp"
#include "scara/monitor/timing_monitor.hpp"
#include "scara/monitor/tracking_metrics.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::monitor_node {

struct Options {
  RunDescription run;
  std::string out_dir;
  int domain = 0;
  double final_timeout_s = 5.0;  // after the final Metrics, how long to wait for stragglers
  bool watch = false;            // attach to a running deployment: no MonitorStatus (no flow control)
  bool resume = false;           // keep the rows of an existing trace.csv (a killed monitor's) and append
  double status_every_s = 1.0;   // status.json and the status line
  std::string fallback_dir;      // where report.json goes when --out cannot take it (disk full); "" none
  // deploy/launch's record of the run (launch.json: the processes' fates, its swaps, the kinds):
  // the report waits for it after the plant's final Metrics, up to launch_record_timeout_s or a
  // stop request, so that report.json is written once, whole. "": none (a monitor run by hand).
  std::string launch_record;
  double launch_record_timeout_s = 30.0;
};

class MonitorNode : public dds::NodeBase<Options> {
 public:
  MonitorNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~MonitorNode();

  // Runs until the plant's final Metrics (or a stop request); writes trace.csv and report.json.
  // Returns the report. A trace that could not be written (disk full, ...) does not stop the
  // monitor: it logs the file, the error and the first period missing from the trace once, goes on
  // recording the metrics (so the lockstep plant is never stalled by it), and says so in the
  // report ("trace" section, "complete": false). report.json that cannot be written into --out goes
  // to Options::fallback_dir when given. output_failed() tells main to exit non-zero.
  nlohmann::json run();
  bool output_failed() const noexcept { return output_failed_; }

 private:
  template <typename, typename>
  friend class dds::TakeListener;  // calls on_sample
  struct Recording {
    std::uint64_t periods = 0;
    bool complete = false;  // the run's end was seen (every period recorded or counted lost)
  };
  Recording record();
  nlohmann::json report_locked(const Recording& recording, const ControllerKinds& kinds);
  void add_plant_figures(nlohmann::json& report, const ControllerKinds& kinds) const;  // report_locked's parts
  nlohmann::json wait_for_launch_record() const;  // null: none asked for, or none came
  void add_coverage_locked(std::uint64_t periods, nlohmann::json& report) const;
  void write_outputs_locked(const nlohmann::json& report);

  struct Row {
    bool has_state = false, has_reference = false, has_decision = false;
    // LoopDecision k: the torque the plant applied, whose answer it was (-1: none), the active
    // after k, and the applied answer's adaptive weight norm.
    JointVector applied = JointVector::Zero();
    std::int32_t applied_id = -1, active_id = -1;
    double adaptive_weight_norm = 0.0;
    JointVector position = JointVector::Zero();
    JointVector desired = JointVector::Zero();
  };
  std::int32_t active_for_locked(std::uint64_t k) const;  // before any decision: the arbitration samples
  void write_live_locked();

  void on_sample(const msg::JointState& sample);
  void on_sample(const msg::JointReference& sample);
  void on_sample(const msg::ControllerStatus& sample);
  void on_sample(const msg::Metrics& sample);
  void on_sample(const msg::ArbitrationStatus& sample);
  void on_sample(const msg::LoopDecision& sample);
  Row& row_locked(std::uint64_t k);
  // Emits rows in order while they are complete (or `force`, up to `limit`).
  void drain_locked(bool force, std::uint64_t limit);
  void publish_progress_locked(bool always);
  void start_locked();                       // decides the first period once both streams arrive
  nlohmann::json status_locked(const char* state) const;
  void write_status_locked(const char* state, bool log);

  double period_s_;

  std::mutex mutex_;
  // Rows not yet written to the trace, in a ring indexed by period: memory stays flat however long
  // the run. The window (16 s at 1 kHz) is far beyond the writers' history, so a period that falls
  // out of it could never have been completed anyway.
  static constexpr std::uint64_t kRowWindow = 16384;
  std::vector<Row> rows_;
  std::vector<std::uint64_t> row_period_;  // per slot: the period it holds + 1 (0: empty)
  std::uint64_t rows_seen_ = 0;            // highest period any sample named + 1
  Row discarded_row_;                      // where samples for already-written periods go
  std::uint64_t next_row_ = 0;
  // Newest state / reference / decision received: the readers are RELIABLE with in-order delivery
  // from one writer each, so once a later sample arrived an earlier missing one will never come (lost).
  std::int64_t newest_state_seq_ = -1, newest_reference_seq_ = -1, newest_decision_seq_ = -1;
  JointVector held_torque_ = JointVector::Zero();
  double last_weight_norm_ = 0.0;
  TrackingMetrics metrics_;
  ControlEffort effort_;  ///< of the trace rows' torques, as the in-process loop computes it
  LossLedger ledger_;  // what was lost after joining, and the lag: report.json "overload"
  std::int64_t listening_since_ns_ = 0;     // the first state's arrival: older states are history, not lag
  std::int64_t reader_history_depth_ = -1;  // the state reader's KEEP_LAST depth (its QoS)
  std::int64_t writer_history_depth_ = -1;  // the state writer profile's (the deployment's XML)
  std::int32_t recorded_active_ = -1;  // the plant's active after the newest recorded row
  std::optional<loop::RunFigures> final_;
  std::optional<msg::ControllerStatus> status_;
  std::unique_ptr<TraceWriter> trace_;
  TimingMonitor timing_;
  bool started_ = false;
  std::int64_t first_state_seq_ = -1, first_reference_seq_ = -1, resume_next_ = 0, recording_from_ = -1;
  std::uint64_t resumed_rows_ = 0, rows_written_ = 0;
  std::int32_t active_controller_id_ = -1;   // the newest decision's active (before any row)
  JointVector current_error_ = JointVector::Zero();
  std::int64_t last_status_ns_ = 0;
  std::int64_t last_state_arrival_ns_ = 0;
  std::vector<std::pair<std::uint64_t, std::int32_t>> arbitration_;  // (since_period, active id), in order
  double last_error_ = 0.0;  // max_j |q_j - q_dj| of the newest recorded row
  std::int64_t last_live_ns_ = 0;
  bool live_write_failed_ = false;  // live_monitor.json could not be written (warned once)
  // Trace write failure (disk full, read-only, ...): the first error, and which periods never
  // reached the file. pending_periods_ holds the periods of the rows handed to the writer but not
  // yet on disk (at most one flush block, preallocated).
  std::vector<std::uint64_t> pending_periods_;
  std::string trace_error_;
  std::int64_t trace_first_missing_period_ = -1;
  std::uint64_t trace_rows_not_written_ = 0;
  bool output_failed_ = false;
  bool status_warned_ = false;
  void write_trace_row_locked(std::uint64_t period, const Row& row);
  void record_trace_failure_locked(const std::exception& error);  // once: the trace's first write error

  std::unique_ptr<dds::TakeListener<msg::JointState, MonitorNode>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::JointReference, MonitorNode>> reference_listener_;
  std::unique_ptr<dds::TakeListener<msg::ControllerStatus, MonitorNode>> status_listener_;
  std::unique_ptr<dds::TakeListener<msg::Metrics, MonitorNode>> metrics_listener_;
  std::unique_ptr<dds::TakeListener<msg::ArbitrationStatus, MonitorNode>> arbitration_listener_;
  std::unique_ptr<dds::TakeListener<msg::LoopDecision, MonitorNode>> decision_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* progress_writer_ = nullptr;
  msg::MonitorStatus progress_msg_;
  std::uint64_t progress_published_ = 0;
  std::array<eprosima::fastdds::dds::DataReader*, 3> loop_readers_{};  // state, reference, decision
  bool loop_readers_matched() const;
};

}  // namespace scara::monitor_node
