#pragma once
// SIGINT/SIGTERM → a stop flag that every node's loop polls (async-signal-safe: one atomic store).

namespace scara::dds {

void install_stop_signals();
bool stop_requested() noexcept;
void request_stop() noexcept;
// Blocks the calling thread until a stop is requested (polls every 20 ms).
void wait_for_stop();

}  // namespace scara::dds
