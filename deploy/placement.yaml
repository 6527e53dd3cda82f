# Where deploy/launch runs each process and with which scheduling (deploy/lib/placement.py reads
# it; deploy/launch --placement FILE|none). Applied in the child before exec, so every thread a
# process creates (Fast DDS's receive threads included) inherits it.
#
# Realtime: plant and active controller share CPU 1 under SCHED_FIFO. The loop's critical path
# is a strict hand-off (state -> controller -> command -> plant); a thread woken on the same CPU
# runs as soon as the waker blocks, while waking a thread on the other, sleeping vCPU costs tens
# of microseconds here (measured: bench/run, docs/benchmarks.md "What costs the time"). The
# processes off the critical path (monitor, trajgen, standby reserves) run on the same CPU at a
# lower priority: they only get it when the loop waits, and every sample they receive is a local
# wake-up too. Measured: a reliable reader on the *other* CPU (as the monitor is) adds 20-40 us to
# a ping-pong round trip, because the writer pays a cross-CPU wake-up for it inside write().
# keep_awake (off by default): for the run, a SCHED_IDLE thread of the plant spins on CPU 1 so
# that the vCPU never halts; a halted vCPU takes tens of microseconds, sometimes milliseconds, to
# run a woken thread. Measured (bench/run, "What costs the time"): loop p50 ~30 us instead of
# ~50 us, p99 ~50-100 us instead of ~130-190 us, fewer misses. Off because it burns CPU 1's idle
# time for the whole run, which on a shared machine costs the other work more than the loop gains.
# (Its first runs lost the monitor's first ~80 periods: the reference writer's data-sharing
# history loss, see deploy/dds/fastdds_profiles.xml.)
# A machine without CPU 1, or without the right to use SCHED_FIFO, runs unplaced (the launcher
# says so).
#
# Lockstep: plant and controller share CPU 1, monitor and trajgen get CPU 0, all SCHED_OTHER.
# A lockstep loop has no idle time, so the monitor (which records every period and holds the
# plant back through its flow-control window) needs a CPU of its own, while the hand-off between
# plant and controller stays on one CPU. No SCHED_FIFO here: a loop that never sleeps would hold
# its CPU at FIFO priority, and two FIFO processes of equal priority on one CPU cannot preempt
# each other: any busy-wait in either (seen once under strace with DDS Security) would starve the
# other for good. Measured (bench/run): ~7x real time against ~5x unplaced.
realtime:
  plant:      {cpus: [1], fifo_priority: 50, wake_early_us: 100, keep_awake: false}
  controller: {cpus: [1], fifo_priority: 50}
  standby:    {cpus: [1], fifo_priority: 40}
  trajgen:    {cpus: [1], fifo_priority: 0}
  monitor:    {cpus: [1], fifo_priority: 0}
lockstep:
  plant:      {cpus: [1], fifo_priority: 0}
  controller: {cpus: [1], fifo_priority: 0}
  standby:    {cpus: [0], fifo_priority: 0}
  trajgen:    {cpus: [0], fifo_priority: 0}
  monitor:    {cpus: [0], fifo_priority: 0}
