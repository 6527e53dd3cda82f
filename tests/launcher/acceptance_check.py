"""scara_inproc --check: the run's own validation, without running. The resolved run as JSON on
stdout and exit 0, or the error naming file, key and rule and exit 2; it writes nothing."""
import json
import os
import subprocess
import unittest

import yaml

import launcher_env

SCENARIOS = os.path.join(launcher_env.REPO, "deploy", "scenarios")


def check(test, *options):
    out = os.path.join(launcher_env.scratch(test), "out")
    result = subprocess.run([launcher_env.inproc_exe(), "--check", "--scenario-dir", SCENARIOS, "--out", out,
                             *options], capture_output=True, text=True, timeout=60)
    test.assertFalse(os.path.exists(out), "--check wrote its --out folder")
    return result


class Check(unittest.TestCase):
    def setUp(self):
        launcher_env.require_build(self)

    def test_the_resolved_run(self):
        with open(os.path.join(SCENARIOS, "default.yaml")) as handle:
            scenario = yaml.safe_load(handle)
        result = check(self, "--standby", "dsc", "--swap-at", "0.5:ctc", "--settle", "100", "--fault", "nan:2@10+3")
        self.assertEqual(result.returncode, 0, result.stderr)
        resolved = json.loads(result.stdout)
        self.assertEqual(resolved["duration_s"], scenario["duration_s"], "the scenario's duration")
        self.assertEqual(resolved["control_period_s"], scenario["control_period_s"])
        self.assertEqual(resolved["periods"], round(scenario["duration_s"] / scenario["control_period_s"]))
        self.assertEqual([(c["id"], c["kind"]) for c in resolved["controllers"]], [(1, "fadsc"), (2, "dsc"), (3, "ctc")])
        swap = resolved["controllers"][2]
        self.assertEqual((swap["first_period"], swap["promote_at"]), (500, 600))
        self.assertEqual(resolved["faults"], ["nan:2@10+3"])
        self.assertEqual(resolved["swaps"], [{"at_s": 0.5, "kind": "ctc"}], "the one parse deploy/launch takes")

    def test_duration_given(self):
        result = check(self, "--duration", "2.5")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(json.loads(result.stdout)["duration_s"], 2.5)

    def test_a_bad_override_names_file_key_and_rule(self):
        result = check(self, "--set", "controllers.fadsc.k=abc")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stdout, "")
        self.assertIn(os.path.join(SCENARIOS, "default.yaml"), result.stderr)
        self.assertIn("key 'controllers.fadsc.k': must be a number, got 'abc'", result.stderr)

    def test_a_bad_command_line_is_a_2_as_well(self):
        for options in (["--trajectory", "3"], ["--controller", "pid"], ["--no-such-option"]):
            with self.subTest(options=options):
                self.assertEqual(check(self, *options).returncode, 2)

    def test_a_bad_swap_and_a_bad_fault(self):
        result = check(self, "--swap-at", "x:dsc")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--swap-at 'x:dsc': T must be a number of seconds", result.stderr)
        result = check(self, "--fault", "silent:1@5")
        self.assertEqual(result.returncode, 2)
        self.assertIn("silent:1@5", result.stderr)


if __name__ == "__main__":
    unittest.main()
