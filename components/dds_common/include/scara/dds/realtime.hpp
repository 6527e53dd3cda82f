#pragma once
// Optional real-time hygiene for the plant's loop thread: mlockall, SCHED_FIFO, CPU affinity.
// Each step is tried and its outcome returned as text so that the node logs what it got (an
// unprivileged process gets "not permitted", which is fine for simulation).

#include <string>
#include <vector>

namespace scara::dds {

struct RealtimeOptions {
  bool lock_memory = true;
  int fifo_priority = 0;  // 0: keep SCHED_OTHER
  int cpu = -1;           // -1: no affinity
};

std::vector<std::string> apply_realtime_hygiene(const RealtimeOptions& options);

}  // namespace scara::dds
