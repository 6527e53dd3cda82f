"""The end of a multi-process run: stop every child in a safe order, collect the exit codes, merge
the launcher's view into report.json and decide the launcher's own exit status
(docs/exit-codes.md). The decisions are pure functions (tests/launcher); `stop_everything` and
`merge_report` do the I/O.

Order: the plant first (it then publishes its final figures), the controllers and trajgen, the
monitor last (it writes report.json with what it has); each by its own process group.
"""
import os
import subprocess
import sys

from exit_codes import FAILED, OK, SAFE_STOP
from files import read_json, try_write_json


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


def stop_everything(procs, codes, plant_lost, monitor_grace_s=6.0):
    """Stops every process of `procs` (name -> Proc) in stop_order; fills `codes` (name -> code)
    for those without one."""
    for name in stop_order(procs):
        proc = procs[name]
        if name == "monitor" and proc.poll() is None and not plant_lost:
            try:
                proc.popen.wait(timeout=monitor_grace_s)  # it ends by itself once it has the plant's final figures
            except subprocess.TimeoutExpired:
                pass
        was_running = proc.poll() is None
        code = proc.stop()
        if name not in codes:
            codes[name] = code_after_stop(name, proc.id is not None, was_running, proc.expected, code)
    return codes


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


def merged_report(report, live, controllers, swaps_done, failures, interrupted):
    """report.json with the launcher's additions: the controllers' kinds and the processes' fates.
    `report`: the monitor's (whose "arbitration" is the plant's own record, carried by its final
    Metrics over DDS), or None when it wrote none: then the plant's status file stands in, and the
    report says so ("note", "arbitration"."source"). `controllers`: dicts id, kind, pid, exit,
    stopped_by_launcher, in start order."""
    if report is None:
        report = {"complete": False, "periods": live.get("periods"), "deadline_misses": live.get("deadline_misses"),
                  "note": "the monitor wrote no report; figures from the plant's status file"}
    kinds = {c["id"]: c["kind"] for c in controllers}
    arbitration = report.get("arbitration")
    if arbitration is None:
        arbitration = {"final_active_id": live.get("active_controller"),
                       "served_by_standby": live.get("served_by_standby"),
                       "promotion_requests": live.get("promotion_requests"),
                       "events": live.get("events", []),
                       "source": "the plant's status file (its final Metrics never reached the monitor)"}
    else:
        arbitration["source"] = "the plant's final Metrics (DDS)"
    events = [{**event, "from_kind": kinds.get(event["from"]), "to_kind": kinds.get(event["to"])}
              for event in arbitration.get("events", [])]
    arbitration.update({
        "events": events,
        "active_controller_final": arbitration.get("final_active_id"),
        "active_kind_final": kinds.get(arbitration.get("final_active_id")),
        "plant_status_final": bool(live.get("final")),
        "swaps": [e for e in events if e["kind"] == "swap"],
        "failovers": [e for e in events if e["kind"] == "failover"],
        "launcher_swaps": swaps_done,
    })
    report["arbitration"] = arbitration
    report["processes"] = {
        "controllers": controllers,
        "failed": [{"process": label, "exit": code} for label, code in failures],
        "interrupted_by_signal": interrupted[-1] if interrupted else None,
    }
    return report


def merge_report(out, plant_status, controllers, swaps_done, failures, interrupted):
    """Reads, merges and rewrites out/report.json (merged_report); says so when it cannot."""
    path = os.path.join(out, "report.json")
    report = merged_report(read_json(path), read_json(plant_status) or {}, controllers, swaps_done, failures,
                           interrupted)
    if not try_write_json(path, report):
        print(f"deploy/launch: the report below is not in {path} (see the monitor's log)", file=sys.stderr, flush=True)
    return report
