"""CPU placement and scheduling of the deployment's processes (deploy/placement.yaml).

Each process is started with its CPU affinity and scheduling policy already set (in the child,
between fork and exec), so every thread it creates later, Fast DDS's receive and event threads
included, inherits both. A running controller is re-placed only when the plant changes its role
(move()). Run as a program it prints one role's placement, for tools that start processes
themselves (deploy/watch, the interop tests):

    deploy/placement [--file F] --clock realtime --role plant    ->  "1 50" (CPUs, FIFO priority)

or "none" when the placement does not apply here (no such CPU, or SCHED_FIFO not permitted).

Why (measured, docs/benchmarks.md "What costs the time"): on this 2-CPU virtual machine a thread
woken on the *other* CPU costs tens of microseconds when that CPU sleeps, while a thread woken on
the *same* CPU runs as soon as the waker blocks. The loop's critical path is a strict hand-off
(plant writes state -> controller answers -> plant applies), so plant and controller share one
CPU under SCHED_FIFO, and the processes off the critical path (monitor, trajgen, standbys) get
the other one.

File format (YAML, read with PyYAML: block or flow style, comments anywhere; the keys and values
are strict, anything else is an error naming the file, the line, the key and the rule):

    <clock>:                              # lockstep or realtime
      <role>: {cpus: [N, ...], fifo_priority: P}
      plant: {cpus: [N], fifo_priority: P, wake_early_us: U, keep_awake: B}
          # optional U: sleep until U us before each release, then spin; optional B (true|false):
          # a SCHED_IDLE thread keeps the plant's CPU from going idle during the run

roles: plant, controller (the active one, and controllers swapped in), standby (--standby
reserves), trajgen, monitor. fifo_priority 0 keeps SCHED_OTHER; 1..99 is SCHED_FIFO.
"""
import ctypes
import os
import signal
import sys

from . import exit_codes
from . import yaml_files
ROLES = ("plant", "controller", "standby", "trajgen", "monitor")
CLOCKS = ("lockstep", "realtime")

ROLE_KEYS = ("cpus", "fifo_priority", "wake_early_us", "keep_awake")


class PlacementError(Exception):
    pass


def _integer(value, here, key, low, high):
    # type(), not isinstance(): bool is an int in Python, and YAML's `true` is not a priority
    if type(value) is not int:
        raise PlacementError(f"{here}: {key}: must be an integer, got {value!r}")
    if not low <= value <= high:
        raise PlacementError(f"{here}: {key}: must be in {low}..{high}, got {value}")
    return value


def load(path):
    """{clock: {role: (cpus tuple, fifo_priority)}, plus plant_wake_early_us / plant_keep_awake};
    raises PlacementError naming file, line, key and rule. Any YAML layout is accepted (block or
    flow style, comments), as the C++ loaders accept it; the keys and values are checked strictly."""
    try:
        document = yaml_files.load_file(path)
    except yaml_files.YamlFileError as error:
        raise PlacementError(str(error)) from None
    if document is None:
        return {}
    if not isinstance(document, dict):
        raise PlacementError(f"{path}: must be a mapping of clocks ({', '.join(CLOCKS)}) to roles")
    result = {}
    for clock, roles_node in document.items():
        line = yaml_files.where(path, document, clock)
        if clock not in CLOCKS:
            raise PlacementError(f"{line}: '{clock}': must be one of {', '.join(CLOCKS)}")
        if not isinstance(roles_node, dict):
            raise PlacementError(f"{line}: {clock}: must be a mapping of roles to "
                                 f"{{cpus: [N, ...], fifo_priority: P}}")
        roles = result[clock] = {}
        for role, spec in roles_node.items():
            key = f"{clock}.{role}"
            here = yaml_files.where(path, roles_node, role)
            if role not in ROLES:
                raise PlacementError(f"{here}: {key}: unknown role; must be one of {', '.join(ROLES)}")
            if not isinstance(spec, dict):
                raise PlacementError(f"{here}: {key}: expected {{cpus: [N, ...], fifo_priority: P}}, got {spec!r}")
            unknown = [k for k in spec if k not in ROLE_KEYS]
            if unknown:
                raise PlacementError(f"{here}: {key}.{unknown[0]}: unknown key; must be one of {', '.join(ROLE_KEYS)}")
            for required in ("cpus", "fifo_priority"):
                if required not in spec:
                    raise PlacementError(f"{here}: {key}.{required}: missing")
            cpus = spec["cpus"]
            if not isinstance(cpus, list):
                raise PlacementError(f"{here}: {key}.cpus: must be a list of CPU numbers, got {cpus!r}")
            for item in cpus:
                if type(item) is not int or item < 0:
                    raise PlacementError(f"{here}: {key}.cpus: '{item}' is not a CPU number (0, 1, ...)")
            if not cpus:
                raise PlacementError(f"{here}: {key}.cpus: must name at least one CPU")
            priority = _integer(spec["fifo_priority"], here, f"{key}.fifo_priority", 0, 99)
            roles[role] = (tuple(cpus), priority)
            early, awake = 0, False
            if "wake_early_us" in spec:
                if role != "plant":
                    raise PlacementError(f"{here}: {key}.wake_early_us: only the plant has a release to wake for")
                early = _integer(spec["wake_early_us"], here, f"{key}.wake_early_us", 0, 400)
            if "keep_awake" in spec:
                if role != "plant":
                    raise PlacementError(f"{here}: {key}.keep_awake: only the plant keeps its CPU awake")
                awake = spec["keep_awake"]
                if not isinstance(awake, bool):
                    raise PlacementError(f"{here}: {key}.keep_awake: must be true or false, got {awake!r}")
            if role == "plant":
                roles["plant_wake_early_us"] = early
                roles["plant_keep_awake"] = awake
    for clock, roles in result.items():
        roles.setdefault("plant_wake_early_us", 0)
        roles.setdefault("plant_keep_awake", False)
        missing = [r for r in ROLES if r not in roles]
        if missing:
            raise PlacementError(f"{path}: {clock}: no placement for {', '.join(missing)}")
    return result


def fifo_permitted():
    """Whether this process may use SCHED_FIFO (tried in a throw-away child)."""
    pid = os.fork()
    if pid == 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
            os._exit(0)
        except OSError:
            os._exit(1)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status) == 0


def resolve(path, clock, prog="deploy/launch"):
    """The placement to apply for `clock`, or None; says on stderr what it decided and why. A bad
    file is refused (exit 2) naming file, line, key and rule."""
    if path is None:
        return None
    try:
        table = load(path)
    except PlacementError as error:
        exit_codes.refuse(prog, f"--placement: {error}")
    if clock not in table:
        return None
    roles = table[clock]
    available = os.sched_getaffinity(0)
    wanted = {cpu for role in ROLES for cpu in roles[role][0]}
    if not wanted <= available:
        print(f"deploy/launch: placement {path} ({clock}) names CPUs {sorted(wanted - available)} that this "
              f"process may not use (allowed: {sorted(available)}); running without placement",
              file=sys.stderr, flush=True)
        return None
    if any(roles[role][1] > 0 for role in ROLES) and not fifo_permitted():
        print(f"deploy/launch: placement {path} ({clock}): SCHED_FIFO not permitted here (needs root or "
              f"CAP_SYS_NICE / RLIMIT_RTPRIO); CPUs are applied, scheduling stays SCHED_OTHER",
              file=sys.stderr, flush=True)
        roles = {role: (value if role not in ROLES else (value[0], 0)) for role, value in roles.items()}
    return roles


def move(pid, roles, from_role, to_role):
    """Re-places a running process, every thread of it, from `from_role`'s placement to `to_role`'s
    (a standby the plant made active, or the active it demoted): its CPUs become the new role's,
    and each SCHED_FIFO thread at or below the old role's priority moves by the difference of the
    two priorities, so Fast DDS's sender threads stay one below the rest
    (scara/dds/sender_threads.hpp); a thread above it (the shutdown watchdog) keeps its own. Returns a
    line for the log, or None when the two roles are placed alike or the process is gone."""
    if roles is None:
        return None
    (from_cpus, from_priority), (to_cpus, to_priority) = roles[from_role][:2], roles[to_role][:2]
    if tuple(from_cpus) == tuple(to_cpus) and from_priority == to_priority:
        return None
    try:
        tids = [int(t) for t in os.listdir(f"/proc/{pid}/task")]
    except OSError:
        return None
    for tid in tids:
        try:
            os.sched_setaffinity(tid, to_cpus)
            priority = os.sched_getparam(tid).sched_priority
            if to_priority > 0 and os.sched_getscheduler(tid) == os.SCHED_FIFO and priority <= from_priority:
                os.sched_setscheduler(tid, os.SCHED_FIFO,
                                      os.sched_param(max(1, priority - from_priority + to_priority)))
        except (ProcessLookupError, PermissionError):
            continue  # a thread that ended meanwhile
    return (f"CPU {'+'.join(map(str, to_cpus))}" + (f" FIFO {to_priority}" if to_priority else "")
            + f" (as {from_role}: CPU {'+'.join(map(str, from_cpus))}"
            + (f" FIFO {from_priority}" if from_priority else "") + ")")


def describe(roles):
    text = ", ".join(f"{role} CPU {'+'.join(map(str, roles[role][0]))}"
                     + (f" FIFO {roles[role][1]}" if roles[role][1] else "") for role in ROLES)
    early = roles.get("plant_wake_early_us", 0)
    return (text + (f"; plant wakes {early} us early and spins to each release" if early else "")
            + ("; the plant keeps its CPU awake (SCHED_IDLE spinner)" if roles.get("plant_keep_awake") else ""))


_PR_SET_PDEATHSIG = 1


def die_with_parent():
    """In a child before exec: the kernel sends it SIGTERM when the process that started it dies,
    even by SIGKILL, so no node outlives a killed launcher (a SCHED_FIFO orphan would hold its CPU)."""
    ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)


def preexec(roles, role):
    """A preexec_fn for subprocess.Popen: ties the child's life to the launcher's and sets its
    affinity and policy before exec."""
    if roles is None:
        return die_with_parent

    def apply():
        die_with_parent()
        apply_to_self(roles, role)

    return apply


def apply_to_self(roles, role):
    """Places the calling process (before it execs a node, as deploy/watch does): affinity and policy
    of `role`, without tying its life to a launcher. No-op when `roles` is None."""
    if roles is None:
        return
    cpus, priority = roles[role][:2]
    os.sched_setaffinity(0, cpus)
    if priority > 0:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))


def taskset_prefix(clock, role, placement_file=None):
    """argv prefix that runs a helper program (a browser watching the dashboard, in tests/dashboard and
    bench/dashboard) on `role`'s CPUs of the placement file, at SCHED_OTHER; [] with no placement."""
    placement_file = placement_file or os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                    "placement.yaml")
    roles = resolve(placement_file, clock)
    return [] if roles is None else ["taskset", "-c", ",".join(map(str, roles[role][0]))]


def main():
    import argparse
    parser = argparse.ArgumentParser(prog="deploy/placement", description="Print one role's placement.")
    parser.add_argument("--file", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                       "placement.yaml"))
    parser.add_argument("--clock", required=True, choices=["realtime", "lockstep"])
    parser.add_argument("--role", required=True, choices=list(ROLES))
    args = parser.parse_args()
    roles = resolve(args.file, args.clock, prog="deploy/placement")
    if roles is None:
        print("none")
    else:
        cpus, priority = roles[args.role][:2]
        print(f"{','.join(map(str, cpus))} {priority}")


