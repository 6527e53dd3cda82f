#pragma once
// CLOCK_MONOTONIC in nanoseconds, absolute sleeps, and a futex wait with an absolute deadline:
// the real-time path's only time and wake-up primitives (no allocation, no lock).

#include <atomic>
#include <cstdint>

namespace scara::dds {

std::int64_t monotonic_ns() noexcept;
// One spin-wait step: tells the CPU this is a busy-wait (x86 pause), nothing elsewhere.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME); returns early only on a signal.
void sleep_until_ns(std::int64_t deadline_ns) noexcept;
// Sleeps until deadline_ns - spin_ns, then spins on the clock until deadline_ns: a thread that
// sleeps right up to its release wakes tens of microseconds late on a virtual CPU (measured:
// docs/benchmarks.md); spinning the last stretch trades that much CPU for an on-time release.
void sleep_then_spin_until_ns(std::int64_t deadline_ns, std::int64_t spin_ns) noexcept;
// Blocks while word == expected, until woken or CLOCK_MONOTONIC reaches deadline_ns.
void futex_wait_until(std::atomic<std::uint32_t>& word, std::uint32_t expected, std::int64_t deadline_ns) noexcept;
void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept;

}  // namespace scara::dds
