#include "scara/loop/command_loss.hpp"

#include <string>

namespace scara::loop {

const char* to_string(CommandMode mode) noexcept {
  switch (mode) {
    case CommandMode::kApplied: return "applied";
    case CommandMode::kHeld: return "held";
    case CommandMode::kRamped: return "ramped";
    case CommandMode::kStopped: return "stopped";
    case CommandMode::kWaiting: return "waiting";
  }
  return "unknown";
}

void validate(const CommandLossParameters& parameters) {
  if (parameters.hold_periods < 0) {
    throw std::invalid_argument("loop.command_loss.hold_periods: must be >= 0, got " +
                                std::to_string(parameters.hold_periods));
  }
  if (parameters.ramp_periods < 1) {
    throw std::invalid_argument("loop.command_loss.ramp_periods: must be >= 1, got " +
                                std::to_string(parameters.ramp_periods));
  }
}

CommandLossPolicy::CommandLossPolicy(CommandLossParameters parameters) : parameters_(parameters) {
  validate(parameters_);
}

void CommandLossPolicy::reset() noexcept {
  last_.setZero();
  lost_ = 0;
  armed_ = false;
  waiting_ = 0;
  stop_period_ = -1;
  held_ = ramped_ = stopped_ = 0;
}

CommandLossPolicy::Output CommandLossPolicy::on_period(std::int64_t period, const JointVector* accepted) noexcept {
  Output out;
  if (stopped()) {
    ++stopped_;
    out.mode = CommandMode::kStopped;  // latched: zero torque, commands ignored
    return out;
  }
  if (accepted != nullptr) {
    armed_ = true;
    last_ = *accepted;
    lost_ = 0;
    out.torque = last_;
    out.mode = CommandMode::kApplied;
    return out;
  }
  if (!armed_) {
    ++waiting_;
    out.mode = CommandMode::kWaiting;
    return out;
  }
  ++lost_;
  const std::int64_t hold = parameters_.hold_periods;
  const std::int64_t ramp = parameters_.ramp_periods;
  if (lost_ <= hold) {
    ++held_;
    out.torque = last_;
    out.mode = CommandMode::kHeld;
  } else if (lost_ <= hold + ramp) {
    ++ramped_;
    out.torque = last_ * (static_cast<double>(hold + ramp - lost_) / static_cast<double>(ramp));
    out.mode = CommandMode::kRamped;
  } else {
    stop_period_ = period;
    ++stopped_;
    out.mode = CommandMode::kStopped;
  }
  return out;
}

}  // namespace scara::loop
