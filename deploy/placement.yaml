# Where deploy/launch runs each process and with which scheduling (deploy/placement reads
# it; deploy/launch --placement FILE|none). Applied in the child before exec, so every thread a
# process creates (Fast DDS's receive threads included) inherits it.
#
# Realtime: plant and active controller share CPU 1 under SCHED_FIFO. The loop's critical path
# is a strict hand-off (state -> controller -> command -> plant); a thread woken on the same CPU
# runs as soon as the waker blocks, while waking a thread on the other, sleeping vCPU costs tens
# of microseconds here (measured: bench/run, docs/benchmarks.md "What costs the time").
# Standbys: CPU 0 at SCHED_FIFO 40 (above monitor and trajgen, below the loop). The placement
# follows the role, not the process: when the plant makes a standby active, deploy/launch moves
# it (every thread) to the controller's CPU and priority, and the demoted active to the
# standby's (placement.move). Under --secure, plant, active and standby on CPU 1 together left it
# no headroom (docs/dds.md): after a 300 ms stall the plant slipped again and again and the
# monitor lost samples.
# Monitor and trajgen: CPU 0, SCHED_FIFO 10 (issue 13). On CPU 1 at SCHED_OTHER they only ran when
# both FIFO processes (which spin before each release) let them, and under --secure every sample
# they receive costs a session-key derivation in Fast DDS 2.9.1 (AESGCMGMAC compute_sessionkey ->
# OpenSSL EVP_PKEY_new_mac_key, seen in gdb): starved, trajgen's references came late (the
# controllers could not answer: thousands of misses) and the monitor fell behind its writers'
# history for good. On CPU 0 they never wait for the loop; FIFO 10 keeps a SCHED_OTHER CPU hog
# (stress-ng --cpu 2, a build) from starving them, and stays below every loop process. The cost is
# a cross-CPU wake-up inside the plant's write() for their readers (docs/benchmarks.md).
# Trajgen at FIFO 20, one step above the monitor: its references are on the critical path (L
# periods ahead), the monitor's work is not, and two FIFO processes of equal priority on one CPU
# wait for each other to block. Seen once (LoadSecure.ForcedScheduleSlip... in a full suite run
# beside stress-ng --cpu 2): both controllers answered nothing for 86 periods while the plant ran
# on time, and it stopped safely. A secure monitor catching up at trajgen's priority is the one
# thing on CPU 0 that could hold back references that long; a likely cause, not a proven one.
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
  standby:    {cpus: [0], fifo_priority: 40}
  trajgen:    {cpus: [0], fifo_priority: 20}
  monitor:    {cpus: [0], fifo_priority: 10}
lockstep:
  plant:      {cpus: [1], fifo_priority: 0}
  controller: {cpus: [1], fifo_priority: 0}
  standby:    {cpus: [0], fifo_priority: 0}
  trajgen:    {cpus: [0], fifo_priority: 0}
  monitor:    {cpus: [0], fifo_priority: 0}
