// The shutdown watchdog (components/nodes/fastdds_runtime signals, docs/deployment.md "Bounded shutdown"):
// a node whose teardown hangs (a middleware thread that never returns, as a Fast DDS
// DataSharingListener did after a SIGKILLed launcher) still exits within 2 s of SIGTERM or of the
// end of its run, with the status it had decided. Each case runs in a forked child that really
// hangs (a join on a thread that never ends); no DDS, so no domain id.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "scara/dds/signals.hpp"

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void hang_forever() {
  std::thread stuck([] {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  });
  stuck.join();  // never returns, like a join on a spinning listener thread
  std::abort();
}

struct Ended {
  bool exited = false;
  int status = -1;
  double after_s = 0.0;  // from the trigger to the exit
};

// Runs `body` in a child; `body` calls `trigger()` at the moment the 2 s bound starts.
template <typename Body>
Ended run_child(Body body) {
  int pipe_fd[2];
  EXPECT_EQ(::pipe(pipe_fd), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fd[0]);
    const auto trigger = [&] {
      const char c = 't';
      [[maybe_unused]] const ssize_t n = ::write(pipe_fd[1], &c, 1);
    };
    body(trigger);
    ::_exit(99);
  }
  ::close(pipe_fd[1]);
  char c = 0;
  Ended e;
  const bool triggered = ::read(pipe_fd[0], &c, 1) == 1;
  const auto from = Clock::now();
  ::close(pipe_fd[0]);
  EXPECT_TRUE(triggered);
  int status = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at most, then the child is killed and the test fails
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      e.after_s = std::chrono::duration<double>(Clock::now() - from).count();
      e.exited = WIFEXITED(status);
      e.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return e;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  ADD_FAILURE() << "the child was still alive 10 s after the trigger: the watchdog did not fire";
  return e;
}

TEST(Shutdown, SigtermWithAHungTeardownExitsWithinTwoSecondsNamingTheWatchdog) {
  const Ended e = run_child([](auto trigger) {
    scara::dds::install_stop_signals();
    trigger();
    ::kill(::getpid(), SIGTERM);
    while (!scara::dds::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    hang_forever();  // the node's teardown after the stop never returns
  });
  EXPECT_TRUE(e.exited);
  EXPECT_EQ(e.status, scara::dds::kShutdownWatchdogExit);
  EXPECT_LT(e.after_s, 2.0);
  EXPECT_GE(e.after_s, scara::dds::kShutdownBudgetS * 0.9) << "the node gets its budget to flush first";
}

struct HangingNode {
  ~HangingNode() { hang_forever(); }  // a participant teardown that never returns
};

TEST(Shutdown, EndOfRunWithAHungTeardownExitsWithinTwoSecondsWithTheStatusMainDecided) {
  const Ended e = run_child([](auto trigger) {
    scara::dds::install_stop_signals();
    {
      HangingNode node;
      scara::dds::ShutdownGuard shutdown;  // as in every node's main, right after the node
      trigger();
      shutdown.done(3);
    }  // the guard arms the watchdog, then the node's destructor hangs
  });
  EXPECT_TRUE(e.exited);
  EXPECT_EQ(e.status, 3) << "the status main decided, not the watchdog's own";
  EXPECT_LT(e.after_s, 2.0);
}

TEST(Shutdown, AnExceptionLeavingTheNodeScopeIsAnErrorStatus) {
  const Ended e = run_child([](auto trigger) {
    scara::dds::install_stop_signals();
    try {
      HangingNode node;
      scara::dds::ShutdownGuard shutdown;
      trigger();
      throw std::runtime_error("boom");
    } catch (const std::exception&) {
    }
  });
  EXPECT_TRUE(e.exited);
  EXPECT_EQ(e.status, 2);
  EXPECT_LT(e.after_s, 2.0);
}

TEST(Shutdown, AWatchdogArmedByAQuickExitChangesNothing) {
  const Ended e = run_child([](auto trigger) {
    scara::dds::install_stop_signals();
    {
      scara::dds::ShutdownGuard shutdown;
      trigger();
      shutdown.done(0);
    }
    // run_child's _exit(99): the process ends on its own, well inside the budget
  });
  EXPECT_TRUE(e.exited);
  EXPECT_EQ(e.status, 99);
}

}  // namespace
