#include "scara/dds/signals.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <thread>

#include "scara/dds/clock.hpp"
#include "scara/dds/realtime.hpp"

namespace scara::dds {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_operator_request{false};
std::atomic<bool> g_armed{false};
std::atomic<int> g_exit_code{kShutdownWatchdogExit};

// SIGINT/SIGTERM are blocked in every thread but this one (install_stop_signals blocks them
// before any other thread exists, and threads inherit the mask), so the kernel hands them to
// this thread even when a SCHED_FIFO thread of the node spins on its CPU. In a realtime node it
// runs at the highest FIFO priority: seen on this machine, an orphaned plant with a thread
// spinning at FIFO 50 starved a same-priority watchdog for minutes (issue 13).
void watchdog() {
  if (realtime_priority_of_this_thread() > 0) {
    sched_param param{};
    param.sched_priority = sched_get_priority_max(SCHED_FIFO);
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);  // best effort: stays as it was if not permitted
  }
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigaddset(&stops, SIGUSR1);
  for (;;) {
    // Either a stop signal or arm_shutdown_watchdog (which posts the semaphore and signals us).
    int sig = 0;
    if (g_armed.load()) break;
    timespec poll{0, 50'000'000};
    siginfo_t info{};
    sig = sigtimedwait(&stops, &info, &poll);
    if (sig == SIGUSR1) {
      g_operator_request.store(true);
      continue;
    }
    if (sig == SIGINT || sig == SIGTERM) {
      g_stop.store(true);
      break;
    }
  }
  g_armed.store(true);
  timespec budget{static_cast<time_t>(kShutdownBudgetS),
                  static_cast<long>((kShutdownBudgetS - static_cast<double>(static_cast<time_t>(kShutdownBudgetS))) * 1e9)};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &budget, &budget) == EINTR) {
  }
  const int code = g_exit_code.load();
  char line[200];
  const int n = std::snprintf(line, sizeof line,
                              "shutdown watchdog: still running %.1f s after the stop or the end of the run "
                              "(a middleware thread did not return); exiting with status %d without the rest "
                              "of the teardown\n",
                              kShutdownBudgetS, code);
  if (n > 0) {
    [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, line, static_cast<size_t>(n));
  }
  ::_exit(code);
}
}  // namespace

bool take_operator_request() noexcept { return g_operator_request.exchange(false); }

void install_stop_signals() {
  static bool started = false;
  if (started) return;
  started = true;
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigaddset(&stops, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &stops, nullptr);  // inherited by every thread created from now on
  std::thread(watchdog).detach();
}

bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop.store(true); }

void wait_for_stop() {
  while (!stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void arm_shutdown_watchdog(int exit_code) noexcept {
  g_exit_code.store(exit_code);
  g_armed.store(true);  // the watchdog sees it within 50 ms and starts the budget
}

bool wait_until(const std::function<bool()>& ready, double timeout_s) {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (!ready()) {
    if (stop_requested() || monotonic_ns() > deadline) return ready();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace scara::dds
