"""Supervising the processes of a multi-process run (docs/deployment.md): start each in its own
process group with its log, then once every 20 ms until the plant ends: report a child that ended
on its own, take deploy/swap's requests, let the placement follow the active controller, carry out
the swap machine's actions and print a status line once a status interval. Nothing is ever stopped
by name, only by process group.
"""
import glob
import os
import signal
import subprocess
import sys
import time

from . import hosts
from . import placement
from . import swap_machine
from .launch_commands import StartSpec
from .json_files import read_json, read_text, try_write_json, write_json


def describe_exit(code):
    return swap_machine.describe_exit(code)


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
                self.signal(signal.SIGCONT)  # only then: a stray signal can abort Fast DDS's interprocess waits (EINTR)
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

    def view(self):
        return swap_machine.ControllerView(self.name, self.id, self.kind, self.poll())


class Supervisor:
    """The children of one run and what the launcher knows about them."""

    def __init__(self, args, deployment, commands, role_env, repo, kinds):
        """`role_env`: each role's environment (launch_commands.ROLE_NODE's roles)."""
        self.args, self.d, self.commands, self.role_env, self.repo = args, deployment, commands, role_env, repo
        self.procs = {}          # name -> Proc, every child ever started
        self.controllers = []    # Procs of controllers, in start order
        self.failures = []       # (label, code) of children that ended on their own and badly
        self.codes = {}          # name -> exit code that counts
        self.plant = None
        self.plant_lost = False  # the plant ended without its final report: nobody waits for it
        self.requests_dir = os.path.join(deployment.out, "swap-requests")
        self.monitor_status = os.path.join(deployment.out, "live_monitor.json")
        self.swaps = swap_machine.SwapMachine(kinds, deployment.ids, args.settle,
                                              timeout_s=30.0 + args.discovery_timeout)
        self.placed_active = deployment.ids[0]  # whose process has the active controller's placement
        self.dashboard_profiles = None  # --secure --dashboard: the dashboard's own secure profiles file

    # --- starting -------------------------------------------------------------------------------
    def start(self, spec):
        log = os.path.join(self.d.out, spec.name + ".log")
        # --hosts: the prefix that runs the process on its role's host (its environment names that
        # host's profiles).
        command = hosts.role_prefix(self.d.hosts, spec.role) + spec.command
        proc = Proc(spec.name, command, log, self.repo, self.role_env[spec.role], spec.kind, spec.controller_id,
                    placement.preexec(self.d.roles, spec.role))
        self.procs[spec.name] = proc
        if spec.controller_id is not None:
            self.controllers.append(proc)
        if spec.name == "plant":
            self.plant = proc
        print(f"deploy/launch: started {proc.label()}, log {log}", flush=True)
        self.write_pids()
        return proc

    def write_pids(self):
        try_write_json(os.path.join(self.d.out, "pids.json"), {
            "launcher": os.getpid(), "domain": self.d.domain, "clock": self.args.clock,
            # deploy/dashboard attaches with these (its feed node loads the same scenario and topics).
            "scenario": self.d.scenario, "topics": self.d.topics, "deadline_fraction": self.args.deadline_fraction,
            **({"dashboard_profiles": self.dashboard_profiles} if self.dashboard_profiles else {}),
            # deploy/swap --to KIND loads the same plugin laws as this deployment.
            "law_plugins": [f for f in os.environ.get("SCARA_LAW_PLUGINS", "").split(":") if f],
            **{name: p.pid for name, p in self.procs.items() if p.id is None},
            "controller": self.controllers[0].pid if self.controllers else None,
            "controllers": [{"id": c.id, "kind": c.kind, "pid": c.pid, "log": c.log_path,
                             "running": c.poll() is None} for c in self.controllers],
        })

    def kind_of(self, controller_id):
        return swap_machine.kind_of([c.view() for c in self.controllers], controller_id)

    # --- one supervision step ----------------------------------------------------------------------
    def report_ended_children(self, sim):
        """A child that ends on its own is reported at once."""
        for proc in list(self.procs.values()):
            code = proc.poll()
            if code is None or proc.reported:
                continue
            proc.reported = True
            if proc is self.plant:
                continue
            if not proc.expected and code == 0 and proc.name == "monitor":
                pass  # it ends by itself once it has the plant's final figures
            elif not proc.expected:
                if code != 0:
                    self.failures.append((proc.label(), code))
                print(f"deploy/launch: {proc.label()} ended unexpectedly: {describe_exit(code)} "
                      f"at sim time {sim:.3f} s; see {proc.log_path}", file=sys.stderr, flush=True)
            self.write_pids()

    def take_requests(self):
        """deploy/swap's request files, each renamed .accepted.json once read and answered in a
        .done.json; a malformed one is refused there and the run goes on."""
        for path in sorted(glob.glob(os.path.join(self.requests_dir, "*.request.json"))):
            text = read_text(path)
            try:
                os.replace(path, path.replace(".request.json", ".accepted.json"))
            except OSError:
                pass
            self.execute(self.swaps.receive(path, text, path.replace(".request.json", ".done.json")))

    def follow_placement(self, live):
        """The plant decides who is active; the placement follows: a promoted standby moves to the
        active controller's CPU and priority, a demoted active to the standby's (deploy/placement.yaml)."""
        active = live.get("active_controller")
        if active is None or active == self.placed_active:
            return
        for proc in self.controllers:
            if proc.poll() is None and proc.id in (active, self.placed_active):
                to_role = "controller" if proc.id == active else "standby"
                moved = placement.move(proc.pid, self.d.roles, "standby" if to_role == "controller" else "controller",
                                       to_role)
                if moved:
                    print(f"deploy/launch: {proc.label()} is now {'active' if proc.id == active else 'a standby'}: "
                          f"{moved}", flush=True)
        self.placed_active = active

    def execute(self, actions):
        for action in actions:
            if isinstance(action, swap_machine.Say):
                print(action.text, file=sys.stderr if action.error else sys.stdout, flush=True)
            elif isinstance(action, swap_machine.StartController):
                self.start_swap_controller(action)
            elif isinstance(action, swap_machine.SignalPromotion):
                proc = self.procs[action.name]
                if proc.poll() is None:
                    os.kill(proc.pid, signal.SIGUSR1)
            elif isinstance(action, swap_machine.StopController):
                proc = self.procs[action.name]
                proc.stop()
                proc.reported = True
            elif isinstance(action, swap_machine.Reply):
                if action.path:
                    try:
                        write_json(action.path, action.summary)
                    except OSError as error:
                        print(f"deploy/launch: cannot answer {action.path}: {error.strerror}", file=sys.stderr,
                              flush=True)
            elif isinstance(action, swap_machine.WritePids):
                self.write_pids()
            else:
                raise TypeError(f"unknown swap action {action!r}")

    def start_swap_controller(self, action):
        self.start(StartSpec(action.name, self.commands.controller(action.kind, action.controller_id, action.settle),
                             "standby", action.kind, action.controller_id))

    def status_line(self, live, sim):
        monitor = read_json(self.monitor_status) or {}
        active = live.get("active_controller")
        standbys = [f"{c.id} ({c.kind})" for c in self.controllers if c.poll() is None and c.id != active]
        error = monitor.get("tracking_error_max")
        print(f"[status] t={sim:7.3f} s  active={active} ({self.kind_of(active)})  "
              f"standby={','.join(standbys) or '-'}  misses={live.get('deadline_misses')}  "
              f"served_by_standby={live.get('served_by_standby')}  "
              f"err={'%.3e' % error if error is not None else '-'} rad", flush=True)

    # --- the loop ---------------------------------------------------------------------------------
    def supervise(self, wall_deadline):
        """Until the plant ends (or `wall_deadline`, monotonic seconds, passes)."""
        interval = self.args.status_interval
        next_status = time.monotonic() + interval
        while True:
            time.sleep(0.02)
            live = read_json(self.d.plant_status) or {}
            sim = live.get("sim_time_s", 0.0)
            self.report_ended_children(sim)
            if self.plant.poll() is not None:
                self.codes["plant"] = self.plant.poll()
                # Without its final figures (killed, or ended before publishing them) the monitor
                # would wait for them for ever: say so at once and stop everybody now.
                if self.codes["plant"] < 0 or not (read_json(self.d.plant_status) or {}).get("final"):
                    self.plant_lost = True
                    print(f"deploy/launch: {self.plant.label()} ended unexpectedly: "
                          f"{describe_exit(self.codes['plant'])} at sim time {sim:.3f} s, without its final report; "
                          f"stopping every process; see {self.plant.log_path}", file=sys.stderr, flush=True)
                break
            if time.monotonic() > wall_deadline:
                print("deploy/launch: scara_plant did not finish in time; stopping it", file=sys.stderr, flush=True)
                break
            self.take_requests()
            self.follow_placement(live)
            self.execute(self.swaps.step(time.monotonic(), live, [c.view() for c in self.controllers]))
            if interval > 0 and time.monotonic() >= next_status:
                next_status += interval
                if live:
                    self.status_line(live, sim)
        # The monitor ends after the plant's final figures and the launcher's record (launch.json),
        # which the teardown writes once the others have stopped: teardown.stop_monitor waits for it.

    def controller_records(self):
        return [{"id": c.id, "kind": c.kind, "pid": c.pid, "exit": c.code, "stopped_by_launcher": c.expected}
                for c in self.controllers]
