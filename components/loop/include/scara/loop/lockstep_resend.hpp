#pragma once
/// Lockstep's repair of a state that a reader never got: a stop-and-wait ARQ whose acknowledgement
/// is the answer itself.
///
/// The lockstep readers of the state (the controller's, trajgen's) are BEST_EFFORT: they send no
/// per-sample acknowledgement (docs/dds.md "Lockstep speed"). Once both sides of a match are
/// complete a data-sharing sample cannot be lost in lockstep: the plant writes k + 1 only after
/// every expected answer to k (loop::LockstepWait), so no reader lags the writer's pool. What can
/// be lost is a sample written before the reader's side of the match completed (Fast DDS 2.9.1
/// replays no history to a data-sharing reader that matched late). So the plant re-sends state k
/// while k stays open:
///
///   written(k, t₀)         state k is written for the first time at t₀
///   due(t)                 a re-send is due when t ≥ t_n, t_n = t_{n−1} + D·2^(n−1), t_0 = t₀
///                          (n = re-sends of k so far, D = first_after_ns: 10, 20, 40 … ms apart),
///                          at most N = max_per_period times for one period
///
/// A re-sent state is the same sample (same period, same stamps). A controller answers a period
/// once (ControllerRunner ignores a duplicate of the newest state), trajgen only needs the newest
/// state, the monitor ignores duplicates: so a re-send changes no figure of the run but its own
/// count, and lockstep still equals in-process to the last bit. Each re-send takes a slot of the
/// writer's history (depth 256), so the monitor's window counts samples, not periods: the plant
/// opens k only while (k − r) + resent_from(r) ≤ W, r the monitor's recorded rows, W its window
/// (128, loop::lockstep_may_open), resent_from(r) the re-sends of periods ≥ r. So at most W + 1 + N
/// < 256 samples are ever ahead of the monitor, re-sends or not, and its reliable readers lose
/// nothing. (Without that, a slow machine that re-sends in every period overran the history: a
/// lockstep run under strace lost 123 monitor samples.) With D = 10 ms the 8th re-send falls
/// 2.55 s after the first write, before the lockstep watchdog (5 s by default) declares the
/// missing controller dead.
///
/// Pure: the time is the caller's; no allocation.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace scara::loop {

class LockstepResend {
 public:
  struct Parameters {
    std::int64_t first_after_ns = 10'000'000;  ///< D: the first re-send, this long after the first write
    int max_per_period = 8;                    ///< N: re-sends of one period at most
  };

  LockstepResend() = default;
  explicit LockstepResend(Parameters parameters) : parameters_(parameters) {}

  static constexpr std::size_t kRing = 1024;  ///< periods whose re-send counts are kept (> the window)

  /// State `period` was written for the first time at `now_ns` (periods come in order).
  void written(std::int64_t period, std::int64_t now_ns) noexcept {
    period_ = period;
    resends_ = 0;
    next_ns_ = now_ns + parameters_.first_after_ns;
    resends_through_[slot(period)] = total_;
  }

  /// Is a re-send of the open period due at `now_ns`? If so it is counted and the caller writes it.
  bool due(std::int64_t now_ns) noexcept {
    if (period_ < 0 || resends_ >= parameters_.max_per_period || now_ns < next_ns_) return false;
    ++resends_;
    ++total_;
    next_ns_ += parameters_.first_after_ns << resends_;
    resends_through_[slot(period_)] = total_;
    return true;
  }

  /// Re-sends of periods ≥ `rows` (the monitor has taken the states of the periods before it): the
  /// samples beyond one per period that the monitor still has to take. All of them when `rows` is
  /// 0 or older than the ring (a silent monitor): never fewer than there are.
  std::uint64_t resent_from(std::uint64_t rows) const noexcept {
    if (rows == 0 || period_ < 0) return total_;
    const auto newest = static_cast<std::uint64_t>(period_);
    if (rows > newest) return 0;
    if (newest - rows >= kRing - 1) return total_;
    return total_ - resends_through_[slot(static_cast<std::int64_t>(rows) - 1)];
  }

  /// When the next re-send of the open period falls due (INT64_MAX: none is left).
  std::int64_t next_due_ns() const noexcept {
    return period_ < 0 || resends_ >= parameters_.max_per_period ? std::numeric_limits<std::int64_t>::max() : next_ns_;
  }

  std::int64_t period() const noexcept { return period_; }
  int resends_of_period() const noexcept { return resends_; }
  /// Re-sends over the run: report.json `lockstep_state_resends`.
  std::uint64_t total() const noexcept { return total_; }
  const Parameters& parameters() const noexcept { return parameters_; }

 private:
  Parameters parameters_{};
  std::int64_t period_ = -1;
  int resends_ = 0;
  std::int64_t next_ns_ = 0;
  std::uint64_t total_ = 0;
  std::array<std::uint64_t, kRing> resends_through_{};  ///< total_ once period p (slot p) was last written
  static std::size_t slot(std::int64_t period) noexcept { return static_cast<std::size_t>(period) % kRing; }
};

}  // namespace scara::loop
