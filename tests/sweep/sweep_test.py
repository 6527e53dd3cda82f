"""deploy/sweep end to end against this build's scara_inproc: the table holds what a direct run of
the same inputs reports, a rerun skips what is done, bad input is refused before any run, the
Monte Carlo arms are reproducible from the seed and differ from the nominal plant, and the plots
are drawn. Short runs (0.3 s) so that the whole file takes seconds."""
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
SWEEP = os.path.join(REPO, "deploy", "sweep")
INPROC = os.path.join(BUILD, "components", "inproc", "scara_inproc")


def sweep(*args):
    return subprocess.run([sys.executable, SWEEP, "--build-dir", BUILD, "--duration", "0.3", *args],
                          capture_output=True, text=True, timeout=300)


def rows(out):
    with open(os.path.join(out, "runs.csv")) as f:
        return list(csv.DictReader(f))


class Sweep(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sweep-test-")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def test_a_grid_row_is_what_a_direct_run_of_the_same_inputs_reports(self):
        out = os.path.join(self.dir, "grid")
        r = sweep("--controller", "fadsc", "--controller", "dsc", "--grid", "controllers.fadsc.c1=0.5,2",
                  "--grid", "controllers.dsc.c2=30,50", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        table = rows(out)
        self.assertEqual(len(table), 2 * 2 * 2)
        for figure in ("mape", "iae", "iae_mean", "tau_rms", "tau_tv"):
            for j in range(1, 5):
                self.assertIn(f"{figure}_j{j}", table[0])
        row = next(t for t in table if t["controller"] == "fadsc" and t["controllers.fadsc.c1"] == "2"
                   and t["controllers.dsc.c2"] == "30")
        direct = os.path.join(self.dir, "direct")
        subprocess.run([INPROC, "--scenario", os.path.join(REPO, "deploy", "scenarios", "default.yaml"),
                        "--controller", "fadsc", "--duration", "0.3", "--set", "controllers.fadsc.c1=2",
                        "--set", "controllers.dsc.c2=30", "--out", direct, "--quiet"], check=True)
        with open(os.path.join(direct, "report.json")) as f:
            report = json.load(f)
        for j in range(4):
            self.assertEqual(float(row[f"mape_j{j + 1}"]), report["joints"][j]["mape"])
            self.assertEqual(float(row[f"tau_tv_j{j + 1}"]), report["joints"][j]["tau_tv_per_s"])
        self.assertIn("8 runs (8 ran, 0 kept", r.stdout)
        for png in ("heatmap.png", "pareto.png"):
            with open(os.path.join(out, png), "rb") as f:
                self.assertEqual(f.read(4), b"\x89PNG", png)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(sum(g["runs"] for g in summary["groups"]), 8)

    def test_a_rerun_into_the_same_folder_skips_what_is_done(self):
        out = os.path.join(self.dir, "resume")
        args = ("--controller", "fadsc", "--grid", "controllers.fadsc.c2=40,50,60", "--out", out, "--no-plots")
        self.assertEqual(sweep(*args).returncode, 0)
        first = rows(out)
        again = sweep(*args)
        self.assertIn("3 runs (0 ran, 3 kept", again.stdout)
        shutil.rmtree(os.path.join(out, "runs", sorted(os.listdir(os.path.join(out, "runs")))[0]))
        third = sweep(*args)
        self.assertIn("3 runs (1 ran, 2 kept", third.stdout)
        self.assertEqual(rows(out), first)

    def test_bad_input_is_refused_naming_it_before_any_run(self):
        cases = ((["--grid", "controllers.fadsc.nope=1,2"], "controllers.fadsc.nope"),
                 (["--grid", "controllers.fadsc.c2=50,abc"], "must be a number, got 'abc'"),
                 (["--vary", "controllers.fadsc.c2=60:40"], "LOW must be < HIGH"),
                 (["--vary", "controllers.fadsc.c2=1"], "KEY=LOW:HIGH"),
                 (["--controller", "pid"], "pid"),
                 (["--draws", "2", "--spread", "150"], "spread must be in [0, 100)"))
        for extra, needle in cases:
            out = os.path.join(self.dir, "refused")
            r = sweep(*extra, "--out", out)
            self.assertEqual(r.returncode, 2, (extra, r.stdout, r.stderr))
            self.assertIn(needle, r.stderr, extra)
            self.assertFalse(os.path.exists(out), f"{extra}: wrote {out} although refused")
        study = os.path.join(self.dir, "study.yaml")
        with open(study, "w") as f:
            f.write("controllers: [fadsc]\ngrid: {controllers.fadsc.c2: [40]}\nbogus: 1\n")
        r = sweep("--study", study, "--out", os.path.join(self.dir, "refused"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown field 'bogus'", r.stderr)

    def test_monte_carlo_arms_are_reproducible_from_the_seed_and_differ_from_the_nominal_plant(self):
        a, b = os.path.join(self.dir, "a"), os.path.join(self.dir, "b")
        for out in (a, b):
            r = sweep("--draws", "3", "--spread", "20", "--seed", "7", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(rows(a), rows(b))
        table = rows(a)
        self.assertEqual(sorted({t["draw"] for t in table}), ["0", "1", "2"])
        self.assertEqual({t["seed"] for t in table}, {"7"})
        dsc = [t for t in table if t["controller"] == "dsc"]
        self.assertEqual(len({t["mape_j1"] for t in dsc}), 3, "every arm is a different plant")
        nominal = os.path.join(self.dir, "nominal")
        subprocess.run([INPROC, "--scenario", os.path.join(REPO, "deploy", "scenarios", "default.yaml"),
                        "--controller", "dsc", "--duration", "0.3", "--out", nominal, "--quiet"], check=True)
        with open(os.path.join(nominal, "report.json")) as f:
            self.assertNotIn(json.load(f)["joints"][0]["mape"], [float(t["mape_j1"]) for t in dsc])
        with open(os.path.join(a, "boxplot.png"), "rb") as f:
            self.assertEqual(f.read(4), b"\x89PNG")


if __name__ == "__main__":
    unittest.main()
