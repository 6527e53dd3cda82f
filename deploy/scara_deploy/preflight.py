"""The check before anything starts: `scara_inproc --check` with the run's options (deploy/launch,
deploy/node). A refusal names file, key and rule; the caller exits 2 (docs/exit-codes.md)."""
import json
import subprocess

from . import exit_codes
from . import launch_commands
def check(args, exe, scenario_path, repo, prog="deploy/launch"):
    """scara_inproc --check with the run's options: the resolved run (JSON), or refuse with its
    message (exit 2). Nothing has been started yet."""
    command = launch_commands.check_command(exe, args, repo, scenario_path)
    try:
        result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.SubprocessError) as error:
        exit_codes.refuse(prog, f"could not run {exe} --check: {error}")
    if result.returncode != 0:
        prefix = "scara_inproc --check: "
        lines = [line[len(prefix):] if line.startswith(prefix) else line
                 for line in result.stderr.splitlines() if line.strip()]
        exit_codes.refuse(prog, "\n  ".join(lines) + "\n  (refused before any process started)"
                          if lines else f"{exe} --check failed ({result.returncode}) without a message")
    try:
        return json.loads(result.stdout)
    except ValueError:
        exit_codes.refuse(prog, f"{exe} --check printed no JSON: {result.stdout!r}")
