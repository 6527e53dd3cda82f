#pragma once
/// When a law is in tracking mode (TrackingController::track): what a controller runner remembers of
/// its own last answer, to compare with the torque the plant says it applied in that period. Every
/// runner uses it (the in-process loop, the Fast DDS and the Cyclone controller nodes), so the rule
/// is the same in every mode:
///
///   after answering period k with τ_own,k, on learning the torque τ_a,k applied over k (in-process:
///   at the end of k; over DDS: carried by state k + 1):
///       τ_a,k ≠ τ_own,k (any joint, bit for bit)  →  law.track(τ_a,k), before the update of k + 1
///
/// A runner that did not answer k (silent, a dropped state, not joined yet) has nothing to
/// condition: its state did not advance over k. A law whose answers are applied is never touched,
/// so a run without swaps, standbys or faults stays identical to the last bit. Pure, allocation-free.

#include <cstdint>

#include "scara/common/types.hpp"
#include "scara/controller/tracking_controller.hpp"

namespace scara {

class TrackingMemory {
 public:
  void reset() noexcept {
    last_period_ = -1;
    tracked_periods_ = 0;
  }
  /// This runner's law answered `period` with `torque` (its own output, before any injected fault).
  void answered(std::int64_t period, const JointVector& torque) noexcept {
    last_period_ = period;
    last_answer_ = torque;
  }
  /// The plant applied `applied` over `period`. Conditions `law` if that was the period of its last
  /// answer and the answer was not what the plant applied. Returns true if it did.
  bool applied(TrackingController& law, std::int64_t period, const JointVector& applied) noexcept {
    if (period != last_period_ || period < 0) return false;
    last_period_ = -1;  // told once per answer
    if (applied == last_answer_) return false;
    law.track(applied);
    ++tracked_periods_;
    return true;
  }
  /// Periods in which the law was conditioned (its answer was not the applied torque).
  std::uint64_t tracked_periods() const noexcept { return tracked_periods_; }

 private:
  std::int64_t last_period_ = -1;
  JointVector last_answer_ = JointVector::Zero();
  std::uint64_t tracked_periods_ = 0;
};

}  // namespace scara
