#pragma once
// Fast DDS 2.9.1's flow-controller sender threads run below every other thread of a real-time
// node (docs/dds.md "Sender threads below the loop").
//
// Why: FlowControllerImpl::run (the thread that sends repairs, late joiners' history and
// discovery) retries at once, without sleeping, when a queued sample's writer is locked by another
// thread (`if (!writer->getMutex().try_lock()) break;`, then round the loop again). A thread
// inherits its creator's scheduling, and deploy/placement.yaml starts each node under SCHED_FIFO
// on one CPU, so that sender thread had the priority of the thread holding the writer. Two
// threads of equal FIFO priority on one CPU never preempt each other: the holder, woken for the
// flow controller's own mutex, waits behind the spinner for ever. Seen here in secure realtime
// runs (2 of 8, 9 s each, deploy/launch --secure): a controller spun at 100 % of CPU 1 for 10
// minutes; the plant on the same CPU never ran again, not even to die from SIGKILL.
//
// What: this module defines pthread_create for the executable (the dynamic linker resolves the
// libraries' calls to it first). When the new thread is a std::thread whose state is a
// FlowControllerImpl member call (its vtable's symbol names it; Fast DDS exports these
// template instances) and its creator runs under SCHED_FIFO or SCHED_RR at priority P, the new
// thread gets SCHED_FIFO priority sender_thread_priority(P) = P - 1 (at least 1): one below every
// other thread of its process, so any holder preempts a spinning sender at once, and still above
// every lower process (the plant's sender outranks the standby, the monitor and any SCHED_OTHER
// hog), so repairs to the monitor are not starved. (FIFO 1 was tried first: under --secure the
// plant's repairs then waited behind everything on its CPU and the monitor lost samples.)
// Every other thread is created exactly as asked.

#include <algorithm>

namespace scara::dds {

/// The SCHED_FIFO priority a sender thread gets when its creator runs at real-time priority
/// `creator_priority`: one below it, never below 1.
constexpr int sender_thread_priority(int creator_priority) noexcept {
  return std::max(1, creator_priority - 1);
}

/// How many sender threads this process has started below their creator so far.
int demoted_sender_threads() noexcept;

/// How many sender threads this process has seen created (demoted or not: a SCHED_OTHER creator
/// keeps them as they are).
int seen_sender_threads() noexcept;

}  // namespace scara::dds
