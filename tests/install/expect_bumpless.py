#!/usr/bin/env python3
"""expect_bumpless.py RUN_DIR SCARA_INPROC SCENARIO_DIR PLUGIN DURATION LAW...

The bumpless bound of tests/dds/bumpless_checks.hpp, for a run made by the installed launcher
(Install.PluginExample): every switch's smoothness.ratio is at most 1 on joints 1-3; on joint 4 the
ratio may exceed 1 only if the largest |dtau| after the switch is no larger than joint 4's largest
|dtau| elsewhere in the run (periods 1000.., outside [S, S + 500) of every switch S) or in each LAW
applied alone in-process for DURATION seconds (its own stick-slip events, docs/deployment.md).
Prints each switch; exits 1 naming the first that breaks the bound.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile


def torques(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))[1:]
    return [[float(v) for v in r[9:13]] for r in rows if len(r) >= 13]


def joint4_level(tau, switches):
    worst = 0.0
    for k in range(1000, len(tau)):
        if not any(s <= k < s + 500 for s in switches):
            worst = max(worst, abs(tau[k][3] - tau[k - 1][3]))
    return worst


def main(run_dir, inproc, scenario_dir, plugin, duration, *laws):
    report = json.load(open(os.path.join(run_dir, "report.json"), encoding="utf-8"))
    events = report["arbitration"]["events"]
    switches = [e["smoothness"]["switch_period"] for e in events]
    own = joint4_level(torques(os.path.join(run_dir, "trace.csv")), switches)
    with tempfile.TemporaryDirectory() as tmp:
        for law in laws:
            out = os.path.join(tmp, law)
            subprocess.run([inproc, "--law-plugin", plugin, "--scenario-dir", scenario_dir, "--controller", law,
                            "--duration", duration, "--out", out, "--quiet"], check=True)
            own = max(own, joint4_level(torques(os.path.join(out, "trace.csv")), []))
    for e in events:
        s = e["smoothness"]
        print(f"{e['kind']} {e['from_kind']} -> {e['to_kind']} at period {e['period']}: ratio {s['ratio']}, "
              f"joint 4's own level {own:.3f}")
        for j in range(4):
            ratio, after = s["ratio"][j], s["max_change_after_switch"][j]
            if ratio is None or (ratio > 1.0 and not (j == 3 and after <= own)):
                print(f"expect_bumpless: {e['kind']} at period {e['period']}: joint {j + 1} ratio {ratio}, largest "
                      f"|dtau| {after} against the laws' level {s['level'][j]}", file=sys.stderr)
                return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) < 7:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
