#pragma once
/// Pairs state k with reference k, as the in-process loop does (τ_k = update(t_k, state_k, ref_k)).
/// References arrive ahead (trajgen keeps a lookahead) into a ring indexed by k; a state that
/// arrives before its reference is parked and answered when reference k lands (a newer state
/// replaces an older parked one: the older can no longer be answered in time). Old and duplicate
/// states are ignored. Shared by the Fast DDS and the Cyclone DDS controller nodes; `State` is
/// whatever the node keeps of a state sample (it echoes its stamps in the command). Pure,
/// allocation-free, not thread-safe: the node serialises the calls.

#include <array>
#include <cstddef>
#include <cstdint>

#include "scara/common/types.hpp"

namespace scara {

template <typename State>
class StateReferencePairing {
 public:
  static constexpr std::size_t kRing = 256;

  /// State k arrived: the reference to answer it with now, or nullptr (old, duplicate, or parked).
  const JointReference* on_state(std::int64_t k, const State& state) noexcept {
    ++states_received_;
    if (k <= last_answered_) return nullptr;
    const Slot& slot = ring_[static_cast<std::size_t>(k) % kRing];
    if (slot.period == k) return &slot.reference;
    parked_ = true;
    parked_period_ = k;
    parked_state_ = state;
    ++reference_waits_;
    return nullptr;
  }

  /// Reference k arrived: the parked state k that can now be answered (with reference(k)), or nullptr.
  const State* on_reference(std::int64_t k, const JointReference& reference) noexcept {
    Slot& slot = ring_[static_cast<std::size_t>(k) % kRing];
    slot.period = k;
    slot.reference = reference;
    if (parked_ && parked_period_ == k) {
      parked_ = false;
      return &parked_state_;
    }
    return nullptr;
  }

  const JointReference& reference(std::int64_t k) const noexcept { return ring_[static_cast<std::size_t>(k) % kRing].reference; }

  /// State k has been answered (or will never be): older parked states are dropped. It only clears
  /// the parked flag, so the state on_reference() returned stays valid while it is answered.
  void answered(std::int64_t k) noexcept {
    if (k > last_answered_) last_answered_ = k;
    if (parked_ && parked_period_ <= k) parked_ = false;
  }

  std::int64_t last_answered() const noexcept { return last_answered_; }
  std::uint64_t states_received() const noexcept { return states_received_; }
  std::uint64_t reference_waits() const noexcept { return reference_waits_; }

 private:
  struct Slot {
    std::int64_t period = -1;
    JointReference reference;
  };
  std::array<Slot, kRing> ring_{};
  bool parked_ = false;
  std::int64_t parked_period_ = -1;
  State parked_state_{};
  std::int64_t last_answered_ = -1;
  std::uint64_t states_received_ = 0, reference_waits_ = 0;
};

}  // namespace scara
