#pragma once
// scara_plant's node: owns the simulated arm (ScaraPlant core) and the loop's clock.
//
// Each period k it publishes JointState k (seq = k, stamped with CLOCK_MONOTONIC), then waits
// for the TorqueCommand answering k:
//   lockstep: as long as it takes (a watchdog turns a silent controller into an error);
//   realtime: until t0 + k T + deadline_fraction T on an absolute CLOCK_MONOTONIC schedule; a
//             command that has not arrived by then is a deadline miss and the last command is held.
//             A plant that itself wakes more than slip_after_periods periods after its release
//             (it was stopped, or not scheduled) does not run the overdue periods back to back:
//             the controllers could not answer such a burst in time and the held torques would
//             make the arm diverge. It re-anchors its schedule instead (t0 moves on by whole
//             periods; simulated time is unaffected, period k is still t = kT) and counts the slip.
// Commands are checked in the reader's listener before they can be applied: unknown controller
// id, non-finite torque, a state_seq other than the open period (old or duplicate) and arrivals
// after the deadline are rejected and counted. Accepted torques are saturated by the core. A
// diverged state stops the loop safely (no further torque applied) and is reported.
// Lockstep also waits for the monitor: the plant never runs more than loop.lockstep_monitor_window
// periods ahead of the rows the monitor has recorded (MonitorStatus), so the monitor, which must
// record every period, can never fall behind the writers' history and lose samples.
// The loop allocates nothing, logs nothing and takes no lock: the listener hands the command
// over through one atomic slot word and a futex.
//
// Arbitration (hot swap and failover, docs/deployment.md): every accepted controller id answers
// every state; the listener keeps the newest answer of each (up to kMaxControllers) in its own
// candidate slot. The plant has one *active* id. For period k it applies the active's answer to k
// if that arrives in time (realtime: before the deadline; lockstep: within failover_timeout_s),
// otherwise the answer to k of the best standby (the earliest registered one that answered k), so
// a dead or stalled active costs no period as long as a standby is alive. After
// failover_after_periods consecutive periods without the active's answer the standby that served
// becomes the active (failover); a resumed controller stays a standby. A PromotionRequest moves
// the active id (hot swap) at the start of the next period, provided the requested controller
// answered the previous period. Every change is published as an ArbitrationStatus sample and
// recorded as an ArbitrationEvent (preallocated, no allocation on the loop).

#include <array>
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
  std::int32_t initial_active_id = -1;  // -1: the first accepted id
  int failover_after_periods = 0;       // 0: loop.failover_after_periods of the config
  double failover_timeout_s = 0.01;     // lockstep: how long the active may be silent before a standby serves
  double standby_grace_s = 0.005;       // lockstep: after the active answered, how long to wait for live standbys
  int standby_eligible_after = 0;       // a standby serves only after this many answers (0: the config's)
  double wake_early_s = 0.0;            // realtime: sleep until this long before each release, then spin
  int slip_after_periods = 2;           // realtime: re-anchor the schedule when woken this many periods late (0: never)
};

enum class EventKind { kSwap = 1, kFailover = 2 };

// One change of the active controller.
struct ArbitrationEvent {
  EventKind kind = EventKind::kSwap;
  std::int64_t period = 0;              // the first period with `to` as the active
  std::int32_t from = -1, to = -1;
  double torque_step = 0.0;             // max_j |tau_applied(period) - tau_applied(period - 1)|
  std::int64_t last_from_period = -1;   // the last period applied from `from`
  std::int64_t first_served_period = -1;  // failover: the first period a standby served
  std::uint64_t missed_periods = 0;     // swap: misses in [period, period + 10); failover: misses since last_from_period
  std::int64_t takeover_ns = -1;        // failover: state send of last_from_period + 1 -> standby's answer received
};

struct RejectCounts {
  std::uint64_t non_finite = 0;
  std::uint64_t stale = 0;
  std::uint64_t unknown_controller = 0;
  std::uint64_t out_of_range = 0;  // finite, but some |torque| > loop.command_torque_bound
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
  std::uint64_t release_slips = 0;     // realtime re-anchorings of the schedule
  std::uint64_t slipped_periods = 0;   // wall-clock periods they skipped
  bool interrupted = false;      // stopped by a signal before the last period
  bool controller_silent = false;  // lockstep watchdog fired
  LatencySummary latency;
  std::uint64_t served_by_standby = 0;  // periods applied from a standby's answer
  std::uint64_t promotion_requests = 0;
  std::int32_t final_active_id = -1;
  std::vector<ArbitrationEvent> events;
};

// What the status thread of scara_plant reads while the loop runs (atomics, no lock).
struct LiveFigures {
  std::int64_t periods = 0;
  double sim_time_s = 0.0;
  std::uint64_t deadline_misses = 0;
  std::int32_t active_id = -1;
  std::uint64_t served_by_standby = 0;
  std::vector<ArbitrationEvent> events;
  std::vector<std::int32_t> controllers;  // ids that have answered, in registration order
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
  // Safe from any thread while run() runs (allocates; never called by the loop).
  LiveFigures live() const;
  static constexpr int kMaxControllers = 8;
  static constexpr int kMaxEvents = 64;

 private:
  class CommandListener;
  class MonitorListener;
  class PromotionListener;
  struct Candidate {
    std::atomic<std::int32_t> id{-1};
    std::atomic<std::uint64_t> word{0};  // ((period + 1) << 1) | ready; written by the listener only
    JointVector torque = JointVector::Zero();
    std::int64_t received_ns = 0;
    std::atomic<std::uint64_t> answers{0};  // answers to open periods so far (listener only writes)
  };
  static constexpr std::uint64_t kOpen = 0, kAnswered = 1, kClosed = 2;
  static std::uint64_t slot_word(std::uint64_t period, std::uint64_t status) noexcept { return (period << 2) | status; }

  void on_command(const msg::TorqueCommand& command) noexcept;  // listener thread
  bool accepted_id(std::int32_t id) const noexcept;
  int candidate_index(std::int32_t id) const noexcept;  // -1: not registered
  bool answered(int index, std::uint64_t period) const noexcept;
  bool eligible(int index) const noexcept;
  // Loop only: a controller demoted by a failover must earn eligibility again (its answers so far
  // + standby_eligible_after), so a stalled controller that resumes does not take control back.
  std::array<std::uint64_t, kMaxControllers> eligible_at_{};
  // Loop only: demoted by a failover. Such a standby still serves a period rather than letting it
  // miss (after every other standby), but it is promoted by a failover only after
  // kDemotedFailoverFactor times failover_after_periods of silence (a dead active, not a hiccup),
  // or by a PromotionRequest.
  std::array<bool, kMaxControllers> demoted_{};
  static constexpr std::uint64_t kDemotedFailoverFactor = 20;
  void publish_arbitration(std::int32_t active, std::int32_t previous, std::uint64_t since, int reason) noexcept;
  void record_event(const ArbitrationEvent& event) noexcept;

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
  std::array<Candidate, kMaxControllers> candidates_;
  std::atomic<int> candidate_count_{0};
  std::atomic<std::int32_t> requested_active_{-1};
  std::atomic<std::uint64_t> promotion_requests_{0};
  std::array<ArbitrationEvent, kMaxEvents> events_{};
  std::atomic<int> event_count_{0};
  // Live figures for the status thread.
  std::atomic<std::int64_t> live_periods_{0};
  std::atomic<std::uint64_t> live_misses_{0}, live_served_by_standby_{0};
  std::atomic<std::int32_t> live_active_{-1};
  std::vector<std::int64_t> state_send_ns_;   // per period, preallocated
  std::vector<std::int64_t> latency_ns_;      // per period, -1 = no accepted command
  std::atomic<std::uint64_t> rejected_non_finite_{0}, rejected_stale_{0}, rejected_unknown_{0}, rejected_late_{0},
      rejected_out_of_range_{0};

  msg::JointState state_msg_;
  msg::Metrics metrics_msg_;
  msg::ArbitrationStatus arbitration_msg_;

  std::unique_ptr<CommandListener> listener_;   // outlives the participant's entities
  std::unique_ptr<MonitorListener> monitor_listener_;
  std::unique_ptr<PromotionListener> promotion_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* metrics_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* monitor_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* promotion_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* arbitration_writer_ = nullptr;
};

}  // namespace scara::plant_node
