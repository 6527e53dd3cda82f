#pragma once
// Optional real-time hygiene for the plant's loop thread: mlockall, SCHED_FIFO, CPU affinity.
// Each step is tried and its outcome returned as text so that the node logs what it got (an
// unprivileged process gets "not permitted", which is fine for simulation).

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace scara::dds {

struct RealtimeOptions {
  bool lock_memory = true;
  int fifo_priority = 0;  // 0: keep SCHED_OTHER
  int cpu = -1;           // -1: no affinity
};

std::vector<std::string> apply_realtime_hygiene(const RealtimeOptions& options);

/// The calling thread's real-time priority (SCHED_FIFO or SCHED_RR), 0 when it is not real-time.
int realtime_priority_of_this_thread() noexcept;

// Keeps the calling thread's CPU from going idle while it lives: a SCHED_IDLE thread on the same
// CPUs (it inherits the creator's affinity) spins (with pause) and yields the CPU to any other runnable thread at once
// (SCHED_IDLE runs only when nothing else wants the CPU, and every SCHED_FIFO or SCHED_OTHER
// wake-up preempts it). Why: a virtual CPU that halts when idle takes tens of microseconds, and
// sometimes milliseconds, to run a thread woken on it (measured: docs/benchmarks.md); a busy one
// runs it right away. The cost is the CPU's idle time, burnt. RAII: the destructor stops it.
class KeepCpuAwake {
 public:
  KeepCpuAwake();
  ~KeepCpuAwake();
  KeepCpuAwake(const KeepCpuAwake&) = delete;
  KeepCpuAwake& operator=(const KeepCpuAwake&) = delete;
  // What was applied, for the node's log.
  const std::string& outcome() const { return outcome_; }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string outcome_;
};

}  // namespace scara::dds
