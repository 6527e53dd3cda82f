"""Supervising the processes (deploy/scara_deploy/supervision.py) and tearing them down
(deploy/scara_deploy/teardown.py), with real child processes that stand in for the nodes (plain Python,
no DDS): the plant writes its live status and ends, the monitor writes report.json, controllers
and trajgen run until SIGTERM, as the nodes do."""
import argparse
import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import unittest

import launcher_env
from scara_deploy import launch_commands
from scara_deploy import supervision
from scara_deploy import teardown

UNTIL_SIGTERM = ("import signal, sys, time\nsignal.signal(signal.SIGTERM, lambda *_: sys.exit(0))\n"
                 "print('ready', flush=True)\ntime.sleep(60)\n")
IGNORES_SIGTERM = "import signal, time\nsignal.signal(signal.SIGTERM, signal.SIG_IGN)\nprint('ready', flush=True)\ntime.sleep(60)\n"
PLANT = textwrap.dedent("""\
    import json, os, sys, time
    path = sys.argv[1]
    for periods in (100, 200, 300):
        live = {"periods": periods, "sim_time_s": periods / 1000, "active_controller": 1, "deadline_misses": 0,
                "served_by_standby": 0, "events": [], "final": periods == 300}
        with open(path + ".tmp", "w") as f:
            json.dump(live, f)
        os.replace(path + ".tmp", path)
        time.sleep(0.3)
    """)
MONITOR = textwrap.dedent("""\
    import json, os, sys, time
    out = sys.argv[1]
    while not (os.path.exists(out + "/live_plant.json") and json.load(open(out + "/live_plant.json"))["final"]):
        time.sleep(0.05)
    json.dump({"periods": 300, "joints": [], "arbitration": {"events": []}}, open(out + "/report.json", "w"))
    """)


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is not alive
    with open(f"/proc/{pid}/stat") as handle:
        return handle.read().rsplit(")", 1)[1].split()[0] != "Z"


def wait_ready(proc):
    """Until the child has installed its signal handler (it prints 'ready' then)."""
    deadline = time.monotonic() + 20
    while "ready" not in open(proc.log_path).read():
        if time.monotonic() > deadline:
            raise AssertionError(f"{proc.name} never got ready")
        time.sleep(0.02)


def quiet(test):
    """The supervisor's terminal lines go to a buffer (the tests look at what it did, not said)."""
    buffer = io.StringIO()
    for redirect in (contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer)):
        redirect.__enter__()
        test.addCleanup(redirect.__exit__, None, None, None)
    return buffer


class Processes(unittest.TestCase):
    def proc(self, code, name="x"):
        out = launcher_env.scratch(self)
        p = supervision.Proc(name, [sys.executable, "-c", code], os.path.join(out, name + ".log"), out, dict(os.environ))
        self.addCleanup(lambda: p.signal(signal.SIGKILL))
        wait_ready(p)
        return p

    def test_a_child_runs_in_its_own_process_group(self):
        p = self.proc(UNTIL_SIGTERM)
        self.assertEqual(os.getpgid(p.pid), p.pid)
        self.assertNotEqual(os.getpgid(p.pid), os.getpgid(0))
        self.assertEqual(p.stop(), 0)

    def test_one_that_ignores_sigterm_is_killed_after_the_grace(self):
        p = self.proc(IGNORES_SIGTERM)
        self.assertEqual(p.stop(grace=0.3), -signal.SIGKILL)
        self.assertFalse(alive(p.pid))

    def test_a_stopped_one_is_continued_so_that_it_can_end(self):
        p = self.proc(UNTIL_SIGTERM)
        os.killpg(p.pid, signal.SIGSTOP)
        time.sleep(0.1)
        self.assertTrue(p.stopped())
        self.assertEqual(p.stop(grace=5.0), 0)


def supervisor(test, out, settle=1000):
    quiet(test)
    args = argparse.Namespace(clock="lockstep", status_interval=0.0, settle=settle, discovery_timeout=1.0,
                              controller="fadsc", trajectory=1, disturbance="on", set=[], fault=[],
                              failover_after=None, controller_vendor="fastdds", deadline_fraction=None)
    d = launch_commands.Deployment(build_dir="/nonexistent", scenario="/s.yaml", topics="/t.yaml", domain=189,
                                   ids=[1, 2, 3], out=out, plant_status=os.path.join(out, "live_plant.json"))
    os.makedirs(os.path.join(out, "swap-requests"), exist_ok=True)
    env = dict(os.environ)
    sup = supervision.Supervisor(args, d, launch_commands.NodeCommands(args, d),
                                 {role: env for role in launch_commands.ROLE_NODE}, out, ["dsc", "fadsc", "ctc"])

    def kill_everything():
        for p in sup.procs.values():
            p.signal(signal.SIGKILL)
    test.addCleanup(kill_everything)
    return sup


def spec(name, code, *argv, kind=None, controller_id=None):
    return launch_commands.StartSpec(name, [sys.executable, "-c", code, *argv], name, kind, controller_id)


class TheSupervisionLoop(unittest.TestCase):
    def test_a_run_supervised_to_its_end_and_torn_down(self):
        out = launcher_env.scratch(self)
        sup = supervisor(self, out)
        # A malformed request in the folder before the run: refused with a reply, the run goes on.
        requests = os.path.join(out, "swap-requests")
        with open(os.path.join(requests, "1.request.json"), "w") as handle:
            handle.write('{"to": "dsc", "settle": "abc"}')
        with open(os.path.join(requests, "2.request.json"), "w") as handle:
            handle.write('["dsc"]')
        sup.start(spec("monitor", MONITOR, out))
        sup.start(spec("trajgen", UNTIL_SIGTERM))
        sup.start(spec("controller", UNTIL_SIGTERM, kind="fadsc", controller_id=1))
        sup.start(spec("plant", PLANT, os.path.join(out, "live_plant.json")))
        pids = json.load(open(os.path.join(out, "pids.json")))
        self.assertEqual(pids["controllers"][0]["kind"], "fadsc")
        self.assertEqual(pids["plant"], sup.plant.pid)
        sup.supervise(time.monotonic() + 60)
        # The monitor's code is collected in the teardown: it ends after the launcher's record
        # (launch.json), which the teardown writes (docs/report-schema.md "One run record").
        self.assertEqual(sup.codes, {"plant": 0})
        teardown.stop_everything(sup.procs, sup.codes, sup.plant_lost, monitor_grace_s=1.0)
        self.assertEqual(sup.codes, {"plant": 0, "monitor": 0, "trajgen": 0, "controller": 0})
        self.assertEqual(teardown.exit_status(sup.codes, sup.failures, []), 0)
        for p in sup.procs.values():
            self.assertFalse(alive(p.pid), p.name)
        first = json.load(open(os.path.join(requests, "1.done.json")))
        self.assertIn("1.request.json: 'settle': must be an integer >= 1, got 'abc'", first["result"])
        second = json.load(open(os.path.join(requests, "2.done.json")))
        self.assertIn("must be a JSON object", second["result"])
        self.assertTrue(os.path.exists(os.path.join(requests, "1.accepted.json")))
        self.assertEqual(sup.controller_records()[0]["stopped_by_launcher"], True)

    def test_a_child_that_fails_on_its_own_is_reported_and_counts(self):
        out = launcher_env.scratch(self)
        sup = supervisor(self, out)
        sup.start(spec("trajgen", "import sys; print('[2026-01-01 00:00:00.000] [error] scara_trajgen: bad'); "
                                  "sys.exit(2)"))
        sup.start(spec("plant", "import time; time.sleep(0.5)"))
        sup.start(spec("monitor", "pass"))
        sup.supervise(time.monotonic() + 60)
        self.assertEqual(sup.failures, [(sup.procs["trajgen"].label(), 2)])
        self.assertTrue(sup.plant_lost, "the plant ended without a final status")
        teardown.stop_everything(sup.procs, sup.codes, sup.plant_lost, monitor_grace_s=1.0)
        self.assertEqual(sup.codes["trajgen"], 2)
        self.assertEqual(teardown.exit_status(sup.codes, sup.failures, []), 1)
        from scara_deploy.run_summary import last_error_line
        self.assertEqual(last_error_line(sup.procs["trajgen"].log_path), "scara_trajgen: bad")

    def test_the_wall_deadline_ends_the_supervision(self):
        out = launcher_env.scratch(self)
        sup = supervisor(self, out)
        sup.start(spec("monitor", UNTIL_SIGTERM))
        sup.start(spec("plant", UNTIL_SIGTERM))
        started = time.monotonic()
        sup.supervise(started + 0.5)
        self.assertLess(time.monotonic() - started, 30)
        teardown.stop_everything(sup.procs, sup.codes, sup.plant_lost, monitor_grace_s=0.5)
        self.assertEqual(sup.codes["plant"], -1, "a plant still running at the end has failed")


if __name__ == "__main__":
    unittest.main()
