#pragma once
// SIGINT/SIGTERM → a stop flag that every node's loop polls (async-signal-safe: one atomic store),
// and the shutdown watchdog that bounds how long a node may take to exit (docs/deployment.md
// "Bounded shutdown").

#include <functional>

namespace scara::dds {

// Seconds from SIGTERM/SIGINT, or from the end of a node's run, to a forced _exit() if the node is
// still alive (a middleware thread that never returns from a join, a listener thread spinning).
// Below the launcher's and the tests' 2 s bound; the node flushes what it owns before that.
inline constexpr double kShutdownBudgetS = 1.5;
// Exit status of a node the watchdog ended before it had decided its own (node_main.hpp's
// kExitShutdownHung); kShutdownGuardErrorExit is its kExitBadInput, what an exception leaves.
inline constexpr int kShutdownWatchdogExit = 8;
inline constexpr int kShutdownGuardErrorExit = 2;

// Blocks SIGINT/SIGTERM in the calling thread (and so in every thread created later) and starts the
// watchdog thread, the only one that takes them. Call it first in main, before any thread exists.
void install_stop_signals();
bool stop_requested() noexcept;

/// Polls every 5 ms until `ready()`, a stop request or `timeout_s`. Returns ready(). Vendor-neutral:
/// the Fast DDS and the Cyclone nodes wait for discovery with it.
bool wait_until(const std::function<bool()>& ready, double timeout_s);
void request_stop() noexcept;
// SIGUSR1 is an operator's request to the node (scara_controller: "ask the plant to make me
// active", deploy/swap --to-id; the Cyclone controller: promote a --role standby). The watchdog
// thread takes it like the stop signals (blocked everywhere else, so no handler races a node's
// own); this returns whether one came since the last call, and clears it.
bool take_operator_request() noexcept;
// Blocks the calling thread until a stop is requested (polls every 20 ms).
void wait_for_stop();

// Starts the shutdown budget (once; a later call only records the exit code). A stop signal arms
// it too. When the budget runs out the process says so on stderr and _exit()s with `exit_code`.
void arm_shutdown_watchdog(int exit_code) noexcept;

// Declared right after a node: its destructor runs before the node's, so the watchdog is armed
// while the node tears its participant down. `done(code)` records the status main returns; an
// exception leaving the scope arms with 2 (the nodes' "error" status).
class ShutdownGuard {
 public:
  ShutdownGuard() = default;
  ShutdownGuard(const ShutdownGuard&) = delete;
  ShutdownGuard& operator=(const ShutdownGuard&) = delete;
  ~ShutdownGuard() { arm_shutdown_watchdog(code_); }
  int done(int code) noexcept {
    code_ = code;
    return code;
  }

 private:
  int code_ = kShutdownGuardErrorExit;
};

}  // namespace scara::dds
