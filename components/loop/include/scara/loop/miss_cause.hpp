#pragma once
/// Why a realtime period missed its deadline: the host or the loop (issue 15). Pure: the plant's
/// wake-up lateness and the period's slack are inputs.
///
/// Period k is released at r_k and its command is due at d_k = r_k + f·T (f =
/// --deadline-fraction), so its slack is s = d_k − r_k = f·T. The plant itself woke for k at
/// w_k; late_k = w_k − r_k (before any re-anchoring, loop/release_schedule.hpp).
///   - late_k ≥ s: the period was lost before its state left. The host did not run the plant in
///     time (hypervisor steal, a SIGSTOP, a higher-priority thread): kHost.
///   - late_k < s: the state left with time to spare and no answer came by d_k: the controller,
///     the transport or another process of ours was late: kLoop.
/// Lockstep and the in-process loop have no clock: every miss there is the loop's (a silent or
/// faulted controller, the lockstep watchdog).

#include <cstdint>

namespace scara::loop {

enum class MissCause { kHost, kLoop };

/// The cause of a missed period whose plant woke `wake_late_ns` after the release, with
/// `slack_ns` = d_k − r_k.
constexpr MissCause classify_miss(std::int64_t wake_late_ns, std::int64_t slack_ns) noexcept {
  return wake_late_ns >= slack_ns ? MissCause::kHost : MissCause::kLoop;
}

/// Missed periods counted by cause; host + loop is the run's deadline misses.
struct MissCauseCounts {
  std::uint64_t host = 0;
  std::uint64_t loop = 0;

  constexpr void add(MissCause cause) noexcept { ++(cause == MissCause::kHost ? host : loop); }
  constexpr std::uint64_t total() const noexcept { return host + loop; }
};

}  // namespace scara::loop
