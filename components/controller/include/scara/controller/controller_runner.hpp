#pragma once
/// The controller side of the loop, written once for every transport (the Fast DDS node in
/// components/nodes/controller, the Cyclone DDS node in components/nodes/cyclone_controller): what a
/// controller process does with each state and reference it receives. The transports only convert
/// samples to the types below, write what an Output names, and publish statuses and promotion
/// requests.
///
///   reference k arrives:  kept for state k (StateReferencePairing); dropped if the fault schedule
///                         drops reference k
///   state k arrives:      ignored if the schedule loses it on the link (lose-state, every copy);
///                         lockstep (every_state_arrives): if states were missed since the newest
///                         one, Output.lost names them and the runner answers nothing more, since a
///                         lockstep run can no longer equal the in-process run (the transport stops
///                         the process, naming the topic and the periods); a duplicate of the newest
///                         (the plant's re-send) is ignored and counted apart;
///                         an answer held back by a late fault is released first (a newer state
///                         shows its period closed); dropped if the schedule drops state k; paired
///                         with reference k (or parked until it arrives)
///   answering k:          none before the join period J (a scripted swap's controller), none while
///                         the schedule silences this id; tracking mode: if τ_{k−1} (carried by
///                         state k) was not this law's answer to k − 1, law.track(τ_{k−1})
///                         (TrackingMemory); τ_k = law.update(t_k = k T, state_k, ref_k), timed;
///                         non-finite under a nan fault; held back under a late fault
///   status:               due every `status_every` answers
///
/// Pure: Eigen and std only; the clock that times update() is an input; no allocation, no lock
/// (the transport serialises the calls). `ctest -R ControllerRunner` checks each step.

#include <cstdint>
#include <string>

#include "scara/common/types.hpp"
#include "scara/controller/state_reference_pairing.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/controller/tracking_memory.hpp"
#include "scara/loop/fault_schedule.hpp"

namespace scara {

/// What a controller needs of state k.
struct StateSample {
  std::int64_t period = -1;                        ///< k (JointState.seq)
  JointState state;                                ///< q, q̇ and the plant's time
  JointVector applied_torque = JointVector::Zero(); ///< τ_{k−1}, the torque the plant applied over k − 1
  std::int64_t send_time_ns = 0;                   ///< the plant's stamp, echoed in the answer
};

/// An answer for the transport to write.
struct ControllerAnswer {
  std::int64_t period = -1;       ///< the state it answers (TorqueCommand.state_seq)
  double sim_time_s = 0.0;        ///< that state's time
  std::int64_t state_send_time_ns = 0;
  JointVector torque = JointVector::Zero();
  double adaptive_weight_norm = 0.0;
  std::int64_t computed_at_ns = 0;   ///< when update() returned (the runner's clock)
  std::int64_t compute_time_ns = 0;  ///< how long tracking and update() took
};

struct ControllerRunnerOptions {
  std::int32_t controller_id = 1;
  loop::FaultSchedule faults;   ///< the faults that concern this id and the samples it receives
  std::int64_t join_period = 0; ///< J: no state before it is answered (loop/swap_schedule.hpp)
  int status_every = 500;       ///< answers between ControllerStatus samples (0: never)
  /// Lockstep: every state reaches this controller (the plant re-sends until answered), so a gap in
  /// the periods received is a lost sample, and the run stops naming it.
  bool every_state_arrives = false;
};

/// What every controller process is told, whatever its transport (scara_controller,
/// scara_cyclone_controller): each transport's Options add only its own.
struct ControllerProcessOptions {
  std::string kind = "fadsc";         ///< the law (the registry's name)
  std::int32_t controller_id = 1;
  int domain = 0;
  int expect_command_readers = 1;     ///< the plant (the monitor reads decisions, not commands)
  double discovery_timeout_s = 20.0;
  int status_every = 500;             ///< answers between ControllerStatus samples
  loop::FaultSchedule faults;         ///< injected faults (the ones that concern this controller are applied)
  double join_at_s = 0.0;             ///< a scripted swap's controller: answers states from period round(T / T_s) on

  /// The runner's options, J = round(join_at_s / period_s) (loop/swap_schedule.hpp);
  /// `every_state_arrives`: the loop runs in lockstep (a transport that knows its clock says so).
  ControllerRunnerOptions runner(double period_s, bool every_state_arrives = false) const;
};

class ControllerRunner {
 public:
  /// CLOCK_MONOTONIC ns in a node; anything monotonic in a test.
  using Clock = std::int64_t (*)() noexcept;

  /// States that never arrived: periods first … first + count − 1 (count 0: none).
  struct LostStates {
    std::int64_t first = -1;
    std::int64_t count = 0;
  };

  /// What the transport writes after a call, in this order: `release`, then `answer`; then a
  /// ControllerStatus if `status_due`. Pointers stay valid until the next call. `lost.count` > 0:
  /// lockstep lost states; the transport stops the process with an error naming them.
  struct Output {
    const ControllerAnswer* release = nullptr;
    const ControllerAnswer* answer = nullptr;
    bool status_due = false;
    LostStates lost;
  };

  /// `law` is reset here and must outlive the runner.
  ControllerRunner(TrackingController& law, ControllerRunnerOptions options, double period_s, Clock clock);

  Output on_state(const StateSample& state) noexcept;
  Output on_reference(std::int64_t period, const JointReference& reference) noexcept;

  std::int32_t controller_id() const noexcept { return options_.controller_id; }
  /// Answers computed (sent or held back): ControllerStatus.commands_sent, the promotion's count.
  std::uint64_t answers() const noexcept { return answers_; }
  /// Every state that arrived, re-sends included.
  std::uint64_t states_received() const noexcept { return pairing_.states_received() + duplicate_states_; }
  std::uint64_t reference_waits() const noexcept { return pairing_.reference_waits(); }
  /// Duplicates of the newest state (lockstep re-sends); states_received() counts them too.
  std::uint64_t duplicate_states() const noexcept { return duplicate_states_; }
  /// The states lockstep lost (count 0: none): once lost, nothing more is answered.
  LostStates lost_states() const noexcept { return lost_; }
  std::int64_t last_answered() const noexcept { return pairing_.last_answered(); }
  /// t of the newest state answered (0 before any): the stamp of a status or a promotion request.
  double last_answered_time_s() const noexcept;
  std::uint64_t tracked_periods() const noexcept { return tracking_.tracked_periods(); }

 private:
  Output answer(const StateSample& state, const JointReference& reference) noexcept;

  TrackingController& law_;
  ControllerRunnerOptions options_;
  double period_s_;
  Clock clock_;
  StateReferencePairing<StateSample> pairing_;
  TrackingMemory tracking_;
  ControllerAnswer answer_, held_, released_;
  bool holding_ = false;
  std::int64_t newest_received_ = -1;  ///< the newest state that arrived: a gap or a re-send is seen against it
  LostStates lost_;
  std::uint64_t duplicate_states_ = 0;
  std::uint64_t answers_ = 0;
};

}  // namespace scara
