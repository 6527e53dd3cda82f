#!/usr/bin/env python3
"""The dashboard in a browser (ctest label dashboard; docs/dashboard.md).

A lockstep deployment with --dashboard (FADSC active, a DSC standby, both silent in periods
1000-1002: three misses) is opened in Debian's headless
chromium (drive_page.mjs, playwright-core): the page gets data, every plot has points, the three misses show by source, the
controller table shows the active controller, an id that is not running and a law that is not
registered are refused with deploy/swap's own reasons, a click swaps to the standby, "start & swap"
starts a new FADSC controller and swaps to it, and both swaps are then in
report.json (the launcher's record of it and the plant's event). Screenshots go into the run folder.
Then the page shows the whole run, the launcher keeps it up until SIGINT, and exits with the run's
status; no process of the run is left. Every request of the page went to the dashboard itself.
Domain 176.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

from dashboard_tests import stop_group

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOMAIN = 176


def alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False


class DashboardPageTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="scara-dashboard-test-")
        self.out = os.path.join(self.dir, "run")
        self.launcher = None

    def tearDown(self):
        stop_group(self.launcher)
        keep = os.environ.get("SCARA_DASHBOARD_KEEP")
        if keep:  # docs/dashboard.md's screenshot comes from here
            os.makedirs(keep, exist_ok=True)
            for name in ("dashboard.png", "dashboard-run.png"):
                if os.path.isfile(os.path.join(self.out, name)):
                    shutil.copy(os.path.join(self.out, name), keep)
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_the_page_shows_the_loop_and_swaps_to_the_standby(self):
        log = open(os.path.join(self.dir, "launch.log"), "wb")
        self.launcher = subprocess.Popen(
            [sys.executable, os.path.join(REPO, "deploy", "launch"), "--clock", "lockstep", "--duration", "60",
             "--controller", "fadsc", "--standby", "dsc", "--domain", str(DOMAIN), "--out", self.out,
             "--dashboard", "0", "--status-interval", "0", "--fault", "silent:1@1000+3",
             "--fault", "silent:2@1000+3"],
            stdout=log, stderr=subprocess.STDOUT, cwd=REPO, start_new_session=True)
        log.close()
        info_path = os.path.join(self.out, "dashboard.json")
        deadline = time.monotonic() + 60
        while not os.path.isfile(info_path) and time.monotonic() < deadline and self.launcher.poll() is None:
            time.sleep(0.1)
        self.assertTrue(os.path.isfile(info_path), self.launch_log())
        with open(info_path) as handle:
            info = json.load(handle)
        self.assertTrue(info["url"].startswith("http://127.0.0.1:"), info)
        # Lockstep has no deadline to protect, and its monitor's CPU also runs the standby: a browser
        # pinned there starved the DSC standby so that it never caught up to be promoted (deploy/swap
        # timed out after 60 s). The browser is left to the OS here (docs/dashboard.md).
        drive = subprocess.run(["node", os.path.join(REPO, "tests", "dashboard", "drive_page.mjs"), info["url"],
                                self.out, "2"], capture_output=True, text=True, timeout=400)
        lines = [line for line in drive.stdout.splitlines() if line.startswith("{")]
        self.assertTrue(lines, f"drive_page.mjs printed nothing: {drive.stdout}\n{drive.stderr}")
        seen = json.loads(lines[-1])
        self.assertTrue(seen["ok"], f"{seen}\n{drive.stderr}\n{self.launch_log()}")
        self.assertEqual(seen["active_row"]["id"], 1)
        # silent:1 and silent:2 @1000+3: three periods nobody answered while id 1 was active: the loop's
        # misses (a late active's period that a standby served is no miss).
        self.assertEqual(seen["miss_sources"], [["1", "0", "3"]])
        self.assertIn("source id 1", seen["miss_series"])
        self.assertIn("deploy/swap: --to-id 7: no running controller has that id", seen["refusals"]["id 7"])
        self.assertIn("deploy/swap: --to pid: not a registered control law", seen["refusals"]["law pid"])
        self.assertTrue(seen["swap_ok"], seen["swap_message"])
        self.assertIn("-> id 2 (dsc)", seen["swap_message"])
        self.assertIn("done: id 2 (dsc) -> id 3 (fadsc)", seen["start_message"])
        self.assertIn("the old process is stopped", seen["start_message"])
        self.assertTrue(all(n > 0 for n in seen["points"].values()), seen["points"])
        self.assertTrue(all(n > 0 for n in seen["whole_run_points"].values()), seen["whole_run_points"])
        self.assertTrue(seen["run_state"].startswith("ended: completed"), seen["run_state"])
        self.assertEqual(seen["off_host_requests"], [], "the page asked for something the dashboard does not serve")
        self.assertTrue(any("swap" in e and "1 (fadsc) → 2 (dsc)" in e for e in seen["events"]), seen["events"])
        for name in ("dashboard.png", "dashboard-run.png"):
            self.assertGreater(os.path.getsize(os.path.join(self.out, name)), 10000, name)
        # The swap is in report.json: the launcher's record and the plant's event.
        with open(os.path.join(self.out, "report.json")) as handle:
            report = json.load(handle)
        launcher_swaps = report["arbitration"]["launcher_swaps"]
        self.assertTrue(any(s.get("to_id") == 2 and s.get("result") == "done" for s in launcher_swaps), launcher_swaps)
        self.assertTrue(any(s.get("to_id") == 3 and s.get("to") == "fadsc" and s.get("result") == "done"
                            for s in launcher_swaps), launcher_swaps)
        self.assertTrue(any(s["to"] == 2 and s["from"] == 1 for s in report["arbitration"]["swaps"]),
                        report["arbitration"]["swaps"])
        self.assertEqual(report["lost_samples"], 0)
        self.assertEqual(report["deadline_misses"], 3)
        # The page stays up after the run until SIGINT; then the launcher exits with the run's status.
        with open(os.path.join(self.out, "pids.json")) as handle:
            pids = json.load(handle)
        self.assertTrue(alive(info["pid"]), "the dashboard went away after the run")
        os.kill(self.launcher.pid, signal.SIGINT)
        self.assertEqual(self.launcher.wait(timeout=60), 0, self.launch_log())
        started = [pids[k] for k in ("monitor", "trajgen", "plant")] + [c["pid"] for c in pids["controllers"]]
        for pid in started + [info["pid"]]:
            self.assertFalse(alive(pid), f"pid {pid} outlived the launcher")
        self.assertIn("dashboard stopped (signal 2)", self.launch_log())

    def launch_log(self):
        with open(os.path.join(self.dir, "launch.log"), errors="replace") as handle:
            return handle.read()[-4000:]


if __name__ == "__main__":
    unittest.main()
