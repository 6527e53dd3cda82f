#!/usr/bin/env python3
"""A realtime run with the dashboard page open loses no sample (ctest label dashboard;
docs/dashboard.md): deploy/launch --clock realtime --duration 10 --dashboard 0, the page open in
headless chromium for the whole run (open_page.mjs), once alone and once beside `stress-ng --cpu 2`.
Asserts behaviour, never speed: the monitor's report is complete with 0 lost samples, the page was
live and showed the whole run, and the launcher exits 0 after SIGINT. Domains 177 and 174.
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
sys.path.insert(0, os.path.join(REPO, "deploy"))
# The browser runs where the dashboard runs, on the monitor's CPUs, off the loop's (docs/dashboard.md).
from scara_deploy import placement  # noqa: E402


class DashboardRealtimeTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="scara-dashboard-rt-")
        self.procs = []

    def tearDown(self):
        for proc in reversed(self.procs):
            stop_group(proc)
        shutil.rmtree(self.dir, ignore_errors=True)

    def start(self, argv, log):
        with open(os.path.join(self.dir, log), "wb") as handle:
            proc = subprocess.Popen(argv, stdout=handle, stderr=subprocess.STDOUT, cwd=REPO, start_new_session=True)
        self.procs.append(proc)
        return proc

    def log(self, name):
        with open(os.path.join(self.dir, name), errors="replace") as handle:
            return handle.read()[-4000:]

    def run_with_page(self, domain, name):
        out = os.path.join(self.dir, name)
        launcher = self.start([sys.executable, os.path.join(REPO, "deploy", "launch"), "--clock", "realtime",
                               "--duration", "10", "--domain", str(domain), "--out", out, "--dashboard", "0",
                               "--status-interval", "0"], name + ".log")
        info_path = os.path.join(out, "dashboard.json")
        deadline = time.monotonic() + 60
        while not os.path.isfile(info_path) and time.monotonic() < deadline and launcher.poll() is None:
            time.sleep(0.05)
        self.assertTrue(os.path.isfile(info_path), self.log(name + ".log"))
        with open(info_path) as handle:
            url = json.load(handle)["url"]
        page = subprocess.run(placement.taskset_prefix("realtime", "monitor") + ["node", os.path.join(REPO, "tests", "dashboard", "open_page.mjs"), url, "120"],
                              capture_output=True, text=True, timeout=200)
        seen = json.loads([line for line in page.stdout.splitlines() if line.startswith("{")][-1])
        self.assertTrue(seen["ok"], f"{seen}\n{page.stderr}\n{self.log(name + '.log')}")
        with open(os.path.join(out, "report.json")) as handle:
            report = json.load(handle)
        os.kill(launcher.pid, signal.SIGINT)
        self.assertEqual(launcher.wait(timeout=60), 0, self.log(name + ".log"))
        self.assertTrue(report["complete"], report.get("coverage"))
        self.assertEqual(report["periods"], 10000)
        self.assertEqual(report["lost_samples"], 0, report.get("lost_samples_detail"))
        self.assertTrue(all(n > 0 for n in seen["points"].values()), seen["points"])
        return report

    def test_realtime_with_the_page_open_loses_no_sample(self):
        self.run_with_page(177, "alone")

    def test_realtime_with_the_page_open_beside_a_cpu_hog_loses_no_sample(self):
        self.start(["stress-ng", "--cpu", "2", "--timeout", "300"], "stress.log")
        time.sleep(1.0)
        self.run_with_page(174, "hog")


if __name__ == "__main__":
    unittest.main()
