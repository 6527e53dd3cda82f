"""One in-process run of a study (deploy/sweep, deploy/tune): the scenario it loads, its
scara_inproc command line, the check before any run starts, and the figures of its report."""
import os
import subprocess

from scara_deploy import exit_codes
from scara_deploy import launch_commands


def scenario_arguments(name, repo, prog):
    """scara_inproc's --scenario arguments for a scenario name or file, as deploy/launch reads it;
    refuses (exit 2) a missing file."""
    path = launch_commands.scenario_file(name, repo)
    if not os.path.isfile(path):
        exit_codes.refuse(prog, f"--scenario: no scenario file {path}")
    return ["--scenario", path]


def scenario_value(path, key):
    """The value of a dotted key (`controllers.fadsc.c1`) in the scenario file at `path`, as written
    there, or None when the file has no such key. Needs PyYAML (python3-yaml)."""
    import yaml
    with open(path) as handle:
        node = yaml.safe_load(handle)
    for part in key.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def inproc_argv(exe, scenario_args, run):
    """scara_inproc's argv for `run` {controller, trajectory, duration, set [KEY=VALUE]}, without --out."""
    argv = [exe] + scenario_args + ["--controller", run["controller"], "--trajectory", str(run["trajectory"]),
                                    "--quiet", "--no-trace"]
    if run["duration"] is not None:
        argv += ["--duration", repr(float(run["duration"]))]
    for text in run["set"]:
        argv += ["--set", text]
    return argv


def check(exe, scenario_args, run, what, prog):
    """scara_inproc --check of `run`; refuses (exit 2) naming `what` and scara_inproc's reason."""
    argv = [a for a in inproc_argv(exe, scenario_args, run) if a not in ("--quiet", "--no-trace")] + ["--check"]
    result = subprocess.run(argv, capture_output=True, text=True)
    if result.returncode != 0:
        message = result.stderr.strip().replace("scara_inproc --check: ", "")
        exit_codes.refuse(prog, f"{what}: {message}")
