"""deploy/tune (issue 29 item 2): the acceptance command improves on its starting point and
writes an identical best.json when run twice with the same seed; its history, its plot and its
refusals of bad input before any run."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build"))
TUNE = os.path.join(REPO, "deploy", "tune")
ACCEPTANCE = ["--controller", "fadsc", "--param", "controllers.fadsc.c1=0.5:10", "--param",
              "controllers.fadsc.c2=20:90", "--evaluations", "30", "--duration", "2", "--seed", "5"]


def scenario_setting():
    """controllers.fadsc.c1 and .c2 of deploy/scenarios/default.yaml."""
    import yaml
    with open(os.path.join(REPO, "deploy", "scenarios", "default.yaml")) as handle:
        fadsc = yaml.safe_load(handle)["controllers"]["fadsc"]
    return {"controllers.fadsc.c1": float(fadsc["c1"]), "controllers.fadsc.c2": float(fadsc["c2"])}


SCENARIO_SETTING = scenario_setting()


def tune(*args, timeout=900):
    return subprocess.run([sys.executable, TUNE, "--build-dir", BUILD, *args], capture_output=True, text=True,
                          timeout=timeout)


class Tune(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="tune-test-")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def test_the_acceptance_command_improves_on_its_start_and_repeats_to_the_bit(self):
        outs = [os.path.join(self.dir, name) for name in ("first", "second")]
        for out in outs:
            result = tune(*ACCEPTANCE, "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
        texts = []
        for out in outs:
            with open(os.path.join(out, "best.json")) as handle:
                texts.append(handle.read())
        self.assertEqual(texts[0], texts[1], "the same seed gave another best.json")
        best = json.loads(texts[0])
        self.assertEqual(best["evaluations"], 30)
        self.assertTrue(best["best"]["feasible"])
        self.assertLess(best["best"]["objective"], best["start"]["objective"])
        # It started from the scenario's own setting.
        self.assertEqual(best["start"]["params"], SCENARIO_SETTING)
        for key, (low, high) in best["bounds"].items():
            self.assertGreaterEqual(best["best"]["params"][key], low)
            self.assertLessEqual(best["best"]["params"][key], high)
        # The objective is the worst MAPE of joints 1-3 over both trajectories, from the figures.
        figures = best["best"]["figures"]
        self.assertEqual(best["best"]["objective"], max(figures[t]["mape"][j] for t in ("1", "2") for j in range(3)))
        with open(os.path.join(outs[0], "history.csv")) as handle:
            history = list(csv.DictReader(handle))
        self.assertEqual(len(history), 30)
        self.assertEqual(min(float(h["objective"]) for h in history), best["best"]["objective"])
        with open(os.path.join(outs[0], "convergence.png"), "rb") as handle:
            self.assertEqual(handle.read(4), b"\x89PNG")

    def test_a_torque_variation_budget_makes_settings_over_it_infeasible(self):
        out = os.path.join(self.dir, "budget")
        result = tune("--controller", "fadsc", "--param", "controllers.fadsc.c1=0.5:10", "--trajectory", "1",
                      "--evaluations", "10", "--duration", "1", "--tv-budget", "1e-6", "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("no feasible setting found", result.stdout)
        with open(os.path.join(out, "best.json")) as handle:
            best = json.load(handle)
        self.assertFalse(best["best"]["feasible"])
        self.assertGreater(best["best"]["objective"], 1e3)

    def test_bad_input_is_refused_naming_it_before_any_run(self):
        cases = [
            (["--param", "controllers.fadsc.c1=3:1"], "--param 'controllers.fadsc.c1=3:1': must be KEY=LOW:HIGH"),
            (["--param", "controllers.fadsc.c1=0.5:10", "--joints", "1,5"], "--joints '1,5'"),
            (["--param", "controllers.fadsc.no_such_key=0:1"], "no_such_key"),
            (["--param", "controllers.fadsc.c1=0.5:10", "--evaluations", "3"], "--evaluations must be >= 5"),
            (["--param", "controllers.fadsc.c1=0.5:10", "--set", "controllers.fadsc.c1=2"], "is a --param"),
        ]
        for extra, message in cases:
            out = os.path.join(self.dir, "bad")
            result = tune("--controller", "fadsc", *extra, "--out", out, timeout=120)
            self.assertEqual(result.returncode, 2, (extra, result.stderr))
            self.assertIn(message, result.stderr, extra)
            self.assertFalse(os.path.exists(os.path.join(out, "best.json")), extra)


if __name__ == "__main__":
    unittest.main()
