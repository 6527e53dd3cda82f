"""scara_deploy: the Python side of the deployment (deploy/launch, node, swap, sweep, tune, studies,
watch, netns, shm-clean). Every decision is a pure function tested in tests/launcher; the I/O is in few places.

Modules:
  launch_options       deploy/launch's command line, checked before anything starts
  launch_commands      each node's argv, the start plan, the controller ids
  multiprocess_launch  a multi-process run: security, hosts, start, supervise, teardown
  supervision          the running processes: starting, watching, swap requests, placement
  swap_machine         deploy/swap's requests and the scripted swaps, as a state machine
  teardown             the stop order, the codes that count, the launcher's record (launch.json)
  run_summary          the lines a run ends with, from its report.json
  exit_codes           the launcher's exit codes and its refusals
  json_files           small JSON files: read, atomic write, the status files
  yaml_files           the YAML reader with file/line errors
  dds_config           deploy/dds/topics.yaml, checked
  placement            deploy/placement.yaml: CPUs and priorities
  hosts                --hosts files
  netns                network namespaces for multi-host runs
  preflight            checks before a run (binaries, domains)
  shm_segments         Fast DDS data-sharing segments left in /dev/shm (deploy/shm-clean)
  control_laws         the law registry as the binaries print it
  study_runs           one in-process run of a study: its scenario, argv and check (sweep, tune)
  study_cluster        where a study's runs execute: Dask LocalCluster, --scheduler, or threads

Scripts in deploy/ import it as `from scara_deploy import ...` (their own folder is on sys.path);
tests and bench put deploy/ on sys.path once.
"""
