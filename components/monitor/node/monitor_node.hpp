#pragma once
// scara_monitor's node: subscribes to every topic of the loop, rebuilds the in-process run's
// per-period rows (state k, reference k, command answering k) in period order, feeds the
// TrackingMetrics core and the TraceWriter, and writes report.json with the in-process schema
// plus the distributed figures. The plant's final Metrics sample (authoritative for periods,
// deadline misses, rejected commands and loop latency) ends the run.
// Not on the real-time path: listeners store samples under a mutex; the main thread does the rest.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scara/dds/config.hpp"
#include "scara/dds/participant.hpp"
#include "scara/monitor/report.hpp"
#include "scara/monitor/tracking_metrics.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::monitor_node {

struct PlantFigures {
  int clock_mode = 0;
  std::uint64_t periods = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t max_consecutive_misses = 0;
  std::int64_t last_miss_period = -1;
  std::uint64_t answered_after_longest_gap = 0;
  std::uint64_t rejected_non_finite = 0, rejected_stale = 0, rejected_unknown_controller = 0, rejected_late = 0;
  bool diverged = false;
  double diverged_at_s = 0.0;
  bool safe_stop = false;
  std::uint64_t plant_solver_fallbacks = 0;
  std::uint64_t latency_samples = 0;
  std::array<std::int64_t, 5> latency_ns{};  // p50, p90, p99, p99.9, max
};

struct Options {
  RunDescription run;
  std::string out_dir;
  int domain = 0;
  double final_timeout_s = 5.0;  // after the final Metrics, how long to wait for stragglers
};

class MonitorNode {
 public:
  MonitorNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~MonitorNode();
  MonitorNode(const MonitorNode&) = delete;
  MonitorNode& operator=(const MonitorNode&) = delete;

  // Runs until the plant's final Metrics (or a stop request); writes trace.csv and report.json.
  // Returns the report.
  nlohmann::json run();

 private:
  template <typename Sample>
  class Listener;

  struct Row {
    bool has_state = false, has_reference = false, has_command = false;
    JointVector position = JointVector::Zero();
    JointVector desired = JointVector::Zero();
    JointVector torque = JointVector::Zero();
    double adaptive_weight_norm = 0.0;
  };

  void on_sample(const msg::JointState& sample);
  void on_sample(const msg::JointReference& sample);
  void on_sample(const msg::TorqueCommand& sample);
  void on_sample(const msg::ControllerStatus& sample);
  void on_sample(const msg::Metrics& sample);
  Row& row_locked(std::uint64_t k);
  // Emits rows in order while they are complete (or `force`, up to `limit`).
  void drain_locked(bool force, std::uint64_t limit);
  void publish_progress_locked(bool always);

  Scenario scenario_;
  dds::DdsConfig config_;
  Options options_;
  double period_s_;

  std::mutex mutex_;
  std::vector<Row> rows_;
  std::uint64_t next_row_ = 0;
  std::int64_t newest_command_state_ = -1;
  JointVector held_torque_ = JointVector::Zero();
  double last_weight_norm_ = 0.0;
  TrackingMetrics metrics_;
  std::uint64_t missing_state_ = 0, missing_reference_ = 0, commands_seen_ = 0, duplicates_ = 0;
  std::int64_t first_missing_state_ = -1;
  std::optional<PlantFigures> final_;
  std::optional<msg::ControllerStatus> status_;
  std::unique_ptr<TraceWriter> trace_;

  std::unique_ptr<Listener<msg::JointState>> state_listener_;
  std::unique_ptr<Listener<msg::JointReference>> reference_listener_;
  std::unique_ptr<Listener<msg::TorqueCommand>> command_listener_;
  std::unique_ptr<Listener<msg::ControllerStatus>> status_listener_;
  std::unique_ptr<Listener<msg::Metrics>> metrics_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* progress_writer_ = nullptr;
  msg::MonitorStatus progress_msg_;
  std::uint64_t progress_published_ = 0;
};

}  // namespace scara::monitor_node
