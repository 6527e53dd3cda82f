#!/usr/bin/env python3
"""deploy/dashboard and deploy/launch --dashboard refuse bad input before anything starts, naming
the input and the rule (ctest label dashboard; docs/dashboard.md). No DDS entity is created: every
case fails before the feed starts."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(*argv, timeout=60):
    return subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=timeout, cwd=REPO)


class Refusals(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="scara-dashboard-refusals-")

    def tearDown(self):
        self.dir.cleanup()

    def test_a_run_folder_that_does_not_exist(self):
        r = run("deploy/dashboard", "--run", "/nonexistent/run")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("deploy/dashboard: --run /nonexistent/run: not a folder", r.stderr)

    def test_a_folder_without_a_deployment(self):
        r = run("deploy/dashboard", "--run", self.dir.name, "--wait", "0.2")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("no deployment there (no pids.json with its scenario within 0.2 s", r.stderr)

    def test_a_port_out_of_range(self):
        r = run("deploy/dashboard", "--run", self.dir.name, "--port", "70000")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--port 70000: must be 0 … 65535", r.stderr)

    def test_a_port_already_taken_is_named(self):
        with open(os.path.join(self.dir.name, "pids.json"), "w") as handle:
            json.dump({"launcher": os.getpid(), "domain": 231, "clock": "lockstep",
                       "scenario": os.path.join(REPO, "deploy", "scenarios", "default.yaml"),
                       "topics": os.path.join(REPO, "deploy", "dds", "topics.yaml"), "controllers": []}, handle)
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen()
            port = taken.getsockname()[1]
            r = run("deploy/dashboard", "--run", self.dir.name, "--port", str(port))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(f"--port {port}: cannot listen on 127.0.0.1:{port}: Address already in use", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir.name, "dashboard_feed.log")), "the feed started")

    def test_launch_refuses_a_bad_port_and_inproc_before_starting_anything(self):
        out = os.path.join(self.dir.name, "out")
        for argv, words in ((["--dashboard", "-1"], "--dashboard: the port must be in 0..65535, got -1"),
                            (["--inproc", "--dashboard"], "multi-process only; not with --inproc")):
            r = run("deploy/launch", *argv, "--out", out)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(words, r.stderr)
            self.assertFalse(os.path.exists(out), "a refused run made its folder")


if __name__ == "__main__":
    unittest.main()
