#pragma once
// The checks every reader of TorqueCommand applies before a command may count (the plant before
// applying it, the monitor before recording it): one definition, so both agree on what a valid
// command is. Header-only, no allocation, no lock: the plant calls them in its command listener.

#include <cmath>
#include <cstddef>

#include "scara_msgs.h"

namespace scara::msg {

// Every torque finite.
inline bool torque_is_finite(const TorqueCommand& command) noexcept {
  for (const double tau : command.torque()) {
    if (!std::isfinite(tau)) return false;
  }
  return true;
}

// Every |torque| <= bound (loop.command_torque_bound); false for a NaN too.
inline bool torque_is_within(const TorqueCommand& command, double bound) noexcept {
  for (const double tau : command.torque()) {
    if (!(std::abs(tau) <= bound)) return false;
  }
  return true;
}

}  // namespace scara::msg
