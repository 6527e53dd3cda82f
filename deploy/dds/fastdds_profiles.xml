<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 profiles of the distributed SCARA loop, loaded through FASTRTPS_DEFAULT_PROFILES_FILE
  (deploy/launch sets it; every node refuses to start without it). docs/dds.md explains each choice.
  Which topic uses which profile is in deploy/dds/topics.yaml.

  Loopback only: every packet stays on 127.0.0.1. The builtin transports (UDPv4 on every interface
  with multicast discovery to 239.255.0.1, and the shared-memory transport) are switched off; the
  participant gets exactly one UDPv4 transport whitelisted to 127.0.0.1. The loop's samples between
  local processes still go through shared memory, by data sharing (below), not by the SHM
  transport: see the comment at scara_participant for why the SHM transport is gone. Discovery is
  unicast to 127.0.0.1 (initial peers), with no multicast locator at all. DdsLoop.EveryPacketStaysOnLoopback (tests/dds/dds_loop_test.cpp) proves it
  under strace, SecureLoopStaysOnLoopback (tests/security/security_test.cpp) for the secure profiles.

  Data-sharing delivery (Fast DDS turns it on by itself, AUTO, between local endpoints of these
  plain, bounded types) is OFF on the reference writer only. With it on, a reader that matched a
  moment after trajgen had written its lookahead batch (references 0..L-1, written before the
  loop starts) did not get that history: the monitor lost references 0..31 and its trace started
  ~80 periods late in realtime runs with keep_awake (deploy/placement.yaml) and with access-only
  security. The reference topic is off the critical path (published L periods ahead), so OFF costs
  nothing there; OFF on every endpoint doubled the loop's p50 (data sharing carries the state and
  the command).

  Loop endpoints use historyMemoryPolicy PREALLOCATED: every wire type is @final and fixed-size,
  so the histories are allocated once at creation and write/take never allocate on the loop.

  No DEADLINE QoS anywhere: at 1-2 ms periods Fast DDS 2.9.1 reports spurious misses and it breaks
  EXCLUSIVE ownership. Deadline misses are counted by the plant against its own clock instead.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Discovery, references, status and every reliability message: UDP on the loopback
           interface only. -->
      <transport_descriptor>
        <transport_id>scara_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- Unicast discovery announces to the well-known ports of participant ids 0..N-1 on
             127.0.0.1; the default N = 4 is too few once standbys and swapped-in controllers join
             (monitor, trajgen, plant and up to 8 controllers + tools): a participant with id >= 4
             was never announced to, and a controller joining late did not match the plant
             (measured: no match within 7 s). 16 covers the deployment (docs/deployment.md). -->
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- The only participant profile; also the default so that nothing can fall back to the
         builtin (multicast) QoS. -->
    <participant profile_name="scara_participant" is_default_profile="true">
      <rtps>
        <name>scara</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- No shared-memory transport (issue 13). In Fast DDS 2.9.1 it couples every sender to
             every receiver's port: a receiving process that dies or stops leaves its port's ring
             buffer holding the senders' buffers (a cell is freed only when every registered
             listener has popped it, and a dead listener that was not waiting at the moment of death
             is never detected by the port watchdog), and a process killed inside the port's
             interprocess mutex makes every sender wait for boost's 1 s lock timeout, twice (push,
             then the port's regeneration). That is the pattern of trajgen's references stopping
             for 0.7-2 s after a controller's SIGKILL or SIGSTOP (about one suite run in five).
             The loop's critical path never used it: state, command and decision go by data
             sharing; measured with and without it (docs/dds.md, "Shared memory"): the same p50. -->
        <userTransports>
          <transport_id>scara_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- A participant announces itself every 0.5 s instead of every 3 s (the lease stays the
               default 20 s). A participant started while the others run (a restarted monitor, a
               swapped-in controller, a watcher) often matched trajgen's reference writer only at
               one of these periodic announcements, not at its initial ones: a monitor restarted
               after a SIGKILL, 8 restarts each, got its first reference 0-3.0 s after its first
               state with 3 s, 0-0.46 s with 0.5 s (docs/dds.md "Joining a running loop"; CI at
               stop 22: the restarted monitor of the 4 s run got none in the 2.4 s left). -->
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- Discovery traffic is received on 127.0.0.1 only (no multicast locator). -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Unicast discovery: announce to the well-known ports of 127.0.0.1. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!--
      Loop topics (state, command, reference): RELIABLE so a lost packet is repaired instead of
      silently costing a period (on loopback repairs are rare and cheap); KEEP_LAST so a slow
      reader can never make the writer block or grow memory. The writer depth (256) is what a
      reader may fall behind before it loses samples: the controller only needs the newest, but
      the monitor records every period, and a lockstep loop runs at ~5-10 periods per ms, so a
      depth of 8 lost samples to the monitor on a busy 2-core machine (measured). 256 samples of
      ~100 bytes are preallocated once; the cost is memory, not latency. Deeper histories were
      tried for issue 13 and taken back (docs/dds.md, "Not done / known limits"). TRANSIENT_LOCAL so a reader that matches a few microseconds
      after the first write (discovery is asymmetric) still gets sample 0 instead of stalling the
      lockstep loop. SYNCHRONOUS publish mode: write() hands the sample to the transport in the
      caller's thread, no hand-off to an asynchronous sender thread (lower latency).
    -->
    <data_writer profile_name="state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- Heartbeat every 20 ms instead of 3 s: a sample dropped on the way (e.g. a full socket
           buffer) is repaired while it is still in the writer's history. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>
    <!-- The controller only ever answers the newest state. -->
    <data_reader profile_name="state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!--
      Realtime clock only (topics.yaml realtime_reader_profile): the two readers on the loop's
      critical path, the controller's state reader and the plant's command reader, are BEST_EFFORT.
      Their writers stay RELIABLE, so the monitor's reliable readers still get every sample; only
      these two readers drop the reliability protocol. Measured (bench/run, docs/benchmarks.md):
      a reliable reader adds ~35 us to every state -> command round trip on this machine, a third
      of the loop latency. Nothing is lost that the realtime loop could use: a state or command
      that arrives late or not at all is a deadline miss either way, counted by the plant and
      placed in time by the monitor. VOLATILE: a best-effort reader gets no history.
      Lockstep (topics.yaml lockstep_reader_profile) uses state_reader_best_effort too, for the
      controller's and trajgen's state readers: no per-sample data-sharing ACKNACK into the plant.
      A state that a reader misses (its side of the match completed after the write) is re-sent
      by the plant until every expected answer is in (loop/lockstep_resend.hpp). The plant's
      command reader stays reliable in lockstep (command_reader).
    -->
    <data_reader profile_name="state_reader_best_effort">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
    <data_reader profile_name="command_reader_realtime">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>SHARED</kind></ownership>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!--
      Commands. SHARED ownership today: the plant itself filters by controller id and sequence.
      Hot swap / failover later: switch both ends to <ownership><kind>EXCLUSIVE</kind></ownership>
      and give each controller writer an <ownershipStrength>; the strongest live writer wins and
      set_qos(ownership_strength) moves ownership at the next sample (measured on 2.9.1, provided
      DEADLINE stays off). Depth 8 on the reader: a rogue or a second controller may add a few
      samples per period and none must push the valid answer out before the listener takes it.
    -->
    <data_writer profile_name="command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>SHARED</kind></ownership>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- Heartbeat every 20 ms instead of 3 s: a sample dropped on the way (e.g. a full socket
           buffer) is repaired while it is still in the writer's history. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="command_reader">
      <!-- 256, not 8: the topic is keyless and SHARED, so every writer's samples share one
           KEEP_LAST history; a rogue flooding commands (tests/dds/rogue_commander.cpp) at several kHz
           pushed the legitimate command out of a depth of 8 before the listener took it, and a
           lockstep plant then waited for it forever (seen in CI as a watchdog stop at period 32). -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>SHARED</kind></ownership>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!--
      References are published ahead of the loop (trajgen keeps a lookahead of L periods), so the
      depth must cover the lookahead for late joiners: 256 on the writer, 64 on the reader > L = 32.
    -->
    <data_writer profile_name="reference_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- Heartbeat every 20 ms instead of 3 s: a sample dropped on the way (e.g. a full socket
           buffer) is repaired while it is still in the writer's history. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="reference_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!--
      Status and metrics: low rate, RELIABLE + TRANSIENT_LOCAL so the monitor gets the plant's
      final report even if it matched late; depth 4 (only the latest matters).
    -->
    <data_writer profile_name="status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!--
      The monitor must see every sample of the loop topics (its trace has one row per period and
      it counts sequence gaps): a deep reader history so that a burst never overwrites a sample
      before its listener takes it. Losses beyond that are counted as lost_samples, not hidden.
    -->
    <data_reader profile_name="monitor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      </topic>
      <qos>
        <!-- Data sharing stays on (AUTO) for the monitor's readers. With it OFF (samples over the
             SHM transport, since removed) a SIGSTOPped monitor made the realtime plant's reliable
             writers stall (the stopped listener held the plant's buffers, see scara_participant):
             FaultCampaign.SigstopMonitorBeyondTheHistory... froze the plant at ~70 periods after the
             stop in 2 of 2 suite runs (exit 8 from the shutdown guard); with data sharing on it passed
             2 of 2, the lapped monitor counting and locating what it lost (the monitor no longer
             waits on a lost row, which was the deafness seen in issue 13). -->
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
    <!--
      A watcher (scara_monitor in watch mode, deploy/watch) joins a running loop: VOLATILE, so that no
      writer replays its history to it. A TRANSIENT_LOCAL watcher had trajgen replay its reference
      history over the (since removed) shared-memory transport in the loop's time, and the deployment's own monitor
      lost a reference (DdsMonitor.WatcherAttachesLateAndSaysWhereItStarts, once).
    -->
    <data_reader profile_name="monitor_watch_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
    <!-- scara_dashboard_feed's readers of state, reference and decision (docs/dashboard.md): BEST_EFFORT
         and VOLATILE, so the live view sends no ACKNACK into the plant and is never replayed to; a
         sample it misses is shown as missing in its bucket, never waited for. -->
    <data_reader profile_name="dashboard_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
