#include "scara/dds/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <future>

#include "scara/dds/clock.hpp"

namespace scara::dds {

int realtime_priority_of_this_thread() noexcept {
  int policy = SCHED_OTHER;
  sched_param parameter{};
  if (pthread_getschedparam(pthread_self(), &policy, &parameter) != 0) return 0;
  return policy == SCHED_FIFO || policy == SCHED_RR ? parameter.sched_priority : 0;
}

std::vector<std::string> apply_realtime_hygiene(const RealtimeOptions& options) {
  std::vector<std::string> outcome;
  if (options.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      outcome.emplace_back("mlockall: locked");
    } else {
      outcome.emplace_back(std::string("mlockall: not applied (") + std::strerror(errno) + ")");
    }
  }
  if (options.fifo_priority > 0) {
    sched_param parameter{};
    parameter.sched_priority = options.fifo_priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameter);
    outcome.emplace_back(error == 0 ? "SCHED_FIFO " + std::to_string(options.fifo_priority) + ": set"
                                    : std::string("SCHED_FIFO: not applied (") + std::strerror(error) + ")");
  }
  if (options.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options.cpu, &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    outcome.emplace_back(error == 0 ? "affinity: CPU " + std::to_string(options.cpu)
                                    : std::string("affinity: not applied (") + std::strerror(error) + ")");
  }
  return outcome;
}

KeepCpuAwake::KeepCpuAwake() {
  // The new thread inherits the creator's CPU affinity; it only drops its own policy to SCHED_IDLE.
  std::promise<int> applied;
  std::future<int> result = applied.get_future();
  thread_ = std::thread([this, &applied] {
    sched_param parameter{};
    applied.set_value(pthread_setschedparam(pthread_self(), SCHED_IDLE, &parameter));
    while (!stop_.load(std::memory_order_relaxed)) cpu_relax();
  });
  const int error = result.get();
  outcome_ = error == 0 ? std::string("keep-awake: a SCHED_IDLE thread spins on this thread's CPUs")
                        : std::string("keep-awake: not applied (") + std::strerror(error) + ")";
  if (error != 0) {
    stop_.store(true);
    thread_.join();
  }
}

KeepCpuAwake::~KeepCpuAwake() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace scara::dds
