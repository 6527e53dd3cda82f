#pragma once
/// The command-loss policy: what the plant applies in a period that has no accepted command.
///
/// The shape is an industrial drive's communication watchdog (CiA 402 practice, IEC 61800-5-2
/// stop category 1): ride through a short gap, then a controlled ramp to zero torque, then a
/// latched stop (safe torque off) that only a reset clears. With n the number of consecutive
/// periods without an accepted command, H = hold_periods and R = ramp_periods, the torque applied
/// in such a period is
///
///   n ≤ H:          τ = τ_last                          (held)
///   H < n ≤ H + R:  τ = τ_last · (H + R − n) / R        (ramped; reaches 0 at n = H + R)
///   n > H + R:      τ = 0, latched                       (stopped)
///
/// where τ_last is the last command applied. The watchdog arms with the first accepted command (a
/// drive's does when it is enabled): before it the plant applies nothing and keeps the arm's
/// brakes closed (waiting), however long the controllers take to start. Once latched, later commands are ignored: the stop
/// holds until reset(), as a drive's quick stop does until the fault is acknowledged. A period
/// with an accepted command before the latch applies it and resets n. So the plant never holds a
/// stale torque for more than H periods, and never applies one for more than H + R periods.
/// Defaults and their reasons: docs/loop-decisions.md, "The command-loss policy". Pure: no clock, no I/O, no allocation.

#include <cstdint>
#include <stdexcept>

#include "scara/common/types.hpp"

namespace scara::loop {

/// How a period's torque came about (published per period by the plant, recorded by the monitor).
enum class CommandMode : std::int32_t {
  kApplied = 1,  ///< an accepted command of this period
  kHeld = 2,     ///< no command: the last one, held (n ≤ H)
  kRamped = 3,   ///< no command: the last one, scaled towards zero (H < n ≤ H + R)
  kStopped = 4,  ///< latched stop: zero torque whatever arrives
  kWaiting = 5,  ///< no command accepted yet: zero torque, brakes closed, the watchdog not armed
};

const char* to_string(CommandMode mode) noexcept;

struct CommandLossParameters {
  int hold_periods = 20;  ///< H ≥ 0
  int ramp_periods = 50;  ///< R ≥ 1
};

/// Throws std::invalid_argument naming the key when H < 0 or R < 1.
void validate(const CommandLossParameters& parameters);

class CommandLossPolicy {
 public:
  explicit CommandLossPolicy(CommandLossParameters parameters);  ///< throws std::invalid_argument

  struct Output {
    JointVector torque = JointVector::Zero();
    CommandMode mode = CommandMode::kApplied;
  };

  /// Forgets everything: zero last torque, no loss, no stop.
  void reset() noexcept;
  /// Period `period`: `accepted` is the accepted command of that period, or nullptr for none.
  Output on_period(std::int64_t period, const JointVector* accepted) noexcept;

  bool stopped() const noexcept { return stop_period_ >= 0; }
  bool armed() const noexcept { return armed_; }
  std::uint64_t waiting_periods() const noexcept { return waiting_; }
  /// The first period of the latched stop (n = H + R + 1), −1 while not stopped.
  std::int64_t stop_period() const noexcept { return stop_period_; }
  std::uint64_t held_periods() const noexcept { return held_; }
  std::uint64_t ramped_periods() const noexcept { return ramped_; }
  std::uint64_t stopped_periods() const noexcept { return stopped_; }
  const CommandLossParameters& parameters() const noexcept { return parameters_; }

 private:
  CommandLossParameters parameters_;
  JointVector last_ = JointVector::Zero();
  std::int64_t lost_ = 0;  // n: consecutive periods without an accepted command
  bool armed_ = false;     // an accepted command has been applied
  std::uint64_t waiting_ = 0;
  std::int64_t stop_period_ = -1;
  std::uint64_t held_ = 0, ramped_ = 0, stopped_ = 0;
};

}  // namespace scara::loop
