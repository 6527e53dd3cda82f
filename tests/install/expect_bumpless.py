#!/usr/bin/env python3
"""expect_bumpless.py RUN_DIR SCENARIO_DIR

The bumpless bound of tests/dds/bumpless_checks.hpp, for a run made by the installed launcher
(Install.PluginExample): every switch's smoothness.ratio is at most 1 on every joint; on joint 4
the ratio may exceed 1 only if the largest |dtau| after the switch is within the stick-slip bound
f_s - f_c of SCENARIO_DIR/default.yaml (84 N m; why: joint4_stick_slip_bound in that header and
docs/deployment.md "Bumpless under real timing"). Prints each switch; exits 1 naming the first
that breaks the bound.
"""
import json
import os
import sys

import yaml


def joint4_stick_slip_bound(scenario_dir):
    with open(os.path.join(scenario_dir, "default.yaml"), encoding="utf-8") as f:
        friction = yaml.safe_load(f)["plant"]["friction"]
    return float(friction["static"][3]) - float(friction["coulomb"][3])


def main(run_dir, scenario_dir):
    report = json.load(open(os.path.join(run_dir, "report.json"), encoding="utf-8"))
    bound = joint4_stick_slip_bound(scenario_dir)
    for e in report["arbitration"]["events"]:
        s = e["smoothness"]
        print(f"{e['kind']} {e['from_kind']} -> {e['to_kind']} at period {e['period']}: ratio {s['ratio']}, "
              f"largest |dtau| after {s['max_change_after_switch']}, joint 4's stick-slip bound {bound:.3f}")
        for j in range(4):
            ratio, after = s["ratio"][j], s["max_change_after_switch"][j]
            if ratio is None or (ratio > 1.0 and not (j == 3 and after <= bound)):
                print(f"expect_bumpless: {e['kind']} at period {e['period']}: joint {j + 1} ratio {ratio}, largest "
                      f"|dtau| {after} against the laws' level {s['level'][j]}", file=sys.stderr)
                return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
