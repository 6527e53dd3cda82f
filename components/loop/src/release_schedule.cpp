#include "scara/loop/release_schedule.hpp"

#include <cmath>
#include <stdexcept>

namespace scara::loop {

RealtimeSchedule::RealtimeSchedule(std::int64_t period_ns, std::int64_t wake_early_ns, int slip_after_periods,
                                   std::int64_t t0_ns)
    : period_ns_(period_ns),
      wake_early_ns_(wake_early_ns),
      slip_ns_(static_cast<std::int64_t>(slip_after_periods) * period_ns),
      t0_ns_(t0_ns) {
  if (period_ns <= 0) throw std::invalid_argument("control period: must be > 0 ns");
  if (wake_early_ns < 0 || wake_early_ns >= period_ns) {
    throw std::invalid_argument("--wake-early-us: must be in [0, the control period)");
  }
  if (slip_after_periods < 0) throw std::invalid_argument("--slip-after-periods: must be >= 0");
}

std::int64_t RealtimeSchedule::deadline_ns(std::int64_t period, double fraction) const noexcept {
  return release_ns(period) + static_cast<std::int64_t>(std::llround(fraction * static_cast<double>(period_ns_)));
}

RealtimeSchedule::Wake RealtimeSchedule::woke(std::int64_t period, std::int64_t now_ns) noexcept {
  Wake wake;
  wake.release_ns = release_ns(period);
  wake.late_ns = now_ns - wake.release_ns;
  if (slip_ns_ > 0 && wake.late_ns > slip_ns_) {
    wake.skipped_periods = wake.late_ns / period_ns_;
    t0_ns_ += wake.skipped_periods * period_ns_;
    wake.release_ns = release_ns(period);
    ++slips_;
    slipped_periods_ += static_cast<std::uint64_t>(wake.skipped_periods);
  }
  return wake;
}

}  // namespace scara::loop
