#include "scara/dds/signals.hpp"

#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <thread>

namespace scara::dds {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_armed{false};
std::atomic<int> g_exit_code{kShutdownWatchdogExit};
sem_t g_arm;

void arm() noexcept {
  if (!g_armed.exchange(true)) sem_post(&g_arm);  // sem_post is async-signal-safe
}

extern "C" void on_signal(int) {
  g_stop.store(true);
  arm();
}

void watchdog() {
  while (sem_wait(&g_arm) != 0 && errno == EINTR) {
  }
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

void install_stop_signals() {
  static bool started = false;
  if (!started) {
    started = true;
    sem_init(&g_arm, 0, 0);
    std::thread(watchdog).detach();
  }
  struct sigaction action{};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop.store(true); }

void wait_for_stop() {
  while (!stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void arm_shutdown_watchdog(int exit_code) noexcept {
  g_exit_code.store(exit_code);
  arm();
}

}  // namespace scara::dds
