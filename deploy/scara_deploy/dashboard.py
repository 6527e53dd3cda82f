"""deploy/dashboard's server (docs/dashboard.md): a page on 127.0.0.1 that shows a deployment live.

Data, and where each comes from:
  plots          scara_dashboard_feed (a DDS node of its own, best-effort readers, never waited for):
                 decimated min/max buckets of q, q_d, e and the applied torque per joint, the rolling
                 latency p50/p99 and each deadline miss with its cause and source, one JSON line each,
                 read from its stdout by a thread here.
  controllers    the launcher's pids.json and the plant's live_plant.json, through the same
                 controller_table.controller_rows as `deploy/swap --list`; swap events and their
                 smoothness from live_plant.json's events (the plant's, as report.json carries them).
  status         the monitor's status.json (sim time, lost samples), live_plant.json, and once the run
                 ended report.json and launch.json (safe stop, the reason).
  whole run      after the run: trace.csv decimated into at most 2000 buckets of the same shape, and
                 report.json.
To the page: Server-Sent Events on /api/stream (event types loop, controllers, status), plus
/api/history (what the server holds, for a page opened late), /api/run (the whole run), and
POST /api/swap, which runs deploy/swap itself: the page's swaps take the same path and get the same
checks and refusals as a user's.

Pure parts (tests/launcher/test_dashboard.py): trace_buckets, run_status, swap_command.
"""
import csv
import http.server
import json
import math
import os
import queue
import signal
import subprocess
import sys
import threading
import time

from . import control_laws
from .controller_table import controller_rows
from .json_files import read_json

MAX_TRACE_BUCKETS = 2000
MAX_KEPT_BUCKETS = 200000  # live buckets the server keeps for a late page and the whole-run latency (≈ 67 min at 1 kHz)
HISTORY_BUCKETS = 1500  # what a stream's first message carries
MIME = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
        ".css": "text/css; charset=utf-8", ".png": "image/png"}


# --- pure parts -----------------------------------------------------------------------------------
def trace_buckets(rows, period_s, max_buckets=MAX_TRACE_BUCKETS):
    """trace.csv's rows (dicts of t, q1..q4, qd1..qd4, tau1..tau4) decimated into at most
    `max_buckets` buckets of the feed's shape: per channel [[min, max] x 4]; every extreme kept."""
    n_rows = len(rows)
    if n_rows == 0:
        return []
    per = max(1, math.ceil(n_rows / max_buckets))
    buckets = []
    for start in range(0, n_rows, per):
        chunk = rows[start:start + per]
        t0 = float(chunk[0]["t"])
        bucket = {"k": round(t0 / period_s), "t": t0, "n": len(chunk), "latency_us": [None, None],
                  "missing": [0, 0, 0], "active": None, "q": [], "qd": [], "tau": [], "e": []}
        for j in range(1, 5):  # each value parsed once
            q = [float(r[f"q{j}"]) for r in chunk]
            qd = [float(r[f"qd{j}"]) for r in chunk]
            tau = [float(r[f"tau{j}"]) for r in chunk]
            e = [a - b for a, b in zip(q, qd)]
            for name, values in (("q", q), ("qd", qd), ("tau", tau), ("e", e)):
                bucket[name].append([min(values), max(values)])
        buckets.append(bucket)
    return buckets


def run_status(pids, live_plant, monitor_status, report, launch):
    """The status line's figures: sim time, periods, lost samples, misses, safe stop, and once the
    run ended, why (the report's and the launcher's word)."""
    live_plant, monitor_status = live_plant or {}, monitor_status or {}
    status = {
        "sim_time_s": live_plant.get("sim_time_s", monitor_status.get("sim_time_s", 0.0)),
        "periods": live_plant.get("periods", 0),
        "periods_total": monitor_status.get("periods_total"),
        "deadline_misses": live_plant.get("deadline_misses", 0),
        "active_controller": live_plant.get("active_controller"),
        "lost_samples": sum((monitor_status.get("deadline_misses") or {}).get(k, 0) for k in ("state_gap", "reference_gap")),
        "clock": (pids or {}).get("clock"),
        "safe_stop": False,
        "ended": False,
        "reason": None,
    }
    if report is not None:
        status.update(ended=True, periods=report.get("periods", status["periods"]),
                      lost_samples=report.get("lost_samples", status["lost_samples"]),
                      deadline_misses=report.get("deadline_misses", status["deadline_misses"]),
                      safe_stop=bool(report.get("safe_stop")), sim_time_s=report.get("duration_s", status["sim_time_s"]))
        causes = report.get("deadline_miss_causes")
        if isinstance(causes, dict):
            status["miss_causes"] = {k: causes.get(k) for k in ("host", "loop")}
        processes = (launch or {}).get("processes") or report.get("processes") or {}
        failed = processes.get("failed") or []
        if processes.get("interrupted_by_signal"):
            reason = f"interrupted by signal {processes['interrupted_by_signal']}"
        elif report.get("safe_stop"):
            reason = "safe stop" + (f": diverged at {report.get('diverged_at_s')} s" if report.get("diverged") else
                                    " (command loss)")
        elif failed:
            reason = "a process failed: " + ", ".join(str(f) for f in failed)
        elif report.get("complete"):
            reason = f"completed: {status['periods']} periods"
        else:
            reason = "ended incomplete (see report.json)"
        status["reason"] = reason
    return status


def swap_command(repo, out, request):
    """deploy/swap's argv for a page's request ({"to_id": N} or {"to": KIND}), or (None, why)."""
    if not isinstance(request, dict):
        return None, "a swap request is a JSON object with to_id or to"
    if "to_id" in request:
        try:
            to_id = int(request["to_id"])
        except (TypeError, ValueError):
            return None, f"to_id: {request['to_id']!r} is not a controller id (an integer)"
        return [sys.executable, os.path.join(repo, "deploy", "swap"), "--to-id", str(to_id), "--out", out], None
    if "to" in request:
        kind = str(request["to"])
        return [sys.executable, os.path.join(repo, "deploy", "swap"), "--to", kind, "--out", out], None
    return None, "a swap request names to_id (a running controller) or to (a registered law)"


# --- the live parts -------------------------------------------------------------------------------
class Hub:
    """What the server holds and the page's subscriptions: every loop frame's buckets and misses
    (up to MAX_KEPT_BUCKETS), the latest controllers and status, one queue per open stream."""

    def __init__(self):
        self.lock = threading.Lock()
        self.buckets, self.misses = [], []
        self.latest = {}  # event type -> data (controllers, status, feed)
        self.clients = []

    def publish(self, kind, data):
        message = f"event: {kind}\ndata: {json.dumps(data, allow_nan=False, default=str)}\n\n".encode()
        with self.lock:
            if kind == "loop":
                self.buckets.extend(data.get("buckets", []))
                self.misses.extend(data.get("miss_events", []))
                del self.buckets[:max(0, len(self.buckets) - MAX_KEPT_BUCKETS)]
                self.latest["feed"] = {k: v for k, v in data.items() if k not in ("buckets", "miss_events")}
            else:
                self.latest[kind] = data
            for q in self.clients:
                q.put(message)

    def subscribe(self):
        """A new stream's queue, with the history as its first message, taken under the same lock as
        the subscription: nothing published in between is lost or doubled."""
        q = queue.Queue()
        with self.lock:
            # The page's window is 10 s (500 buckets at 1 kHz); a late page gets the last 30 s of them.
            snapshot = {"buckets": self.buckets[-HISTORY_BUCKETS:], "miss_events": self.misses[-HISTORY_BUCKETS:],
                        **self.latest}
            q.put(f"event: history\ndata: {json.dumps(clean_json(snapshot), allow_nan=False, default=str)}\n\n".encode())
            self.clients.append(q)
        return q

    def unsubscribe(self, q):
        with self.lock:
            if q in self.clients:
                self.clients.remove(q)

    def history(self):
        with self.lock:
            return {"buckets": list(self.buckets), "miss_events": list(self.misses), **self.latest}


def clean_json(value):
    """NaN/inf become null (JSON has neither; the feed writes null already)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list):
        return [clean_json(v) for v in value]
    if isinstance(value, dict):
        return {k: clean_json(v) for k, v in value.items()}
    return value


class Dashboard:
    def __init__(self, repo, out, build_dir, feed_argv, feed_env, swaps_enabled, kinds):
        self.repo, self.out, self.build_dir = repo, out, build_dir
        self.feed_argv, self.feed_env = feed_argv, feed_env
        self.swaps_enabled, self.kinds = swaps_enabled, kinds
        self.hub = Hub()
        self.feed = None
        self.feed_log = os.path.join(out, "dashboard_feed.log")
        self.stopping = threading.Event()
        self.run_cache = None

    # the feed
    def start_feed(self):
        log = open(self.feed_log, "ab")
        self.feed = subprocess.Popen(self.feed_argv, stdout=subprocess.PIPE, stderr=log, env=self.feed_env,
                                     cwd=self.repo)
        log.close()
        threading.Thread(target=self.read_feed, daemon=True).start()

    def read_feed(self):
        for line in self.feed.stdout:
            try:
                frame = json.loads(line)
            except ValueError:
                continue  # the feed writes whole lines; a torn one at a kill is dropped
            self.hub.publish("loop", frame)
        code = self.feed.wait()
        # The page says when its data source ended, and how (a clean end after the plant's final
        # figures, a stop, or a crash: then its log names why).
        self.hub.publish("feed_end", {"exit": code, "log": self.feed_log,
                                      "clean": code == 0, "stopping": self.stopping.is_set()})

    def stop_feed(self):
        if self.feed is not None and self.feed.poll() is None:
            self.feed.send_signal(signal.SIGTERM)
            try:
                self.feed.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.feed.kill()
                self.feed.wait()

    # the files
    def path(self, name):
        return os.path.join(self.out, name)

    def controllers(self):
        pids = read_json(self.path("pids.json")) or {}
        live = read_json(self.path("live_plant.json")) or {}
        report = read_json(self.path("report.json"))
        events = live.get("events") or []
        if report is not None:
            events = (report.get("arbitration") or {}).get("events") or events
        return {"rows": controller_rows(pids, live), "events": events, "kinds": self.kinds,
                "swaps_enabled": self.swaps_enabled and report is None,
                "launcher_swaps": (report or {}).get("arbitration", {}).get("launcher_swaps", [])}

    def status(self):
        report = read_json(self.path("report.json"))
        return run_status(read_json(self.path("pids.json")), read_json(self.path("live_plant.json")),
                          read_json(self.path("status.json")), report,
                          read_json(self.path("launch.json")) if report is not None else None)

    def poll(self):
        last = {}
        while not self.stopping.is_set():
            for kind, make in (("controllers", self.controllers), ("status", self.status)):
                try:
                    data = clean_json(make())
                except (OSError, ValueError, KeyError, TypeError) as error:
                    data = {"error": f"{type(error).__name__}: {error}"}
                if data != last.get(kind):
                    self.hub.publish(kind, data)
                    last[kind] = data
            self.stopping.wait(0.25)

    def whole_run(self):
        report = read_json(self.path("report.json"))
        if report is None:
            return None
        if self.run_cache is None:
            period_s = (report.get("duration_s") or 0) / report["periods"] if report.get("periods") else 0.001
            with open(self.path("trace.csv"), newline="", encoding="utf-8") as handle:
                rows = list(csv.DictReader(handle))
            history = self.hub.history()
            self.run_cache = clean_json({
                "buckets": trace_buckets(rows, period_s),
                "latency": [[b["t"], *b["latency_us"]] for b in history["buckets"] if b.get("latency_us")],
                "miss_events": history["miss_events"],
                "report": {k: report.get(k) for k in ("periods", "duration_s", "deadline_misses", "lost_samples",
                                                     "safe_stop", "complete", "loop_latency_us", "deadline_miss_causes",
                                                     "controller", "clock", "joints")},
                "trace_rows": len(rows)})
        return self.run_cache

    def swap(self, request):
        if not self.swaps_enabled:
            return 403, {"ok": False, "message": "swap buttons are off (deploy/dashboard --no-swap)"}
        if read_json(self.path("report.json")) is not None:
            return 409, {"ok": False, "message": "the run has ended; nothing to swap"}
        argv, why = swap_command(self.repo, self.out, request)
        if argv is None:
            return 400, {"ok": False, "message": why}
        env = dict(os.environ, SCARA_BUILD_DIR=self.build_dir)
        done = subprocess.run(argv, capture_output=True, text=True, env=env, cwd=self.repo, timeout=120)
        message = (done.stdout + done.stderr).strip().splitlines()
        return (200 if done.returncode == 0 else 422), {"ok": done.returncode == 0, "exit": done.returncode,
                                                        "message": message[-1] if message else "",
                                                        "output": message}


def make_handler(dashboard, www):
    class Handler(http.server.BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, fmt, *args):  # noqa: A003 - the server's log is the feed's; requests are quiet
            pass

        def send_json(self, code, value):
            body = json.dumps(value, allow_nan=False).encode()
            self.send_response(code)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def send_file(self, path):
            try:
                with open(path, "rb") as handle:
                    body = handle.read()
            except OSError:
                self.send_json(404, {"error": f"not found: {self.path}"})
                return
            self.send_response(200)
            self.send_header("Content-Type", MIME.get(os.path.splitext(path)[1], "application/octet-stream"))
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def do_GET(self):  # noqa: N802 - http.server's name
            route = self.path.split("?", 1)[0]
            if route == "/api/stream":
                return self.stream()
            if route == "/api/history":
                return self.send_json(200, clean_json(dashboard.hub.history()))
            if route == "/api/run":
                run = dashboard.whole_run()
                return self.send_json(200 if run is not None else 404,
                                      run if run is not None else {"error": "the run has not ended (no report.json)"})
            if route == "/api/controllers":
                return self.send_json(200, clean_json(dashboard.controllers()))
            files = {"/": "index.html", "/index.html": "index.html", "/app.js": "app.js", "/style.css": "style.css",
                     "/vendor/uPlot.iife.min.js": "node_modules/uplot/dist/uPlot.iife.min.js",
                     "/vendor/uPlot.min.css": "node_modules/uplot/dist/uPlot.min.css"}
            if route in files:
                return self.send_file(os.path.join(www, files[route]))
            self.send_json(404, {"error": f"not found: {route}"})

        def do_POST(self):  # noqa: N802
            if self.path != "/api/swap":
                return self.send_json(404, {"error": f"not found: {self.path}"})
            try:
                length = int(self.headers.get("Content-Length", "0"))
                request = json.loads(self.rfile.read(length) or b"null")
            except ValueError:
                return self.send_json(400, {"ok": False, "message": "the request body is not JSON"})
            code, answer = dashboard.swap(request)
            self.send_json(code, answer)

        def stream(self):
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.send_header("Cache-Control", "no-store")
            self.send_header("Connection", "close")
            self.end_headers()
            q = dashboard.hub.subscribe()
            try:
                self.wfile.write(b": connected\n\n")
                self.wfile.flush()
                while not dashboard.stopping.is_set():
                    try:
                        message = q.get(timeout=1.0)
                    except queue.Empty:
                        message = b": keep-alive\n\n"
                    self.wfile.write(message)
                    self.wfile.flush()
            except (BrokenPipeError, ConnectionResetError):
                pass
            finally:
                dashboard.hub.unsubscribe(q)
                self.close_connection = True

    return Handler


def serve(repo, out, build_dir, feed_argv, feed_env, bind, port, swaps_enabled, kinds, prog="deploy/dashboard"):
    """Runs until SIGINT/SIGTERM; writes OUT/dashboard.json (url, port, pid) once it listens."""
    www = os.path.join(repo, "deploy", "dashboard-web")
    if not os.path.isfile(os.path.join(www, "node_modules", "uplot", "dist", "uPlot.iife.min.js")):
        print(f"{prog}: {www}/node_modules has no uPlot; run deploy/install-deps (it runs npm ci there)",
              file=sys.stderr, flush=True)
        return 2
    dashboard = Dashboard(repo, out, build_dir, feed_argv, feed_env, swaps_enabled, kinds)
    try:
        server = http.server.ThreadingHTTPServer((bind, port), make_handler(dashboard, www))
    except OSError as error:
        print(f"{prog}: --port {port}: cannot listen on {bind}:{port}: {error.strerror}", file=sys.stderr, flush=True)
        return 2
    server.daemon_threads = True
    url = f"http://{bind}:{server.server_address[1]}/"
    stop = []

    def on_signal(signum, _frame):
        stop.append(signum)
        threading.Thread(target=server.shutdown, daemon=True).start()

    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, on_signal)
    dashboard.start_feed()
    threading.Thread(target=dashboard.poll, daemon=True).start()
    with open(os.path.join(out, "dashboard.json.tmp"), "w", encoding="utf-8") as handle:
        json.dump({"url": url, "port": server.server_address[1], "pid": os.getpid(), "bind": bind,
                   "swaps_enabled": swaps_enabled}, handle)
    os.replace(os.path.join(out, "dashboard.json.tmp"), os.path.join(out, "dashboard.json"))
    print(f"{prog}: serving {url} for {out} (feed log {dashboard.feed_log})", flush=True)
    try:
        server.serve_forever(poll_interval=0.2)
    finally:
        dashboard.stopping.set()
        dashboard.stop_feed()
        server.server_close()
    print(f"{prog}: stopped (signal {stop[-1] if stop else '-'})", flush=True)
    return 0


def law_names(build_dir, plugins, prog):
    control_laws.use_plugins(list(plugins or []), prog)
    return control_laws.names(build_dir, prog)
