# Topic names, the QoS profile of each endpoint (deploy/dds/fastdds_profiles.xml) and the default
# DDS domain of the distributed loop. Read by every node (scara::dds::load_dds_config); no node
# has a topic name, a QoS or a domain id of its own. docs/dds.md.
domain_id: 42                      # default; --domain N overrides (each test uses its own)
participant_profile: scara_participant
topics:
  reference:                       # scara_trajgen -> controller, monitor
    name: scara/joint_reference
    writer_profile: reference_writer
    reader_profile: reference_reader
  state:                           # scara_plant -> controllers only: the critical path (state k -> command k)
    name: scara/joint_state
    writer_profile: state_writer
    reader_profile: state_reader
    realtime_reader_profile: state_reader_best_effort  # realtime clock: BEST_EFFORT on the critical path
    lockstep_reader_profile: state_reader_best_effort  # lockstep: BEST_EFFORT too; the plant re-sends a state until answered
  observed_state:                  # scara_plant -> trajgen, monitor, dashboard feed: state k again, written once
    name: scara/joint_state_observed  # period k closed, so that no observer wakes on the critical path (docs/dds.md)
    writer_profile: state_writer
    reader_profile: state_reader
    realtime_reader_profile: state_reader_best_effort
    lockstep_reader_profile: state_reader_best_effort  # the plant's re-send writes the newest copy again too
  command:                         # controller -> scara_plant (the monitor reads what was applied: decision)
    name: scara/torque_command
    writer_profile: command_writer
    reader_profile: command_reader
    realtime_reader_profile: command_reader_realtime   # realtime clock: BEST_EFFORT on the critical path
  controller_status:               # controller -> monitor
    name: scara/controller_status
    writer_profile: status_writer
    reader_profile: status_reader
  metrics:                         # scara_plant -> monitor (final_report carries the run figures)
    name: scara/metrics
    writer_profile: status_writer
    reader_profile: status_reader
  monitor_status:                  # scara_monitor -> scara_plant (lockstep flow control)
    name: scara/monitor_status
    writer_profile: status_writer
    reader_profile: status_reader
  promotion:                       # a standby controller (or a tool) -> scara_plant (hot swap)
    name: scara/promotion_request
    writer_profile: status_writer
    reader_profile: status_reader
  arbitration:                     # scara_plant -> monitor, anyone (active controller changes)
    name: scara/arbitration
    writer_profile: status_writer
    reader_profile: status_reader
  decision:                        # scara_plant -> monitor (per period: whose answer was applied, and how)
    name: scara/loop_decision
    writer_profile: state_writer
    reader_profile: state_reader
monitor_reader_profile: monitor_reader   # the monitor's readers of the loop topics
watch_reader_profile: monitor_watch_reader  # a watcher's (scara_monitor --watch) readers: nothing replayed to it
dashboard_reader_profile: dashboard_reader   # scara_dashboard_feed's loop readers: best effort, nothing replayed (docs/dashboard.md)
loop:
  reference_lookahead: 32          # trajgen keeps references k .. k+L-1 published ahead of state k
  lockstep_monitor_window: 128     # lockstep: the plant runs at most this many periods ahead of the monitor
  accepted_controller_ids: [1, 2, 3, 4, 5, 6, 7, 8]  # the plant arbitrates between these ids only (docs/deployment.md)
  # failover, standby eligibility, the torque bound and the command-loss policy are the scenario's
  # `loop:` section (deploy/scenarios/*.yaml): the same in every mode, in-process included.
