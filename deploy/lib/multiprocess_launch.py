"""The multi-process deployment over Fast DDS (docs/dds.md, docs/deployment.md), called by
deploy/launch without --inproc.

Starts scara_monitor, scara_trajgen, one or more scara_controller processes and scara_plant, each
in its own process group with its own log file in --out, with FASTRTPS_DEFAULT_PROFILES_FILE set to
the loopback-only profiles of deploy/dds/. The nodes wait for each other (the plant starts period 0
only once every controller, trajgen and the monitor are matched), the plant runs for --duration
simulated seconds and publishes its final figures, the monitor writes report.json and trace.csv and
exits, and the controllers and trajgen are then stopped with SIGTERM by their own process group.
Nothing is ever stopped by name.

While the loop runs the launcher supervises: it prints a status line once a second (sim time,
active controller, misses, tracking error: from the DDS-free status files live_plant.json and
live_monitor.json that the plant and the monitor rewrite), reports a process that ends on its own
at once with its exit status, and carries out hot swaps (scripted with --swap-at T:KIND, or asked
for by deploy/swap through DIR/swap-requests/). On Ctrl-C or SIGTERM it stops every child (the
plant first, so that it publishes its final figures) and still writes report.json. The plant's
arbitration record (swaps, failovers) is merged into report.json under "arbitration".
Exit status: 0 when every process ended well, 1 otherwise (a controller that died counts, even if a
standby took over).

Options beyond deploy/launch's common ones (given after them, they arrive here in `rest`):
  --clock lockstep|realtime     (default lockstep)
  --domain N                    DDS domain id (default: domain_id of deploy/dds/topics.yaml)
  --standby KIND                start a standby controller of KIND (a registered law) too (repeatable)
  --swap-at T:KIND              a controller of KIND joins at period round(T / T_s) and takes over --settle
                                periods later, at the same period in every clock (repeatable)
  --settle N                    a swapped-in standby answers N states before it asks for promotion (1000)
  --fault SPEC                  inject a fault by period (repeatable): silent:ID@P+N, nan:ID@P+N,
                                drop-state@P+N, drop-reference@P+N (docs/loop-decisions.md); every
                                node gets the schedule, in lockstep the run equals --inproc's
  --failover-after N            the plant promotes a standby after N unanswered periods: the same as
                                --set loop.failover_after_periods=N (default: the scenario's, 5)
  --deadline-fraction F         realtime: a command must arrive within F of the period (plant)
  --expect-command-writers N    the plant waits for N command writers (tests add a rogue)
  --expect-state-readers N      the plant waits for N state readers (a rogue that also reads states: +1)
  --rt-priority P, --cpu C      optional SCHED_FIFO priority / CPU of the plant's loop
  --status-interval S           seconds between status lines (default 1; 0: none)
  --secure                      DDS Security (docs/security.md): each process gets its own secure
                                participant profile from --security-dir (default <build>/security,
                                created there by deploy/security/setup when it has none); every
                                controller uses the controller's
  --security-dir DIR            the output folder of deploy/security/setup
  --dds-config FILE             topics/QoS/domain config for every node (default deploy/dds/topics.yaml)
  --placement FILE|none         CPU affinity and SCHED_FIFO per process and clock (default
                                deploy/placement.yaml; none: leave scheduling to the OS)
"""
import argparse
import glob
import importlib.machinery
import json
import os
import re
import signal
import subprocess
import sys
import time
import types

import placement

import control_laws


def parse_rest(rest, kinds):
    parser = argparse.ArgumentParser(prog="deploy/launch (multi-process)")
    parser.add_argument("--clock", default="lockstep", choices=["lockstep", "realtime"])
    parser.add_argument("--domain", type=int, default=None)
    parser.add_argument("--standby", action="append", default=[], choices=kinds)
    parser.add_argument("--swap-at", action="append", default=[], metavar="T:KIND")
    parser.add_argument("--settle", type=int, default=1000)
    parser.add_argument("--fault", action="append", default=[], metavar="SPEC")
    parser.add_argument("--failover-after", type=int, default=None)
    parser.add_argument("--deadline-fraction", type=float, default=None)
    parser.add_argument("--expect-command-writers", type=int, default=None)
    parser.add_argument("--expect-state-readers", type=int, default=None)
    parser.add_argument("--rt-priority", type=int, default=None)
    parser.add_argument("--cpu", type=int, default=None)
    parser.add_argument("--discovery-timeout", type=float, default=20.0)
    parser.add_argument("--status-interval", type=float, default=1.0)
    parser.add_argument("--secure", action="store_true")
    parser.add_argument("--security-dir", default=None)
    parser.add_argument("--placement", default=None, metavar="FILE|none")
    parser.add_argument("--dds-config", default=None, metavar="FILE")
    options = parser.parse_args(rest)
    if options.domain is not None and not 0 <= options.domain <= 232:
        parser.error(f"--domain: must be in 0..232, got {options.domain}")
    swaps = []
    for text in options.swap_at:
        match = re.fullmatch(r"([0-9]*\.?[0-9]+):([a-z0-9_]+)", text)
        if not match or match.group(2) not in kinds:
            parser.error(f"--swap-at: expected T:KIND with KIND one of {', '.join(kinds)}, got '{text}'")
        swaps.append((float(match.group(1)), match.group(2)))
    options.swaps = swaps  # command-line order: the ids follow it, as scara_inproc numbers them
    for spec in options.fault:  # the nodes check it too; refuse it here before anything starts
        if not re.fullmatch(r"(silent|nan):\d+@\d+\+0*[1-9]\d*|(drop-state|drop-reference)@\d+\+0*[1-9]\d*", spec):
            parser.error(f"--fault '{spec}': expected silent:ID@P+N, nan:ID@P+N, drop-state@P+N or "
                         f"drop-reference@P+N (P >= 0, N >= 1)")
    if options.settle < 1:
        parser.error("--settle: must be >= 1")
    return options


def default_domain(topics_yaml):
    with open(topics_yaml, encoding="utf-8") as handle:
        for line in handle:
            match = re.match(r"^domain_id:\s*(\d+)", line)
            if match:
                return int(match.group(1))
    sys.exit(f"deploy/launch: {topics_yaml}: no domain_id")


def accepted_ids(topics_yaml):
    with open(topics_yaml, encoding="utf-8") as handle:
        for line in handle:
            match = re.match(r"^\s*accepted_controller_ids:\s*\[([^\]]*)\]", line)
            if match:
                return [int(x) for x in match.group(1).split(",") if x.strip()]
    sys.exit(f"deploy/launch: {topics_yaml}: no loop.accepted_controller_ids")


def resolve_scenario(name, repo):
    if "/" in name or name.endswith(".yaml"):
        path = os.path.abspath(name)
    else:
        path = os.path.join(repo, "deploy", "scenarios", name + ".yaml")
    if not os.path.isfile(path):
        sys.exit(f"deploy/launch: --scenario: no scenario file {path}")
    return path


def binary(build_dir, node):
    path = os.path.join(build_dir, "components", node, "node", "scara_" + node)
    if not os.access(path, os.X_OK):
        sys.exit(f"deploy/launch: {path} not found or not executable; build first: "
                 f"cmake -S . -B build && cmake --build build -j2")
    return path


NODES = ["monitor", "trajgen", "controller", "plant"]


def refresh_secure_profile(profile, base, repo):
    """A secure profile is a copy of fastdds_profiles.xml plus the security properties, made by
    deploy/security/setup: after a QoS change in the base it would silently keep the old QoS.
    Rewrites it from the current base with the same identity, CA, governance and permissions."""
    with open(profile, encoding="utf-8") as handle:
        text = handle.read()
    keys = {"ca": "PKI-DH.identity_ca", "cert": "PKI-DH.identity_certificate", "key": "PKI-DH.private_key",
            "permissions_ca": "Access-Permissions.permissions_ca", "governance": "Access-Permissions.governance",
            "permissions": "Access-Permissions.permissions"}
    paths = {}
    for name, prop in keys.items():
        match = re.search(re.escape(prop) + r"</name><value>file://([^<]+)</value>", text)
        if match is None:
            sys.exit(f"deploy/launch: --secure: {profile} is older than {base} and has no {prop} property to keep; "
                     f"rerun deploy/security/setup --force")
        paths[name] = match.group(1)
    loader = importlib.machinery.SourceFileLoader("scara_security_setup", os.path.join(repo, "deploy", "security", "setup"))
    setup = types.ModuleType(loader.name)
    setup.__file__ = loader.path
    loader.exec_module(setup)
    setup.secure_profile(profile, paths["ca"], paths["cert"], paths["key"], paths["governance"], paths["permissions"],
                         paths["permissions_ca"], base=base)
    print(f"deploy/launch: --secure: {profile} was older than {base}; rewritten from it (same identity)",
          file=sys.stderr, flush=True)


def secure_environments(env, security_dir, repo, owned):
    """--secure: each node's environment names its own secure profiles file (deploy/security/setup).
    `owned`: the launcher's default folder (<build>/security), which it may make anew; a folder the
    user named (--security-dir) is never replaced: it may hold choices (--protection, --domains,
    --days) a plain `setup --force` would drop."""
    security_dir = os.path.abspath(security_dir)
    setup = os.path.join(repo, "deploy", "security", "setup")
    ca = os.path.join(security_dir, "ca", "ca.pem")
    topics = os.path.join(repo, "deploy", "dds", "topics.yaml")
    template = os.path.join(repo, "deploy", "security", "governance.xml")
    if not os.path.isfile(ca):
        print(f"deploy/launch: --secure: no security material in {security_dir}; creating it with {setup}",
              file=sys.stderr)
        if subprocess.run([sys.executable, setup, security_dir]).returncode != 0:
            sys.exit(f"deploy/launch: --secure: {setup} {security_dir} failed")
    elif os.path.getmtime(ca) < max(os.path.getmtime(p) for p in (setup, topics, template)):
        # The signed permissions name the topics and the signed governance comes from the template:
        # material older than the grants, the topic list or the governance would refuse a topic
        # added since (e.g. scara/loop_decision) or keep old rules. Made anew, never patched.
        if not owned:
            sys.exit(f"deploy/launch: --security-dir {security_dir}: its material is older than {setup}, {topics} "
                     f"or {template} (the signed grants and governance would not match them); rerun "
                     f"deploy/security/setup --force [your options] {security_dir}")
        print(f"deploy/launch: --secure: {security_dir} predates {setup}, {topics} or {template}; creating it anew",
              file=sys.stderr)
        if subprocess.run([sys.executable, setup, "--force", security_dir]).returncode != 0:
            sys.exit(f"deploy/launch: --secure: {setup} --force {security_dir} failed")
    result = {}
    base = os.path.join(repo, "deploy", "dds", "fastdds_profiles.xml")
    for node in NODES:
        profile = os.path.join(security_dir, "profiles", node + ".xml")
        if not os.path.isfile(profile):
            sys.exit(f"deploy/launch: --secure: {profile} missing (rerun deploy/security/setup --force {security_dir})")
        if os.path.getmtime(profile) < os.path.getmtime(base):
            refresh_secure_profile(profile, base, repo)
        result[node] = dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=profile)
    return result


def read_json(path):
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except (OSError, ValueError):
        return None


def write_json(path, value):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        json.dump(value, handle, indent=1)
    os.replace(tmp, path)


WRITE_WARNED = set()


def try_write_json(path, value):
    """write_json that reports a failure (disk full mid-run, ...) once per file instead of raising:
    the supervision and the clean-up of the children must go on."""
    try:
        write_json(path, value)
        WRITE_WARNED.discard(path)
        return True
    except OSError as error:
        try:
            os.remove(path + ".tmp")
        except OSError:
            pass
        if path not in WRITE_WARNED:
            WRITE_WARNED.add(path)
            print(f"deploy/launch: cannot write {path}: {error.strerror}", file=sys.stderr, flush=True)
        return False


def describe_exit(code):
    return f"killed by signal {-code} ({signal.Signals(-code).name})" if code < 0 else f"exit status {code}"


class Proc:
    """One child in its own process group (pgid == pid)."""

    everyone = []  # every child of this launch, for the last resort in stop()

    def __init__(self, name, command, log_path, cwd, env, kind=None, controller_id=None, preexec=None):
        self.name, self.kind, self.id, self.log_path = name, kind, controller_id, log_path
        self.log = open(log_path, "w", encoding="utf-8")
        self.popen = subprocess.Popen(command, cwd=cwd, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, start_new_session=True,
                                      preexec_fn=preexec)
        self.pid = self.popen.pid
        self.code = None
        self.expected = False  # we asked it to stop
        self.reported = False
        self.started = time.monotonic()
        Proc.everyone.append(self)

    def poll(self):
        if self.code is None:
            self.code = self.popen.poll()
        return self.code

    def signal(self, sig):
        if self.poll() is None:
            try:
                os.killpg(self.pid, sig)
            except ProcessLookupError:
                pass

    def stop(self, grace=5.0):
        """SIGTERM (and SIGCONT, for a stopped one), then SIGKILL after `grace`. Returns the exit code.
        A process still there `grace` after SIGKILL cannot run to die: a thread of equal or higher
        SCHED_FIFO priority holds its CPU (docs/dds.md "Sender threads below the loop"); then
        every other process of the run is SIGKILLed too, the holder among them."""
        if self.poll() is None:
            self.expected = True
            self.signal(signal.SIGTERM)
            if self.stopped():
                self.signal(signal.SIGCONT)  # only then: a stray signal can abort Fast DDS's SHM waits (EINTR)
            try:
                self.code = self.popen.wait(timeout=grace)
            except subprocess.TimeoutExpired:
                self.signal(signal.SIGKILL)
                try:
                    self.code = self.popen.wait(timeout=grace)
                except subprocess.TimeoutExpired:
                    print(f"deploy/launch: {self.label()} still runs {grace:g} s after SIGKILL (its CPU is held); "
                          f"killing every process of the run", file=sys.stderr, flush=True)
                    for other in Proc.everyone:
                        other.signal(signal.SIGKILL)
                    self.code = self.popen.wait()
                print(f"deploy/launch: {self.label()} ignored SIGTERM; killed", file=sys.stderr, flush=True)
        self.log.close()
        return self.code

    def stopped(self):
        try:
            with open(f"/proc/{self.pid}/stat", encoding="ascii") as handle:
                return handle.read().rsplit(")", 1)[1].split()[0] in ("T", "t")
        except (OSError, IndexError):
            return False

    def label(self):
        if self.id is not None:
            return f"scara_controller id {self.id} ({self.kind}, pid {self.pid})"
        return f"scara_{self.name} (pid {self.pid})"


def main(args, rest, repo):
    build_dir = os.path.abspath(args.build_dir)
    kinds = control_laws.names(build_dir)
    options = parse_rest(rest, kinds)
    out = os.path.abspath(args.out or os.path.join(repo, "runs", f"dds-{options.clock}-{args.controller}-{args.trajectory}"))
    requests_dir = os.path.join(out, "swap-requests")
    # The output folder must take files before any process starts (read-only, full, not a folder):
    # refuse with the folder and the errno text rather than a traceback or a run without outputs.
    try:
        os.makedirs(requests_dir, exist_ok=True)
        probe = os.path.join(out, f".write-probe-{os.getpid()}")
        with open(probe, "w", encoding="utf-8") as handle:
            handle.write("probe\n" * 512)
            handle.flush()
            os.fsync(handle.fileno())
        os.remove(probe)
        for stale in glob.glob(os.path.join(requests_dir, "*")) + glob.glob(os.path.join(out, "live_*.json")):
            os.remove(stale)
    except OSError as error:
        try:
            os.remove(probe)
        except (OSError, NameError):
            pass
        print(f"deploy/launch: --out {out}: cannot write there ({error.strerror}: "
              f"{error.filename or out}); no process started", file=sys.stderr, flush=True)
        return 2
    topics = os.path.abspath(options.dds_config) if options.dds_config else os.path.join(repo, "deploy", "dds", "topics.yaml")
    if not os.path.isfile(topics):
        sys.exit(f"deploy/launch: --dds-config: no such file {topics}")
    profiles = os.path.join(repo, "deploy", "dds", "fastdds_profiles.xml")
    domain = options.domain if options.domain is not None else default_domain(topics)
    scenario = resolve_scenario(args.scenario, repo)
    ids = accepted_ids(topics)
    initial = [args.controller] + options.standby
    if len(initial) > len(ids):
        sys.exit(f"deploy/launch: {len(initial)} controllers but only {len(ids)} accepted ids in {topics}")
    duration = args.duration if args.duration is not None else 10.0
    plant_status = os.path.join(out, "live_plant.json")
    monitor_status = os.path.join(out, "live_monitor.json")

    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
    common = ["--scenario", scenario, "--dds-config", topics, "--domain", str(domain)]
    discovery = ["--discovery-timeout", repr(options.discovery_timeout)]
    overrides = []
    for override in getattr(args, "set", None) or []:
        overrides += ["--set", override]  # every node loads the same scenario
    if options.failover_after is not None:  # a scenario value like any other: the same in every node
        overrides += ["--set", f"loop.failover_after_periods={options.failover_after}"]
    faults = []
    for spec in options.fault:
        faults += ["--fault", spec]  # every node knows the schedule; each applies what concerns it

    def controller_command(kind, controller_id, promote_after=0, join_at=None):
        command = [binary(build_dir, "controller"), *common, *discovery, "--kind", kind, "--id", str(controller_id),
                   "--clock", options.clock, "--disturbance", args.disturbance, *overrides, *faults]
        if promote_after > 0:
            command += ["--promote-after", str(promote_after)]
        if join_at is not None:
            command += ["--join-at", repr(join_at)]
        return command

    # Scripted swaps (--swap-at T:KIND) are periods, not wall-clock moments (loop/swap_schedule.hpp):
    # their controllers start with the others and answer from period round(T / T_s); the plant
    # requests the promotion S periods later, so the swap happens at the same period in every
    # clock (lockstep holds the join period until the new controller has answered it). They take
    # the ids after the initial ones, as scara_inproc numbers them; the old active stays as a
    # standby, as in-process.
    scripted = [{"at": t, "to": kind, "to_id": ids[len(initial) + i], "settle": options.settle, "source": "--swap-at"}
                for i, (t, kind) in enumerate(options.swaps) if len(initial) + i < len(ids)]
    if len(scripted) < len(options.swaps):
        sys.exit(f"deploy/launch: {len(initial) + len(options.swaps)} controllers (with --swap-at) but only "
                 f"{len(ids)} accepted ids in {topics}")

    monitor_cmd = [binary(build_dir, "monitor"), *common, "--out", out, "--controller", args.controller,
                   "--trajectory", str(args.trajectory), "--clock", options.clock,
                   "--disturbance", args.disturbance, *overrides]
    trajgen_cmd = [binary(build_dir, "trajgen"), *common, *discovery, "--trajectory", str(args.trajectory),
                   "--clock", options.clock, *overrides]
    plant_cmd = [binary(build_dir, "plant"), *common, *discovery, "--clock", options.clock,
                 "--disturbance", args.disturbance, "--status-file", plant_status,
                 "--expect-state-readers", str(options.expect_state_readers
                                               if options.expect_state_readers is not None
                                               else 2 + len(initial) + len(scripted)),
                 "--expect-command-writers", str(options.expect_command_writers
                                                 if options.expect_command_writers is not None
                                                 else len(initial) + len(scripted)),
                 "--active-controller", str(ids[0]),
                 "--launched-controllers", ",".join(str(i) for i in ids[:len(initial)]), *overrides, *faults]
    for swap in scripted:
        plant_cmd += ["--scheduled-swap", f"{swap['to_id']}:{swap['at']!r}:{swap['settle']}"]
    if args.duration is not None:
        plant_cmd += ["--duration", repr(args.duration)]
        monitor_cmd += ["--duration", repr(args.duration)]  # its live view's period count
    if options.deadline_fraction is not None:
        plant_cmd += ["--deadline-fraction", repr(options.deadline_fraction)]
    if options.rt_priority is not None:
        plant_cmd += ["--rt-priority", str(options.rt_priority)]
    if options.cpu is not None:
        plant_cmd += ["--cpu", str(options.cpu)]

    node_env = {node: env for node in NODES}
    if options.secure:
        node_env = secure_environments(env, options.security_dir or os.path.join(build_dir, "security"), repo,
                                       owned=options.security_dir is None)

    placement_file = (None if options.placement == "none"
                      else os.path.abspath(options.placement or os.path.join(repo, "deploy", "placement.yaml")))
    roles = placement.resolve(placement_file, options.clock)
    if roles is not None:
        print(f"deploy/launch: placement ({os.path.relpath(placement_file, repo)}, {options.clock}): "
              f"{placement.describe(roles)}", flush=True)

    if roles is not None and options.clock == "realtime" and roles["plant_wake_early_us"] > 0:
        plant_cmd += ["--wake-early-us", str(roles["plant_wake_early_us"])]
    if roles is not None and options.clock == "realtime" and roles["plant_keep_awake"]:
        plant_cmd += ["--keep-cpu-awake"]

    procs = {}            # name -> Proc, every child ever started
    controllers = []      # Procs of controllers, in start order
    failures = []         # (label, code) of children that ended on their own and badly
    swaps_done = []       # launcher's view of each hot swap
    interrupted = []

    def write_pids():
        try_write_json(os.path.join(out, "pids.json"), {
            "launcher": os.getpid(), "domain": domain, "clock": options.clock,
            **{name: p.pid for name, p in procs.items() if p.id is None},
            "controller": controllers[0].pid if controllers else None,
            "controllers": [{"id": c.id, "kind": c.kind, "pid": c.pid, "log": c.log_path,
                             "running": c.poll() is None} for c in controllers],
        })

    def start(name, command, kind=None, controller_id=None, standby=False):
        log = os.path.join(out, name + ".log")
        role = "controller" if controller_id is not None else name
        proc = Proc(name, command, log, repo, node_env[role], kind, controller_id,
                    placement.preexec(roles, "standby" if standby else role))
        procs[name] = proc
        if controller_id is not None:
            controllers.append(proc)
        print(f"deploy/launch: started {proc.label()}, log {log}", flush=True)
        write_pids()
        return proc

    def free_id():
        used = {c.id for c in controllers if c.poll() is None}
        for candidate in ids:
            if candidate not in used:
                return candidate
        return None

    def kind_of(controller_id):
        for c in reversed(controllers):
            if c.id == controller_id:
                return c.kind
        return "?"

    def on_signal(signum, _frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    codes = {}
    swap_queue = []  # deploy/swap requests, started when they arrive
    current_swap = None
    plant_lost = False  # the plant ended without its final report: nobody waits for it
    try:
        start("monitor", monitor_cmd)
        start("trajgen", trajgen_cmd)
        for index, kind in enumerate(initial):
            start("controller" if index == 0 else f"controller-{ids[index]}", controller_command(kind, ids[index]),
                  kind, ids[index], standby=index > 0)
        for swap in scripted:
            start(f"controller-{swap['to_id']}", controller_command(swap["to"], swap["to_id"], join_at=swap["at"]),
                  swap["to"], swap["to_id"], standby=True)
        plant = start("plant", plant_cmd)
        print(f"deploy/launch: domain {domain}, clock {options.clock}, {duration} s; "
              f"active controller id {ids[0]} ({args.controller})"
              + (f", standby {', '.join(f'id {ids[i + 1]} ({k})' for i, k in enumerate(options.standby))}"
                 if options.standby else "")
              + f"; pids in {out}/pids.json", flush=True)

        placed_active = ids[0]  # whose process has the active controller's placement
        deadline = time.monotonic() + options.discovery_timeout + 3.0 * duration + 60.0
        next_status = time.monotonic() + options.status_interval
        while True:
            time.sleep(0.02)
            live = read_json(plant_status) or {}
            sim = live.get("sim_time_s", 0.0)
            # A child that ends on its own is reported at once.
            for proc in list(procs.values()):
                code = proc.poll()
                if code is not None and not proc.reported:
                    proc.reported = True
                    if proc is plant:
                        continue
                    if not proc.expected and code == 0 and proc.name == "monitor":
                        pass  # it ends by itself once it has the plant's final figures
                    elif not proc.expected:
                        if code != 0:
                            failures.append((proc.label(), code))
                        print(f"deploy/launch: {proc.label()} ended unexpectedly: {describe_exit(code)} "
                              f"at sim time {sim:.3f} s; see {proc.log_path}", file=sys.stderr, flush=True)
                    write_pids()
            if plant.poll() is not None:
                codes["plant"] = plant.poll()
                # Without its final figures (killed, or ended before publishing them) the monitor
                # would wait for them for ever: say so at once and stop everybody now.
                if codes["plant"] < 0 or not (read_json(plant_status) or {}).get("final"):
                    plant_lost = True
                    print(f"deploy/launch: {plant.label()} ended unexpectedly: {describe_exit(codes['plant'])} at sim "
                          f"time {sim:.3f} s, without its final report; stopping every process; see {plant.log_path}",
                          file=sys.stderr, flush=True)
                break
            if time.monotonic() > deadline:
                print("deploy/launch: scara_plant did not finish in time; stopping it", file=sys.stderr, flush=True)
                break
            # Swap requests from deploy/swap.
            for path in sorted(glob.glob(os.path.join(requests_dir, "*.request.json"))):
                request = read_json(path)
                os.replace(path, path.replace(".request.json", ".accepted.json"))
                reply = path.replace(".request.json", ".done.json")
                if request and request.get("to") in kinds:
                    swap_queue.append({"to": request["to"], "source": "deploy/swap",
                                       "settle": int(request.get("settle", options.settle)), "reply": reply})
                elif request and isinstance(request.get("to_id"), int):
                    swap_queue.append({"switch_to": request["to_id"], "source": "deploy/swap --to-id",
                                       "reply": reply})
                else:
                    write_json(reply, {"result": f"failed: not a swap request: {request}"})
            # The plant decides who is active; the placement follows: a promoted standby moves to
            # the active controller's CPU and priority, a demoted active to the standby's
            # (deploy/placement.yaml).
            active = live.get("active_controller")
            if active is not None and active != placed_active:
                for proc in controllers:
                    if proc.poll() is None and proc.id in (active, placed_active):
                        to_role = "controller" if proc.id == active else "standby"
                        moved = placement.move(proc.pid, roles, "standby" if to_role == "controller" else "controller",
                                               to_role)
                        if moved:
                            print(f"deploy/launch: {proc.label()} is now {'active' if proc.id == active else 'a standby'}: "
                                  f"{moved}", flush=True)
                placed_active = active
            # Hot swap state machine: start the new standby, wait until the plant made it active
            # (it asks for promotion itself once settled), then stop the old one.
            if current_swap is None and swap_queue and "switch_to" in swap_queue[0] and live:
                # deploy/swap --to-id: onto a controller that already runs; SIGUSR1 makes it ask
                # the plant for promotion (docs/deployment.md). Nothing is started or stopped.
                current_swap = swap_queue.pop(0)
                target = next((c for c in controllers if c.id == current_swap["switch_to"] and c.poll() is None), None)
                old_id = live.get("active_controller")
                if target is None:
                    current_swap["result"] = f"failed: no running controller has id {current_swap['switch_to']}"
                elif target.id == old_id:
                    current_swap["result"] = f"failed: id {target.id} is already the active controller"
                else:
                    current_swap.update(from_id=old_id, from_kind=kind_of(old_id), to_id=target.id, to=target.kind,
                                        started_sim=sim, started_wall=time.monotonic(), proc=target, keep_old=True,
                                        started_period=live.get("periods", 0))
                    os.kill(target.pid, signal.SIGUSR1)
                    print(f"deploy/launch: switch at sim {sim:.3f} s: asked controller id {target.id} ({target.kind}) "
                          f"to take over from id {old_id}", flush=True)
            if current_swap is None and swap_queue and live:
                current_swap = swap_queue.pop(0)
                new_id = free_id()
                old_id = live.get("active_controller")
                if new_id is None:
                    current_swap["result"] = "failed: no free controller id"
                else:
                    current_swap.update(from_id=old_id, from_kind=kind_of(old_id), to_id=new_id,
                                        started_sim=sim, started_wall=time.monotonic(),
                                        started_period=live.get("periods", 0))
                    current_swap["proc"] = start(f"controller-{new_id}-{len(controllers)}",
                                                 controller_command(current_swap["to"], new_id,
                                                                    current_swap["settle"]),
                                                 current_swap["to"], new_id, standby=True)
                    print(f"deploy/launch: swap at sim {sim:.3f} s: controller id {new_id} ({current_swap['to']}) "
                          f"joins as standby, settles for {current_swap['settle']} periods, then takes over "
                          f"from id {old_id}", flush=True)
            if current_swap is not None and "result" not in current_swap:
                proc = current_swap["proc"]
                # Normally a swap event; a failover if the old active fell silent first. The old
                # process is stopped once the plant has recorded the event and the blend from its
                # answers to the new one's (loop.swap.blend_periods) is over.
                event = next((e for e in reversed(live.get("events", []))
                              if e["to"] == current_swap["to_id"] and e["period"] >= current_swap["started_period"]),
                             None) \
                    if live.get("active_controller") == current_swap["to_id"] else None
                if event is not None and (current_swap.get("keep_old") or
                                          live.get("periods", 0) >= event["period"] + event.get("blend_periods", 0)):
                    old = [] if current_swap.get("keep_old") else \
                        [c for c in controllers if c.id == current_swap["from_id"] and c.poll() is None]
                    for c in old:
                        c.stop()
                        c.reported = True
                    current_swap["by"] = event.get("kind")
                    current_swap["result"] = "done"
                    current_swap["period"] = event.get("period")
                    print(f"deploy/launch: swap done: id {current_swap['from_id']} ({current_swap['from_kind']}) -> "
                          f"id {current_swap['to_id']} ({current_swap['to']}) by {event.get('kind')} at period {event.get('period')}, "
                          f"torque step {event.get('torque_step')}; "
                          + ("the old one stays a standby" if current_swap.get("keep_old") else "stopped the old process"),
                          flush=True)
                    write_pids()
                elif proc.poll() is not None:
                    current_swap["result"] = f"failed: the new controller ended ({describe_exit(proc.poll())})"
                elif time.monotonic() - current_swap["started_wall"] > 30.0 + options.discovery_timeout:
                    if current_swap.get("keep_old"):
                        current_swap["result"] = "failed: not promoted within the timeout"
                    else:
                        proc.stop()
                        current_swap["result"] = "failed: not promoted within the timeout; stopped the new controller"
            if current_swap is not None and "result" in current_swap:
                if current_swap["result"] != "done":
                    print(f"deploy/launch: swap to {current_swap.get('to', current_swap.get('switch_to'))} "
                          f"{current_swap['result']}",
                          file=sys.stderr, flush=True)
                summary = {k: v for k, v in current_swap.items() if k not in ("proc", "reply", "started_wall")}
                swaps_done.append(summary)
                if current_swap.get("reply"):
                    write_json(current_swap["reply"], summary)
                current_swap = None
            if options.status_interval > 0 and time.monotonic() >= next_status:
                next_status += options.status_interval
                if live:
                    mon = read_json(monitor_status) or {}
                    active = live.get("active_controller")
                    standbys = [f"{c.id} ({c.kind})" for c in controllers if c.poll() is None and c.id != active]
                    error = mon.get("tracking_error_max")
                    print(f"[status] t={sim:7.3f} s  active={active} ({kind_of(active)})  "
                          f"standby={','.join(standbys) or '-'}  misses={live.get('deadline_misses')}  "
                          f"served_by_standby={live.get('served_by_standby')}  "
                          f"err={'%.3e' % error if error is not None else '-'} rad", flush=True)
        # The monitor ends by itself after the plant's final figures (or its own straggler timeout).
        try:
            codes["monitor"] = procs["monitor"].popen.wait(
                timeout=15.0 if codes.get("plant") is not None and not plant_lost else 0.1)
        except subprocess.TimeoutExpired:
            pass
    except KeyboardInterrupt:
        print(f"deploy/launch: interrupted (signal {interrupted[-1] if interrupted else 'SIGINT'}), stopping "
              f"every process", file=sys.stderr, flush=True)
    finally:
        # No second signal may cut the clean-up short: every child is stopped by its own process
        # group, the plant first (it then publishes its final figures), the monitor last (it writes
        # report.json with what it has).
        for s in previous:
            signal.signal(s, signal.SIG_IGN)
        order = ([procs["plant"]] if "plant" in procs else []) + \
                [p for n, p in procs.items() if n not in ("plant", "monitor")] + \
                ([procs["monitor"]] if "monitor" in procs else [])
        for proc in order:
            if proc.name == "monitor" and proc.poll() is None and not plant_lost:
                try:
                    proc.popen.wait(timeout=6.0)  # it ends by itself once it has the plant's final figures
                except subprocess.TimeoutExpired:
                    pass
            was_running = proc.poll() is None
            code = proc.stop()
            if proc.name in codes:
                continue
            if not was_running:
                codes.setdefault(proc.name, 0 if proc.expected else code)
            else:
                # A node stopped by us: exiting 0 on SIGTERM is its clean shutdown, and only the
                # controllers and trajgen are expected to need it.
                codes[proc.name] = code if (proc.id is not None or proc.name == "trajgen") else (code or -1)
        if current_swap is not None:
            current_swap.setdefault("result", "not completed: the run ended first")
            summary = {k: v for k, v in current_swap.items() if k not in ("proc", "reply", "started_wall")}
            swaps_done.append(summary)
            if current_swap.get("reply"):
                write_json(current_swap["reply"], summary)
        write_pids()
        swaps_done = scripted_outcomes(scripted, read_json(plant_status) or {}) + swaps_done
        merge_report(out, plant_status, controllers, swaps_done, failures, interrupted)
        for s, handler in previous.items():
            signal.signal(s, handler)

    failed = {name: code for name, code in codes.items() if code != 0}
    report = read_json(os.path.join(out, "report.json"))
    if report is not None:
        latency = report.get("loop_latency_us") or {}  # null when the plant was killed
        arbitration = report.get("arbitration") or {}
        print(f"dds {options.clock} domain {domain}: {report.get('periods')} periods, "
              f"{report.get('deadline_misses')} deadline misses, {report.get('lost_samples')} lost samples, "
              f"latency p50 {latency.get('p50')} us p99 {latency.get('p99')} us max {latency.get('max')} us")
        for event in arbitration.get("events", []):
            print(f"  {event['kind']} at t={event['t_s']:.3f} s (period {event['period']}): "
                  f"id {event['from']} ({event.get('from_kind')}) -> id {event['to']} ({event.get('to_kind')}), "
                  f"torque step {event['torque_step']:.4g}, missed periods {event['missed_periods']}"
                  + (f", takeover {event['takeover_ms']:.3f} ms"
                     if event["kind"] == "failover" and event.get("takeover_ms") is not None else ""))
        print(f"  wrote {out}/report.json, {out}/trace.csv and one log per process")
    if failed or failures or interrupted:
        for name, code in failed.items():
            print(f"deploy/launch: scara_{name} failed ({describe_exit(code)}); see {out}/{name}.log",
                  file=sys.stderr)
        return 1
    return 0


def scripted_outcomes(scripted, live):
    """The launcher's view of each --swap-at: done when the plant's record has a swap to its id."""
    outcomes = []
    for swap in scripted:
        event = next((e for e in live.get("events", []) if e.get("to") == swap["to_id"]), None)
        outcome = {**swap, "result": "done" if event else "not done: no swap to this id in the plant's record"}
        if event:
            outcome.update(by=event.get("kind"), period=event.get("period"), from_id=event.get("from"))
        outcomes.append(outcome)
    return outcomes


def merge_report(out, plant_status, controllers, swaps_done, failures, interrupted):
    """Adds the controllers' kinds and the processes' fates to report.json (written by the monitor,
    whose "arbitration" is the plant's own record, carried by its final Metrics over DDS). Only when
    that never arrived (plant or monitor killed) does the plant's status file stand in, and the
    report says so ("arbitration"."source")."""
    path = os.path.join(out, "report.json")
    report = read_json(path)
    live = read_json(plant_status) or {}
    if report is None:
        report = {"complete": False, "periods": live.get("periods"), "deadline_misses": live.get("deadline_misses"),
                  "note": "the monitor wrote no report; figures from the plant's status file"}
    kinds = {}
    for c in controllers:
        kinds[c.id] = c.kind
    arbitration = report.get("arbitration")
    if arbitration is None:
        arbitration = {"final_active_id": live.get("active_controller"),
                       "served_by_standby": live.get("served_by_standby"),
                       "promotion_requests": live.get("promotion_requests"),
                       "events": live.get("events", []),
                       "source": "the plant's status file (its final Metrics never reached the monitor)"}
    else:
        arbitration["source"] = "the plant's final Metrics (DDS)"
    events = [{**event, "from_kind": kinds.get(event["from"]), "to_kind": kinds.get(event["to"])}
              for event in arbitration.get("events", [])]
    arbitration.update({
        "events": events,
        "active_controller_final": arbitration.get("final_active_id"),
        "active_kind_final": kinds.get(arbitration.get("final_active_id")),
        "plant_status_final": bool(live.get("final")),
        "swaps": [e for e in events if e["kind"] == "swap"],
        "failovers": [e for e in events if e["kind"] == "failover"],
        "launcher_swaps": swaps_done,
    })
    report["arbitration"] = arbitration
    report["processes"] = {
        "controllers": [{"id": c.id, "kind": c.kind, "pid": c.pid, "exit": c.code, "stopped_by_launcher": c.expected}
                        for c in controllers],
        "failed": [{"process": label, "exit": code} for label, code in failures],
        "interrupted_by_signal": interrupted[-1] if interrupted else None,
    }
    if not try_write_json(path, report):
        print(f"deploy/launch: the report above is not in {path} (see the monitor's log)", file=sys.stderr, flush=True)
