#pragma once
/// Deterministic fault injection by period, one syntax for every mode (`--fault SPEC`, repeatable):
///
///   silent:ID@P+N         controller ID answers nothing for periods P … P+N−1 (it does not run:
///                         as a stalled process, its filters and weights do not advance)
///   nan:ID@P+N            controller ID runs, but its answers to P … P+N−1 are non-finite
///   late:ID@P+N           controller ID runs, but its answers to P … P+N−1 arrive after the period
///                         closed (a slow wake-up in realtime, made deterministic): each is offered
///                         to the arbiter at the start of the next period, when it can only be
///                         counted late (or stale, from a standby), never applied
///   drop-state@P+N        the states of P … P+N−1 never reach the controllers
///   drop-reference@P+N    the references of P … P+N−1 never reach the controllers
///   lose-state:ID@P+N     over DDS only: controller ID's state reader loses the states of
///                         P … P+N−1 and every re-send of them, and nobody else knows: a sample
///                         lost on the link. The plant waits for the answer as usual (lockstep
///                         re-sends, then the watchdog); the controller sees the gap when state
///                         P+N arrives, and in lockstep stops naming it (ControllerRunner). The
///                         in-process loop has no link and refuses it (use drop-state there)
///
/// A controller that lacks the state or the reference of a period does not run for it. The plant
/// and the monitor still see every state and reference (the samples are lost on the way to the
/// controllers, which is where a lossy link would lose them). In-process the loop applies the
/// schedule itself; over DDS each process applies the faults that concern it (the controller
/// ID its own silence and NaNs, every controller the drops), and the lockstep plant, which knows
/// the schedule too, does not wait for answers the schedule says will not come — so a lockstep run
/// with faults equals the in-process run with the same faults to the last bit. Pure.

#include <cstdint>
#include <string>
#include <vector>

namespace scara::loop {

enum class FaultKind { kSilent, kNonFinite, kDropState, kDropReference, kLate, kLoseState };

struct Fault {
  FaultKind kind = FaultKind::kSilent;
  std::int32_t controller_id = -1;  ///< silent, nan, late and lose-state only
  std::int64_t first_period = 0;    ///< P
  std::int64_t periods = 0;         ///< N ≥ 1
  bool covers(std::int64_t period) const noexcept { return period >= first_period && period < first_period + periods; }
};

/// Parses one SPEC; throws std::invalid_argument quoting it and naming the rule it broke.
Fault parse_fault(const std::string& spec);
/// The SPEC text of a fault (parse_fault(to_string(f)) == f).
std::string to_string(const Fault& fault);

class FaultSchedule {
 public:
  FaultSchedule() = default;
  explicit FaultSchedule(std::vector<Fault> faults) : faults_(std::move(faults)) {}
  /// Every SPEC parsed (throws at the first bad one).
  static FaultSchedule parse(const std::vector<std::string>& specs);

  bool empty() const noexcept { return faults_.empty(); }
  const std::vector<Fault>& faults() const noexcept { return faults_; }
  std::vector<std::string> specs() const;
  /// Throws std::invalid_argument quoting the first silent/nan fault whose controller id is not
  /// one of `ids` (the run's controllers): such a fault would silently do nothing.
  void check_controllers(const std::vector<std::int32_t>& ids) const;

  bool silent(std::int32_t controller_id, std::int64_t period) const noexcept;
  bool non_finite(std::int32_t controller_id, std::int64_t period) const noexcept;
  /// Is controller ID's answer to `period` held back until that period has closed?
  bool late(std::int32_t controller_id, std::int64_t period) const noexcept;
  bool state_dropped(std::int64_t period) const noexcept;
  bool reference_dropped(std::int64_t period) const noexcept;
  /// Does controller ID's reader lose state `period` on the link (lose-state)? The plant's
  /// queries below ignore it: the plant does not know of a sample lost on the link.
  bool state_lost(std::int32_t controller_id, std::int64_t period) const noexcept;
  /// The first lose-state fault (nullptr: none): the in-process loop refuses it.
  const Fault* link_fault() const noexcept;
  /// Does controller ID run for `period` (not silent, and it has the state and the reference)?
  bool runs(std::int32_t controller_id, std::int64_t period) const noexcept;
  /// Will controller ID deliver an answer the plant can accept (it runs, its torque is finite and
  /// it arrives before the period closes)?
  bool delivers_valid_answer(std::int32_t controller_id, std::int64_t period) const noexcept;
  /// It sends an answer to `period` before the period closes (valid or not: runs, not late).
  bool sends_answer(std::int32_t controller_id, std::int64_t period) const noexcept;

 private:
  bool any(FaultKind kind, std::int32_t controller_id, std::int64_t period) const noexcept;
  std::vector<Fault> faults_;
};

}  // namespace scara::loop
