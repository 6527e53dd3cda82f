"""deploy/launch's commands: pure functions from the parsed options to argv lists (no files read,
no process started), so that tests/launcher can check every command line without DDS.

  check_command    scara_inproc --check with the run's options: validates before anything starts
  inproc_command   scara_inproc for --inproc
  NodeCommands     the four node kinds of the multi-process deployment (docs/deployment.md)
  start_plan       which processes the deployment starts, in which order, with which role
"""
import os
from dataclasses import dataclass, field

NODES = ("monitor", "trajgen", "controller", "plant")
# The start plan's roles (StartSpec.role, deploy/placement.yaml, hosts files) and the node each runs.
ROLE_NODE = {"plant": "plant", "controller": "controller", "standby": "controller", "trajgen": "trajgen",
             "monitor": "monitor"}


def per_role(per_node):
    """{role: value} from {node: value}: every role gets its node's (both controller roles the
    controller's)."""
    return {role: per_node[node] for role, node in ROLE_NODE.items()}


class PlanError(Exception):
    """The options ask for something the configuration cannot give (e.g. more controllers than ids)."""


def scenario_file(name, repo):
    """--scenario NAME → deploy/scenarios/NAME.yaml; a value with '/' or ending in .yaml is a path
    (as scara::resolve_scenario_path reads it). Absolute: the nodes run in the repository."""
    if "/" in name or name.endswith(".yaml"):
        return os.path.abspath(name)
    return os.path.join(repo, "deploy", "scenarios", name + ".yaml")


def node_binary(build_dir, node):
    return os.path.join(build_dir, "components", "nodes", node, "scara_" + node)


def cyclone_controller_binary(build_dir):
    return os.path.join(build_dir, "components", "nodes", "cyclone_controller", "scara_cyclone_controller")


def inproc_binary(build_dir):
    return os.path.join(build_dir, "components", "inproc", "scara_inproc")


def scenario_overrides(args):
    """Every --set, and --failover-after as the scenario value it is: the same in every node."""
    result = []
    for override in args.set:
        result += ["--set", override]
    if getattr(args, "failover_after", None) is not None:
        result += ["--set", f"loop.failover_after_periods={args.failover_after}"]
    return result


def fault_options(args):
    result = []
    for spec in args.fault:
        result += ["--fault", spec]
    return result


def _run_options(args, scenario_options):
    """The options scara_inproc takes for a run and for its check alike."""
    command = [*scenario_options, "--controller", args.controller, "--trajectory", str(args.trajectory),
               "--disturbance", args.disturbance]
    if args.duration is not None:
        command += ["--duration", repr(args.duration)]
    command += scenario_overrides(args)
    for kind in args.standby:
        command += ["--standby", kind]
    for swap in args.swap_at:
        command += ["--swap-at", swap]
    if args.settle is not None:
        command += ["--settle", str(args.settle)]
    return command + fault_options(args)


def inproc_scenario_options(args, repo):
    return ["--scenario", args.scenario, "--scenario-dir", os.path.join(repo, "deploy", "scenarios")]


def inproc_command(exe, args, repo, out):
    return [exe, *_run_options(args, inproc_scenario_options(args, repo)), "--out", out]


def check_command(exe, args, repo, scenario_path=None):
    """scara_inproc --check with the options of the run. `scenario_path`: the file the
    multi-process nodes will load (the inproc run resolves the name itself, so does its check)."""
    scenario = (["--scenario", scenario_path] if scenario_path is not None
                else inproc_scenario_options(args, repo))
    return [exe, "--check", *_run_options(args, scenario)]


def wall_budget_s(duration_s, discovery_timeout_s):
    """Wall-clock seconds the launcher gives a multi-process run before it stops the plant: the run's
    real simulated duration (the scenario's or --duration, as scara_inproc --check resolved it)
    three times over (lockstep runs faster than real time, realtime at it; a loaded machine gets
    the margin), plus discovery and a minute."""
    return discovery_timeout_s + 3.0 * duration_s + 60.0


def default_out(args, repo):
    if args.inproc:
        return os.path.join(repo, "runs", f"inproc-{args.controller}-{args.trajectory}")
    return os.path.join(repo, "runs", f"dds-{args.clock}-{args.controller}-{args.trajectory}")


@dataclass
class StartSpec:
    """One process of the deployment: its log name, argv, placement role and controller identity."""
    name: str
    command: list
    role: str
    kind: str = None
    controller_id: int = None


@dataclass
class Deployment:
    """What the launcher needs to know about the run besides the options."""
    build_dir: str
    scenario: str          # the scenario file every node loads
    topics: str            # --dds-config
    domain: int
    ids: list              # loop.accepted_controller_ids, in order
    out: str
    plant_status: str      # the plant's live status file
    roles: dict = None     # the placement for the clock (placement.resolve), or None
    scripted: list = field(default_factory=list)
    hosts: object = None   # --hosts: the hosts file (deploy/scara_deploy/hosts.py), or None: everything here
    launch_record: str = None  # launch.json, when a launcher writes one the monitor waits for (deploy/launch)


def initial_controllers(args):
    """The kinds started at launch: the active (id ids[0]) and the standbys, in order."""
    return [args.controller] + list(args.standby)


def swaps_of(checked):
    """--swap-at as scara_inproc --check parsed it: [(T seconds, KIND)] in command-line order."""
    return [(swap["at_s"], swap["kind"]) for swap in checked.get("swaps", [])]


def scripted_swaps(args, ids):
    """--swap-at as the plant's and the controllers' schedule: the ids after the initial ones, in
    command-line order (as scara_inproc numbers them); `args.swaps` is swaps_of(the check).
    Scripted swaps are periods, not wall-clock moments (loop/swap_schedule.hpp): their controllers start with the others and answer from
    period round(T / T_s); the plant requests the promotion `settle` periods later, so the swap
    happens at the same period in every clock."""
    initial = initial_controllers(args)
    if len(initial) + len(args.swaps) > len(ids):
        raise PlanError(f"{len(initial) + len(args.swaps)} controllers (with --standby and --swap-at) but only "
                        f"{len(ids)} accepted ids")
    return [{"at": t, "to": kind, "to_id": ids[len(initial) + i], "settle": args.settle, "source": "--swap-at"}
            for i, (t, kind) in enumerate(args.swaps)]


class NodeCommands:
    """The argv of each node of one deployment."""

    def __init__(self, args, deployment):
        self.args, self.d = args, deployment
        self.common = ["--scenario", deployment.scenario, "--dds-config", deployment.topics,
                       "--domain", str(deployment.domain)]
        self.discovery = ["--discovery-timeout", repr(args.discovery_timeout)]
        self.overrides = scenario_overrides(args)  # every node loads the same scenario
        self.faults = fault_options(args)  # every node knows the schedule; each applies what concerns it

    def binary(self, node):
        return node_binary(self.d.build_dir, node)

    def controller(self, kind, controller_id, promote_after=0, join_at=None):
        a = self.args
        if a.controller_vendor == "cyclone" and (controller_id == self.d.ids[0] or join_at is not None):
            command = self.cyclone_controller(kind, controller_id)
        else:
            command = [self.binary("controller"), *self.common, *self.discovery, "--kind", kind,
                       "--id", str(controller_id), "--clock", a.clock, "--disturbance", a.disturbance,
                       *self.overrides, *self.faults]
        if promote_after > 0:
            command += ["--promote-after", str(promote_after)]
        if join_at is not None:
            command += ["--join-at", repr(join_at)]
        return command

    def cyclone_controller(self, kind, controller_id):
        """scara_cyclone_controller, the active or a --swap-at controller (the same runner core as
        scara_controller, so the same --fault and --join-at): it waits for the plant's command
        reader, the only one (no clock option: it answers every state, docs/interop.md)."""
        a = self.args
        return [cyclone_controller_binary(self.d.build_dir), *self.common, *self.discovery, "--kind", kind,
                "--id", str(controller_id), "--role", "active", "--expect-command-readers", "1",
                "--disturbance", a.disturbance, *self.overrides, *self.faults]

    def monitor(self):
        a = self.args
        command = [self.binary("monitor"), *self.common, "--out", self.d.out, "--controller", a.controller,
                   "--trajectory", str(a.trajectory), "--clock", a.clock, "--disturbance", a.disturbance,
                   *(["--launch-record", self.d.launch_record] if self.d.launch_record else []), *self.overrides]
        if a.duration is not None:
            command += ["--duration", repr(a.duration)]  # its live view's period count
        return command

    def monitor_stand_in(self):
        """scara_monitor --stand-in: report.json from the plant's status file when the monitor wrote none."""
        return [*self.monitor(), "--stand-in", self.d.plant_status]

    def trajgen(self):
        a = self.args
        return [self.binary("trajgen"), *self.common, *self.discovery, "--trajectory", str(a.trajectory),
                "--clock", a.clock, *self.overrides]

    def plant(self):
        a, d = self.args, self.d
        launched = len(initial_controllers(a))
        controllers = launched + len(d.scripted)
        readers = a.expect_state_readers if a.expect_state_readers is not None else 2 + controllers
        writers = a.expect_command_writers if a.expect_command_writers is not None else controllers
        command = [self.binary("plant"), *self.common, *self.discovery, "--clock", a.clock,
                   "--disturbance", a.disturbance, "--status-file", d.plant_status,
                   "--expect-state-readers", str(readers), "--expect-command-writers", str(writers),
                   "--active-controller", str(d.ids[0]),
                   "--launched-controllers", ",".join(str(i) for i in d.ids[:launched]), *self.overrides, *self.faults]
        for swap in d.scripted:
            command += ["--scheduled-swap", f"{swap['to_id']}:{swap['at']!r}:{swap['settle']}"]
        if a.duration is not None:
            command += ["--duration", repr(a.duration)]
        if a.deadline_fraction is not None:
            command += ["--deadline-fraction", repr(a.deadline_fraction)]
        if a.rt_priority is not None:
            command += ["--rt-priority", str(a.rt_priority)]
        if a.cpu is not None:
            command += ["--cpu", str(a.cpu)]
        roles = d.roles
        if roles is not None and a.clock == "realtime" and roles["plant_wake_early_us"] > 0:
            command += ["--wake-early-us", str(roles["plant_wake_early_us"])]
        if roles is not None and a.clock == "realtime" and roles["plant_keep_awake"]:
            command += ["--keep-cpu-awake"]
        return command


def start_plan(args, deployment):
    """Every process started at launch, in start order: monitor, trajgen, the active controller,
    the standbys, the scripted swaps' controllers, the plant last (it waits for all of them)."""
    commands = NodeCommands(args, deployment)
    ids = deployment.ids
    plan = [StartSpec("monitor", commands.monitor(), "monitor"),
            StartSpec("trajgen", commands.trajgen(), "trajgen")]
    for index, kind in enumerate(initial_controllers(args)):
        plan.append(StartSpec("controller" if index == 0 else f"controller-{ids[index]}",
                              commands.controller(kind, ids[index]), "standby" if index > 0 else "controller",
                              kind, ids[index]))
    for swap in deployment.scripted:
        plan.append(StartSpec(f"controller-{swap['to_id']}",
                              commands.controller(swap["to"], swap["to_id"], join_at=swap["at"]), "standby",
                              swap["to"], swap["to_id"]))
    plan.append(StartSpec("plant", commands.plant(), "plant"))
    return plan
