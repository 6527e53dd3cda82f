#pragma once
// scara_plant's node: owns the simulated arm (ScaraPlant core) and the loop's clock.
//
// Each period k it publishes JointState k (seq = k, stamped with CLOCK_MONOTONIC), then waits
// for the TorqueCommand answering k:
//   lockstep: as long as it takes (a watchdog turns a silent controller into an error);
//   realtime: until t0 + k T + deadline_fraction T on an absolute CLOCK_MONOTONIC schedule; a
//             command that has not arrived by then is a deadline miss and the last command is held.
// Commands are checked in the reader's listener before they can be applied: unknown controller
// id, non-finite torque, a state_seq other than the open period (old or duplicate) and arrivals
// after the deadline are rejected and counted. Accepted torques are saturated by the core. A
// diverged state stops the loop safely (no further torque applied) and is reported.
// Lockstep also waits for the monitor: the plant never runs more than loop.lockstep_monitor_window
// periods ahead of the rows the monitor has recorded (MonitorStatus), so the monitor, which must
// record every period, can never fall behind the writers' history and lose samples.
// The loop allocates nothing, logs nothing and takes no lock: the listener hands the command
// over through one atomic slot word and a futex.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scara/dds/config.hpp"
#include "scara/dds/participant.hpp"
#include "scara/plant/plant.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::plant_node {

enum class ClockMode { kLockstep, kRealtime };

struct Options {
  ClockMode clock = ClockMode::kLockstep;
  double duration_s = 0.0;            // simulated seconds
  int domain = 0;
  double deadline_fraction = 0.9;     // realtime: the command for k must arrive by t_k + f T
  double lockstep_timeout_s = 5.0;    // lockstep watchdog per period
  double discovery_timeout_s = 20.0;
  int expect_state_readers = 3;       // controller, trajgen, monitor
  int expect_metrics_readers = 1;     // monitor
  int expect_command_writers = 1;     // controller (tests add a rogue)
  std::vector<std::int32_t> accepted_controller_ids;
};

struct RejectCounts {
  std::uint64_t non_finite = 0;
  std::uint64_t stale = 0;
  std::uint64_t unknown_controller = 0;
  std::uint64_t late = 0;
};

struct LatencySummary {
  std::uint64_t samples = 0;
  std::int64_t p50_ns = 0, p90_ns = 0, p99_ns = 0, p999_ns = 0, max_ns = 0;
};

struct RunFigures {
  bool final_report = true;
  ClockMode clock = ClockMode::kLockstep;
  std::uint64_t periods = 0;
  double sim_time_s = 0.0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t max_consecutive_misses = 0;
  std::int64_t last_miss_period = -1;
  std::int64_t longest_gap_end = -1;          // period of the last miss of the longest run
  std::uint64_t answered_after_longest_gap = 0;
  RejectCounts rejected;
  bool diverged = false;
  double diverged_at_s = 0.0;
  bool safe_stop = false;
  std::uint64_t plant_solver_fallbacks = 0;
  bool interrupted = false;      // stopped by a signal before the last period
  bool controller_silent = false;  // lockstep watchdog fired
  LatencySummary latency;
};

// Nearest-rank percentiles of `samples` (sorted in place). Exposed for tests.
LatencySummary summarize_latency(std::vector<std::int64_t>& samples);

class PlantNode {
 public:
  PlantNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

  // Waits for the other nodes; false if they did not all appear within the timeout.
  bool wait_for_peers();
  // Runs the loop and publishes the final Metrics sample. Returns the figures.
  RunFigures run();

 private:
  class CommandListener;
  class MonitorListener;
  static constexpr std::uint64_t kOpen = 0, kAnswered = 1, kClosed = 2;
  static std::uint64_t slot_word(std::uint64_t period, std::uint64_t status) noexcept { return (period << 2) | status; }

  void on_command(const msg::TorqueCommand& command) noexcept;  // listener thread
  bool accepted_id(std::int32_t id) const noexcept;

  Scenario scenario_;
  dds::DdsConfig config_;
  Options options_;
  ScaraPlant plant_;
  std::int64_t periods_ = 0;

  // Listener → loop hand-off.
  std::atomic<std::uint64_t> slot_{slot_word(0, kClosed)};
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<std::uint64_t> monitor_rows_{0};  // lockstep flow control (MonitorStatus)
  std::atomic<std::uint32_t> monitor_wake_{0};
  JointVector pending_torque_ = JointVector::Zero();
  std::vector<std::int64_t> state_send_ns_;   // per period, preallocated
  std::vector<std::int64_t> latency_ns_;      // per period, -1 = no accepted command
  std::atomic<std::uint64_t> rejected_non_finite_{0}, rejected_stale_{0}, rejected_unknown_{0}, rejected_late_{0};

  msg::JointState state_msg_;
  msg::Metrics metrics_msg_;

  std::unique_ptr<CommandListener> listener_;   // outlives the participant's entities
  std::unique_ptr<MonitorListener> monitor_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* metrics_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* monitor_reader_ = nullptr;
};

}  // namespace scara::plant_node
