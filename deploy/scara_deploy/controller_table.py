"""The controllers of a running deployment as deploy/swap --list and the dashboard show them (pure):
one row per controller process from the launcher's pids.json and the plant's live_plant.json."""


def controller_rows(pids, live):
    """One row per controller process: id, kind, pid, state, answers, running, active."""
    active = live.get("active_controller")
    states = {c["id"]: c for c in live.get("controller_states", [])}
    eligible_after = live.get("standby_eligible_after")
    rows = []
    for c in pids.get("controllers", []):
        s = states.get(c["id"], {})
        if not c.get("running"):
            state = "stopped"
        elif c["id"] == active:
            state = "active"
        elif not s:
            state = "standby, not answering yet"
        elif s.get("demoted"):
            state = "demoted (re-earning eligibility)" if not s.get("eligible") else "demoted, eligible"
        elif s.get("eligible"):
            state = "standby, eligible"
        else:
            state = "standby, settling" + (f" ({s.get('answers')}/{eligible_after})" if eligible_after else "")
        rows.append({"id": c["id"], "kind": c["kind"], "pid": c["pid"], "state": state, "answers": s.get("answers", 0),
                     "running": bool(c.get("running")), "active": c["id"] == active})
    return rows
