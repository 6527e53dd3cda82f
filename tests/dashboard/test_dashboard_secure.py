#!/usr/bin/env python3
"""The dashboard under DDS Security (ctest label dashboard; docs/dashboard.md, docs/security.md).

deploy/security/setup gives the dashboard's feed an identity of its own (CN=dashboard) with a
read-only grant. A secure lockstep run with --dashboard: the feed, with that identity, gets the
loop's data (the page's history has buckets), pids.json names its profile, and the launcher exits 0
after SIGINT. The grant subscribes and publishes nothing, and a participant with that identity
cannot even create a command writer. Domains 230 and 231.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

from dashboard_tests import stop_group
import urllib.request

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build"))


class DashboardSecureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="scara-dashboard-secure-")
        cls.material = os.path.join(cls.dir, "material")
        setup = subprocess.run([sys.executable, os.path.join(REPO, "deploy", "security", "setup"), "--protection",
                                "access-only", cls.material], capture_output=True, text=True, timeout=120)
        cls.setup_error = None if setup.returncode == 0 else setup.stdout + setup.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def setUp(self):
        self.assertIsNone(self.setup_error)
        self.launcher = None

    def tearDown(self):
        stop_group(self.launcher)

    def test_the_grant_is_read_only(self):
        with open(os.path.join(self.material, "permissions.xml")) as handle:
            text = handle.read()
        grant = re.search(r'<grant name="dashboard">(.*?)</grant>', text, re.S)
        self.assertIsNotNone(grant, "no dashboard grant in permissions.xml")
        self.assertNotIn("<publish>", grant.group(1))
        subscribed = re.findall(r"<topic>([^<]+)</topic>", grant.group(1))
        self.assertEqual(sorted(subscribed), ["scara/joint_reference", "scara/joint_state_observed",
                                              "scara/loop_decision", "scara/metrics"])

    def test_the_dashboard_identity_cannot_create_a_command_writer(self):
        rogue = subprocess.run(
            ["env", "FASTRTPS_DEFAULT_PROFILES_FILE=" + os.path.join(self.material, "profiles", "dashboard.xml"),
             os.path.join(BUILD, "tests", "dds", "scara_rogue_commander"), "--dds-config",
             os.path.join(REPO, "deploy", "dds", "topics.yaml"), "--domain", "231"],
            capture_output=True, text=True, timeout=60, cwd=REPO, start_new_session=True)
        self.assertEqual(rogue.returncode, 2, rogue.stdout + rogue.stderr)
        self.assertIn("cannot create a writer on 'scara/torque_command'", rogue.stdout + rogue.stderr)

    def test_a_secure_run_feeds_the_page_with_the_dashboards_own_identity(self):
        out = os.path.join(self.dir, "run")
        log_path = os.path.join(self.dir, "launch.log")
        with open(log_path, "wb") as log:
            self.launcher = subprocess.Popen(
                [sys.executable, os.path.join(REPO, "deploy", "launch"), "--clock", "lockstep", "--duration", "3",
                 "--secure", "--security-dir", self.material, "--domain", "230", "--out", out, "--dashboard", "0",
                 "--status-interval", "0"], stdout=log, stderr=subprocess.STDOUT, cwd=REPO, start_new_session=True)
        deadline = time.monotonic() + 180
        while not os.path.isfile(os.path.join(out, "report.json")) and time.monotonic() < deadline:
            self.assertIsNone(self.launcher.poll(), open(log_path, errors="replace").read()[-3000:])
            time.sleep(0.2)
        with open(os.path.join(out, "dashboard.json")) as handle:
            url = json.load(handle)["url"]
        with open(os.path.join(out, "pids.json")) as handle:
            pids = json.load(handle)
        self.assertEqual(pids["dashboard_profiles"], os.path.join(self.material, "profiles", "dashboard.xml"))
        # The feed ends with the plant's final Metrics; wait for its last frame to be read.
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            with urllib.request.urlopen(url + "api/history", timeout=10) as answer:
                history = json.load(answer)
            if (history.get("feed") or {}).get("type") == "end":
                break
            time.sleep(0.2)
        self.assertEqual((history.get("feed") or {}).get("type"), "end", history.get("feed"))
        self.assertGreater(len(history["buckets"]), 0)
        self.assertGreater(history["feed"]["received"]["states"], 0)
        os.kill(self.launcher.pid, signal.SIGINT)
        self.assertEqual(self.launcher.wait(timeout=60), 0, open(log_path, errors="replace").read()[-3000:])


if __name__ == "__main__":
    unittest.main()
