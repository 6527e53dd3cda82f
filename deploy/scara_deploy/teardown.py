"""The end of a multi-process run: stop every child in a safe order, collect the exit codes, hand
the launcher's record (launch.json) to the monitor and decide the launcher's own exit status
(docs/exit-codes.md). The decisions are pure functions (tests/launcher); the stop_* functions,
`write_launch_record` and `report_or_stand_in` do the I/O.

Order: the plant first (it then publishes its final figures), the controllers and trajgen, then
launch.json, the monitor last (it writes report.json once, with the plant's figures and that
record); each by its own process group. report.json is written only by the report library
(scara_monitor, or scara_monitor --stand-in when the monitor died), never here.
"""
import os
import subprocess
import sys

from .exit_codes import FAILED, OK, SAFE_STOP
from .json_files import read_json, try_write_json

LAUNCH_RECORD = "launch.json"


def stop_order(names):
    """Process names in the order they are stopped: plant, the others in start order, monitor."""
    names = list(names)
    return (["plant"] if "plant" in names else []) + [n for n in names if n not in ("plant", "monitor")] + \
        (["monitor"] if "monitor" in names else [])


def code_after_stop(name, is_controller, was_running, expected, code):
    """The exit code that counts for a process at teardown. One that had ended by itself counts
    with its own code, unless we had asked it to stop. One we stop now: exiting 0 on SIGTERM is the
    clean shutdown of controllers and trajgen, which run until told; plant and monitor end by
    themselves, so one still running at the end has failed (-1 if it still exited 0)."""
    if not was_running:
        return 0 if expected else code
    return code if (is_controller or name == "trajgen") else (code or -1)


def stop_all_but_monitor(procs, codes):
    """Stops every process of `procs` (name -> Proc) but the monitor, in stop_order; fills `codes`
    (name -> code) for those without one."""
    for name in stop_order(procs):
        if name != "monitor":
            _stop(procs[name], name, codes)
    return codes


def stop_monitor(procs, codes, plant_lost, monitor_grace_s=15.0):
    """Lets the monitor end by itself (it does once it has the plant's final figures, its
    stragglers and the launcher's record), then stops it. Without the plant's final figures
    (`plant_lost`) it is stopped at once: they cannot come."""
    proc = procs.get("monitor")
    if proc is None:
        return codes
    if proc.poll() is None and not plant_lost:
        try:
            proc.popen.wait(timeout=monitor_grace_s)
        except subprocess.TimeoutExpired:
            pass
    _stop(proc, "monitor", codes)
    return codes


def _stop(proc, name, codes):
    was_running = proc.poll() is None
    code = proc.stop()
    if name not in codes:
        codes[name] = code_after_stop(name, proc.id is not None, was_running, proc.expected, code)


def stop_everything(procs, codes, plant_lost, monitor_grace_s=15.0):
    """Every process in stop_order: the others, then the monitor."""
    stop_all_but_monitor(procs, codes)
    return stop_monitor(procs, codes, plant_lost, monitor_grace_s)


def exit_status(codes, failures, interrupted):
    """0: every process ended well. 3: the plant stopped the loop safely (divergence, latched
    command loss) and nothing else failed, as scara_inproc exits for the same run. 1: anything else
    failed or the run was interrupted (a controller that died counts, even when a standby took over)."""
    failed = {name: code for name, code in codes.items() if code != 0}
    if not failed and not failures and not interrupted:
        return OK
    if not interrupted and not failures and failed == {"plant": SAFE_STOP}:
        return SAFE_STOP
    return FAILED


def scripted_outcomes(scripted, live):
    """The launcher's view of each --swap-at: done when the plant's record has a swap to its id."""
    outcomes = []
    for swap in scripted:
        event = next((e for e in live.get("events", []) if e.get("to") == swap["to_id"]), None)
        outcome = {**swap, "result": "done" if event else "not done: no swap to this id in the plant's record"}
        if event:
            outcome.update(by=event.get("kind"), period=event.get("period"), from_id=event.get("from"))
        outcomes.append(outcome)
    return outcomes


def launch_record(live, controllers, swaps_done, failures, interrupted):
    """The launcher's record of a run (OUT/launch.json, docs/report-schema.md "The launcher's
    record"): what only the launcher knows. The monitor folds it into report.json with the one report
    library (scara/monitor/report.hpp add_launch_record); the launcher never writes report.json.
    `controllers`: dicts id, kind, pid, exit, stopped_by_launcher, in start order."""
    return {"processes": {"controllers": controllers,
                          "failed": [{"process": label, "exit": code} for label, code in failures],
                          "interrupted_by_signal": interrupted[-1] if interrupted else None},
            "launcher_swaps": swaps_done,
            "plant_status_final": bool(live.get("final")),
            "plant_status": live}


def write_launch_record(out, record):
    """Writes OUT/launch.json atomically (the monitor waits for it); says so when it cannot."""
    path = os.path.join(out, LAUNCH_RECORD)
    if not try_write_json(path, record):
        print(f"deploy/launch: could not write {path}: report.json will have no \"processes\"", file=sys.stderr,
              flush=True)


def report_or_stand_in(out, stand_in_command, env=None, cwd=None):
    """The run's report.json as the monitor wrote it; when it wrote none (it died), the stand-in that
    `stand_in_command` (scara_monitor --stand-in: the same report library) writes from the plant's
    status file and the trace. None when there is neither."""
    path = os.path.join(out, "report.json")
    report = read_json(path)
    if report is not None:
        return report
    result = subprocess.run(stand_in_command, env=env, cwd=cwd, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        print(f"deploy/launch: the stand-in report failed ({result.returncode}): {result.stderr.strip()}",
              file=sys.stderr, flush=True)
    return read_json(path)
