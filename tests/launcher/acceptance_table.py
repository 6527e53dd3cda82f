"""The multi-process job ends with the same tracking table as --inproc: scara_inproc prints it in
C++ (print_summary), the launcher renders it from report.json (deploy/scara_deploy/run_summary.py). Both are
compared here, line by line, for a real in-process run."""
import json
import os
import subprocess
import unittest

import launcher_env
from scara_deploy import run_summary as results


class SameTableInBothModes(unittest.TestCase):
    def setUp(self):
        launcher_env.require_build(self)

    def run_inproc(self, *options):
        out = os.path.join(launcher_env.scratch(self), "run")
        result = subprocess.run([launcher_env.inproc_exe(), "--scenario-dir",
                                 os.path.join(launcher_env.REPO, "deploy", "scenarios"), "--duration", "0.5",
                                 "--out", out, *options], capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "report.json")) as handle:
            return result.stdout.splitlines(), json.load(handle), out

    def test_the_launchers_table_is_scara_inprocs(self):
        for options in ([], ["--controller", "dsc", "--trajectory", "2", "--disturbance", "off"]):
            with self.subTest(options=options):
                printed, report, out = self.run_inproc(*options)
                table = results.tracking_table(report)
                start = printed.index(table[0])
                self.assertEqual(printed[start:start + len(table)], table)
                self.assertEqual(len(table), 5)
                self.assertEqual(printed[0], results.run_header(report))
                # The multi-process summary carries the same lines, from the same fields.
                summary = results.multiprocess_summary(dict(report, clock="lockstep", lost_samples=0), out, 189)
                self.assertEqual(summary[1:6], table)
                self.assertEqual(summary[0], printed[0].replace("clock inproc", "clock lockstep"))


if __name__ == "__main__":
    unittest.main()
