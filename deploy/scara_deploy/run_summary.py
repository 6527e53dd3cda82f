"""What a run prints at its end, from its report.json: the tracking table in the format scara_inproc
prints it (components/inproc/src/inproc_main.cpp, print_summary), so that the multi-process job
ends with the same table as `--inproc`, then the DDS figures and the files that really exist.
Pure functions of their arguments: tests/launcher compares the table with scara_inproc's."""
import os
import re


def run_header(report):
    """scara_inproc's first summary line: scenario, controller, trajectory, disturbance, clock, periods."""
    disturbance = report.get("disturbance")
    disturbance = {True: "on", False: "off"}.get(disturbance, disturbance)
    return (f"scenario {report.get('scenario')}, controller {report.get('controller')}, "
            f"trajectory {report.get('trajectory')}, disturbance {disturbance}, clock {report.get('clock')}: "
            f"{report.get('periods')} periods")


def tracking_table(report):
    """The per-joint MAPE, IAE, IAE/T, tau RMS, tau TV/s lines, printf formats as in print_summary
    ("  %d     %9.5f    %9.5f   %9.5f  %9.3f  %9.1f")."""
    lines = ["  joint      MAPE          IAE       IAE/T     tau RMS   tau TV/s"]
    for index, joint in enumerate(report.get("joints") or [], 1):
        lines.append(f"  {index}     {joint['mape']:9.5f}    {joint['iae']:9.5f}   {joint['iae_mean']:9.5f}"
                     f"  {joint['tau_rms']:9.3f}  {joint['tau_tv_per_s']:9.1f}")
    return lines


def _count(value):
    return str(value) if isinstance(value, int) and not isinstance(value, bool) else "no"


def _number(value, digits=3):
    return f"{value:.{digits}f}" if isinstance(value, (int, float)) and not isinstance(value, bool) else "-"


def dds_figures(report, domain):
    """Misses, lost samples and loop latency of a multi-process run."""
    latency = report.get("loop_latency_us") or {}  # null when the plant was killed
    causes = report.get("deadline_miss_causes") or {}  # the plant's: the host or the loop (loop/miss_cause.hpp)
    by_cause = (f" (host {causes['host']}, loop {causes['loop']})"
                if report.get("deadline_misses") and "host" in causes else "")
    return (f"  deadline misses {_count(report.get('deadline_misses'))}{by_cause}, "
            f"lost samples {_count(report.get('lost_samples'))}, "
            f"loop latency p50 {_number(latency.get('p50'))} us, p99 {_number(latency.get('p99'))} us, "
            f"max {_number(latency.get('max'))} us (DDS domain {domain})")


def arbitration_lines(report):
    lines = []
    for event in (report.get("arbitration") or {}).get("events", []):
        lines.append(f"  {event['kind']} at t={event['t_s']:.3f} s (period {event['period']}): "
                     f"id {event['from']} ({event.get('from_kind')}) -> id {event['to']} ({event.get('to_kind')}), "
                     f"torque step {event['torque_step']:.4g}, missed periods {event['missed_periods']}"
                     + (f", takeover {event['takeover_ms']:.3f} ms"
                        if event["kind"] == "failover" and event.get("takeover_ms") is not None else ""))
    return lines


def run_folder_line(out, report_by_launcher):
    """The run folder and the outputs that exist in it (never a file that was not written)."""
    names = []
    if os.path.isfile(os.path.join(out, "report.json")):
        names.append("report.json" + (" (by the launcher: the monitor wrote none)" if report_by_launcher else ""))
    if os.path.isfile(os.path.join(out, "trace.csv")):
        names.append("trace.csv")
    try:
        logs = sorted(name for name in os.listdir(out) if name.endswith(".log"))
    except OSError:
        logs = []
    names += logs
    return f"  run folder {out}: " + (", ".join(names) if names else "no output files")


def multiprocess_summary(report, out, domain):
    """Every line the multi-process job ends with, from its report.json (None: there is none)."""
    if report is None:
        return ["no report.json: the run wrote no figures", run_folder_line(out, False)]
    by_launcher = "note" in report  # only the stand-in (scara_monitor --stand-in) has a note
    if by_launcher and not report.get("joints"):
        # The monitor wrote no report: only the plant's status file's counts are known.
        lines = [f"no tracking figures: {report['note']} ({_count(report.get('periods'))} periods, "
                 f"{_count(report.get('deadline_misses'))} deadline misses)",
                 run_folder_line(out, by_launcher)]
        return lines
    lines = [run_header(report)]
    if by_launcher:
        lines.append(f"  stand-in report: {report['note']}")
    if report.get("diverged"):
        lines.append(f"  DIVERGED at t = {report.get('diverged_at_s', float('nan')):.3f} s "
                     f"(plant state left its bounds)")
    if report.get("joints"):
        lines += tracking_table(report)
    else:
        lines.append("  no tracking figures: the report has no joints")
    lines.append(dds_figures(report, domain))
    lines += arbitration_lines(report)
    lines.append(run_folder_line(out, by_launcher))
    return lines


_SPDLOG_PREFIX = re.compile(r"^\[[0-9-]+ [0-9:.]+\] \[[a-z]+\] ")


def last_error_line(log_path, max_bytes=65536):
    """The line of a process's log that says why it failed: the last spdlog [error]/[critical]
    line, else the last line mentioning an error, else the last line; None when the log is empty
    or unreadable. The timestamp prefix is dropped."""
    try:
        with open(log_path, "rb") as handle:
            handle.seek(0, os.SEEK_END)
            size = handle.tell()
            handle.seek(max(0, size - max_bytes))
            text = handle.read().decode("utf-8", "replace")
    except OSError:
        return None
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    if not lines:
        return None
    for pick in (lambda l: "] [error] " in l or "] [critical] " in l,
                 lambda l: "error" in l.lower(),
                 lambda l: True):
        chosen = [line for line in lines if pick(line)]
        if chosen:
            return _SPDLOG_PREFIX.sub("", chosen[-1])
    return None
