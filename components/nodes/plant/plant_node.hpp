#pragma once
// scara_plant's node: owns the simulated arm (ScaraPlant core) and the loop's clock. It is wiring
// around the loop's decision cores (scara/loop, docs/loop-decisions.md); each period k reads
//
//   schedule → open (arbiter) → publish state k → wait for answers → close (arbiter)
//            → command loss → publish the decision → step
//
//   schedule   realtime: loop::RealtimeSchedule (absolute releases, wake early and spin,
//              re-anchor on a slip); lockstep: loop::lockstep_may_open (the monitor's window, in samples);
//   answers    the command listener screens each TorqueCommand with loop::screen (unknown id,
//              non-finite, out of range: counted, dropped) and hands the rest to the loop through
//              a single-producer ring and a futex; the loop offers them to the loop::Arbiter,
//              which classifies stale and late answers and decides whose answer applies;
//   waiting    realtime: until the active has answered or the deadline t0 + kT + fT passed;
//              lockstep: until every controller expected to answer k has answered (launched or
//              registered ones, minus those the --fault schedule silences and those the watchdog
//              found dead), so a lockstep run makes exactly the in-process run's decisions;
//              meanwhile it re-sends state k (loop::LockstepResend: the state readers are
//              best-effort in lockstep), and the monitor window counts the re-sends;
//   loss       loop::CommandLossPolicy: hold, ramp to zero, latch a stop (brakes close);
//   decision   LoopDecision k (whose answer, applied/held/ramped/stopped, the torque) for the
//              monitor, then the observers' copy of state k (trajgen, monitor, dashboard feed read
//              it, not the state: none of them wakes while a controller computes k); the final
//              Metrics carries the arbitration events and command-loss figures.
// The loop allocates nothing, logs nothing and takes no lock. A diverged state stops the loop
// safely (no further torque applied) and is reported.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "scara/loop/command_writers.hpp"
#include "scara/loop/compute_times.hpp"

#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/take_listener.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/loop/command_loss.hpp"
#include "scara/loop/decision_record.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/loop/lockstep_resend.hpp"
#include "scara/loop/lockstep_wait.hpp"
#include "scara/loop/miss_cause.hpp"
#include "scara/loop/period_core.hpp"
#include "scara/loop/release_schedule.hpp"
#include "scara/loop/run_figures.hpp"
#include "scara/loop/swap_schedule.hpp"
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
  std::vector<std::int32_t> launched_controller_ids;  // lockstep: the ids to wait for from period 0 (empty: the active)
  loop::FaultSchedule faults;           // lockstep: answers the schedule silences are not waited for
  std::vector<std::string> scheduled_swap_specs;  // --scheduled-swap ID:T:SETTLE (loop/swap_schedule.hpp)
  std::vector<loop::ScheduledSwap> scheduled_swaps;  // resolved from the specs with the scenario's period
  double wake_early_s = 0.0;            // realtime: sleep until this long before each release, then spin
  int slip_after_periods = 2;           // realtime: re-anchor the schedule when woken this many periods late (0: never)
};

using loop::ArbitrationEvent;
using loop::EventKind;

using loop::LatencySummary;
using loop::RunFigures;

// What the status thread of scara_plant reads while the loop runs (atomics, no lock).
struct LiveFigures {
  std::int64_t periods = 0;
  double sim_time_s = 0.0;
  std::uint64_t deadline_misses = 0;
  std::int32_t active_id = -1;
  std::uint64_t served_by_standby = 0;
  std::uint64_t promotion_requests = 0;
  std::uint64_t slew_limited_periods = 0;
  std::vector<ArbitrationEvent> events;
  std::vector<std::int32_t> controllers;  // ids that have answered, in registration order
  struct ControllerState {
    std::int32_t id = -1;
    std::uint64_t answers = 0;  // accepted answers so far
    bool eligible = false;      // may serve as a standby (settled)
    bool demoted = false;       // demoted by a failover
  };
  std::vector<ControllerState> controller_states;  // every id that has answered
};

// Nearest-rank percentiles of `samples` (sorted in place). Exposed for tests.
LatencySummary summarize_latency(std::vector<std::int64_t>& samples);

class PlantNode : public dds::NodeBase<Options> {
 public:
  PlantNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~PlantNode();

  // Waits for the other nodes; false if they did not all appear within the timeout.
  bool wait_for_peers();
  // Runs the loop and publishes the final Metrics sample. Returns the figures.
  RunFigures run();
  // Safe from any thread while run() runs (allocates; never called by the loop).
  LiveFigures live() const;

  /// Readers matched now: of the state (the controllers) and of its observer copy (the rest).
  int state_readers() const { return dds::matched_readers(state_writer_); }
  int observed_state_readers() const { return dds::matched_readers(observed_state_writer_); }

 private:
  template <typename, typename>
  friend class dds::TakeListener;  // calls on_sample
  static constexpr std::size_t kRing = 1024;  // answers in flight between the listener and the loop

  void on_sample(const msg::TorqueCommand& command,
                 const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept;  // listener threads, below
  void on_writer_left(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept;
  void note_writer(std::int32_t id, const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept;
  void on_sample(const msg::MonitorStatus& status) noexcept;
  void on_sample(const msg::PromotionRequest& request) noexcept;
  // Loop thread only, below.
  void drain_answers() noexcept;                                   // ring → arbiter
  void note_non_finite_answers() noexcept;                         // non_finite_period_ → lockstep wait
  void note_departures() noexcept;                                 // left_mask_ → lockstep wait
  bool wait_for_monitor(std::uint64_t period) noexcept;            // lockstep flow control
  bool await_release(std::int64_t k, loop::RealtimeSchedule& schedule, std::int64_t wake_early_ns,
                     std::int64_t& wake_late_ns) noexcept;         // until period k may open
  void wait_for_answers(std::int64_t deadline_ns, RunFigures& figures) noexcept;
  void publish_state(std::int64_t period, std::int64_t send_ns, std::int64_t wake_late_ns) noexcept;
  void publish_decision(const loop::PeriodOutcome& outcome) noexcept;
  void publish_observed_state() noexcept;  // state k again, once k closed
  void publish_live() noexcept;
  void publish_arbitration(std::int32_t active, std::int32_t previous, std::uint64_t since, int reason) noexcept;
  void copy_new_events() noexcept;
  void finish(RunFigures& figures);

  ScaraPlant plant_;        // stepped only by core_
  loop::PeriodCore core_;   // the period, as in-process (loop/period_core.hpp); this node moves its data
  loop::LockstepWait lockstep_wait_;
  loop::LockstepResend lockstep_resend_;  // lockstep: state k again while an expected answer is missing
  std::int64_t periods_ = 0;
  bool realtime_ = false;

  // Listener → loop hand-off: a single-producer, single-consumer ring of screened answers.
  std::array<loop::Answer, kRing> ring_{};
  std::atomic<std::uint64_t> ring_head_{0};  // written by the listener
  std::atomic<std::uint64_t> ring_tail_{0};  // written by the loop
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<std::uint64_t> monitor_rows_{0};  // lockstep flow control (MonitorStatus)
  std::atomic<bool> monitor_ready_{false};       // a MonitorStatus arrived: the monitor's readers matched
  std::atomic<std::uint32_t> monitor_wake_{0};
  std::atomic<std::int32_t> requested_active_{-1};
  std::atomic<std::uint64_t> promotion_requests_{0};
  std::atomic<std::uint64_t> rejected_non_finite_{0}, rejected_unknown_{0}, rejected_out_of_range_{0},
      ring_overflows_{0};
  // Per accepted id (arbiter slot order): the newest period of a non-finite answer carrying it that
  // the listener rejected (-1: none); lockstep's nan periods wait for it (loop::LockstepWait).
  std::array<std::atomic<std::int64_t>, loop::kMaxControllers> non_finite_period_{};
  // Lockstep: which command writer answered for which accepted id, so that a writer that unmatches
  // (its process exited) is not waited for (loop::LockstepWait::left). The data and the matching
  // callbacks come on different Fast DDS threads: a mutex between those two, never the loop's.
  std::mutex writers_mutex_;
  loop::CommandWriters command_writers_;  // under writers_mutex_
  // Data thread only: the writer last seen per accepted id (arbiter slot order), so that a known
  // writer costs a compare and no lock.
  std::array<eprosima::fastrtps::rtps::InstanceHandle_t, loop::kMaxControllers> seen_writer_{};
  std::atomic<std::uint32_t> left_mask_{0};  // per accepted id (arbiter slot order): its writer left
  // Events for the status thread: copied from the arbiter by the loop, published by the count.
  std::array<ArbitrationEvent, loop::kMaxEvents> events_{};
  std::atomic<int> event_count_{0};
  std::atomic<std::uint32_t> registered_mask_{0};
  // Live figures for the status thread.
  std::atomic<std::int64_t> live_periods_{0};
  std::atomic<std::uint64_t> live_misses_{0}, live_served_by_standby_{0}, live_promotion_requests_{0},
      live_slew_limited_{0};
  // Per accepted id (arbiter slot order), for deploy/swap --list: answers, and eligible | demoted << 1.
  std::array<std::atomic<std::uint64_t>, loop::kMaxControllers> live_answers_{};
  std::array<std::atomic<std::uint32_t>, loop::kMaxControllers> live_flags_{};
  std::atomic<std::int32_t> live_active_{-1};
  std::vector<std::int64_t> latency_ns_;      // per period, -1 = no accepted command
  loop::ComputeTimes compute_times_;          // the accepted commands' update() times, per controller

  msg::JointState state_msg_;
  msg::JointState observed_msg_;  // the newest observer copy (its seq: the newest closed period)
  msg::LoopDecision decision_msg_;
  msg::Metrics metrics_msg_;
  msg::ArbitrationStatus arbitration_msg_;

  std::unique_ptr<dds::TakeListener<msg::TorqueCommand, PlantNode>> listener_;  // outlive the participant's entities
  std::unique_ptr<dds::TakeListener<msg::MonitorStatus, PlantNode>> monitor_listener_;
  std::unique_ptr<dds::TakeListener<msg::PromotionRequest, PlantNode>> promotion_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;           // the controllers
  eprosima::fastdds::dds::DataWriter* observed_state_writer_ = nullptr;  // trajgen, monitor, feed
  eprosima::fastdds::dds::DataWriter* decision_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* metrics_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* monitor_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* promotion_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* arbitration_writer_ = nullptr;
};

}  // namespace scara::plant_node
