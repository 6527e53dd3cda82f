#pragma once
/// Lockstep's answer to "may period k close?": not a wall-clock timeout but the answers themselves,
/// so a lockstep run over DDS makes exactly the in-process loop's decisions.
///
/// Period k may close once every controller *expected* for k has answered k: an accepted answer in
/// the arbiter or, in a period where the fault schedule makes its answer non-finite (`nan`), the
/// non-finite answer the plant's screening rejected (non_finite_answer()). Expected: launched with
/// the plant (from period 0, or from its join period J for a scripted swap, loop/swap_schedule.hpp)
/// or registered by an earlier accepted answer, not found dead, and the fault schedule lets it
/// send an answer to k in time (not silent, no dropped sample, not late). Waiting for the nan
/// answer keeps the plant from running ahead of a controller whose answers it rejects: one that
/// fell behind lost states from its reader's history, and its law was no longer the in-process
/// one (a Cyclone controller under `nan:1@3000+20` lost 10 states so). Only in nan periods: a
/// rejected answer is not proof of its sender (a rogue writer may carry any id,
/// DdsLoop.BadCommandsAreRejectedCountedAndNeverApplied), so outside them it never closes a
/// period. A controller is dead
/// when the watchdog expired while the loop waited for it (expire()) or when its process left the
/// domain (left()); it is expected again as soon as anything arrives from it (heard_from()). Pure: the watchdog's time is the caller's.

#include <array>
#include <cstdint>
#include <vector>

#include "scara/loop/arbiter.hpp"
#include "scara/loop/fault_schedule.hpp"

namespace scara::loop {

class LockstepWait {
 public:
  /// `launched`: the ids started with the plant. Throws std::invalid_argument for an id the arbiter
  /// does not accept, naming it.
  LockstepWait(const ArbiterParameters& parameters, const std::vector<std::int32_t>& launched);

  /// A scripted swap's controller: launched, and expected from `first_period` on (not before).
  /// Throws std::invalid_argument for an id the arbiter does not accept, naming it.
  void join(std::int32_t id, std::int64_t first_period);

  /// Is controller `id` expected to answer `period`?
  bool expects(const Arbiter& arbiter, const FaultSchedule& faults, std::int32_t id, std::int64_t period) const noexcept;
  /// May the open period close: has every expected controller answered it?
  bool complete(const Arbiter& arbiter, const FaultSchedule& faults) const noexcept;
  /// The watchdog expired: every expected controller that has not answered is dead. Returns how many.
  int expire(const Arbiter& arbiter, const FaultSchedule& faults) noexcept;
  /// Something arrived from `id`: it is expected again.
  void heard_from(std::int32_t id) noexcept;
  /// The process that answered for `id` left the domain (its command writer unmatched: a clean exit,
  /// e.g. the old controller that `deploy/swap --to KIND` stops). It is not waited for, as if the
  /// watchdog had expired, until something arrives from `id` again (a new process may take the id).
  void left(std::int32_t id) noexcept;
  /// A non-finite answer carrying `id` to `period` was rejected before it reached the arbiter.
  void non_finite_answer(std::int32_t id, std::int64_t period) noexcept;
  bool dead(std::int32_t id) const noexcept;

 private:
  int index_of(std::int32_t id) const noexcept;
  std::vector<std::int32_t> ids_;
  std::array<bool, kMaxControllers> launched_{}, dead_{};
  std::array<std::int64_t, kMaxControllers> first_period_{};  // launched ones: expected from here
  std::array<std::int64_t, kMaxControllers> non_finite_period_{};  // newest period with a non-finite answer (-1: none)
  bool answered(const Arbiter& arbiter, const FaultSchedule& faults, std::size_t index) const noexcept;
};

}  // namespace scara::loop
