"""deploy/dashboard's pure parts (deploy/scara_deploy/dashboard.py) and deploy/launch --dashboard's
checks: the whole run's decimation against a direct min/max, the status and its end reason, the
swap request's command, the stream's history-then-messages order; no build, no DDS, no server."""
import random
import unittest

import launcher_env  # noqa: F401  (deploy/scara_deploy on the path)
from scara_deploy import dashboard
from test_launch_options import parse


def trace_rows(n, seed=3):
    rng = random.Random(seed)
    rows = []
    for k in range(n):
        row = {"t": repr(k * 0.001)}
        for name in ("q", "qd", "tau"):
            for j in range(1, 5):
                row[f"{name}{j}"] = repr(rng.gauss(0.0, 1.0))
        rows.append(row)
    return rows


class WholeRunDecimation(unittest.TestCase):
    def test_every_bucket_holds_the_min_and_max_of_its_rows(self):
        rows = trace_rows(4999)
        buckets = dashboard.trace_buckets(rows, 0.001, max_buckets=100)
        self.assertLessEqual(len(buckets), 100)
        per = 50  # ceil(4999 / 100)
        self.assertEqual(sum(b["n"] for b in buckets), 4999)
        for i, b in enumerate(buckets):
            chunk = rows[i * per:(i + 1) * per]
            self.assertEqual(b["k"], i * per)
            for j in range(1, 5):
                tau = [float(r[f"tau{j}"]) for r in chunk]
                e = [float(r[f"q{j}"]) - float(r[f"qd{j}"]) for r in chunk]
                self.assertEqual(b["tau"][j - 1], [min(tau), max(tau)])
                self.assertEqual(b["e"][j - 1], [min(e), max(e)])

    def test_a_one_period_spike_survives(self):
        rows = trace_rows(2000)
        rows[1234]["tau4"] = "-1287.0"
        buckets = dashboard.trace_buckets(rows, 0.001, max_buckets=10)
        self.assertEqual(min(b["tau"][3][0] for b in buckets), -1287.0)

    def test_an_empty_trace_has_no_bucket(self):
        self.assertEqual(dashboard.trace_buckets([], 0.001), [])


class RunStatus(unittest.TestCase):
    def test_while_running_the_figures_come_from_the_live_files(self):
        s = dashboard.run_status({"clock": "realtime"}, {"sim_time_s": 1.5, "periods": 1500, "deadline_misses": 2,
                                                         "active_controller": 1},
                                 {"deadline_misses": {"state_gap": 3, "reference_gap": 1}}, None, None)
        self.assertEqual((s["sim_time_s"], s["periods"], s["deadline_misses"], s["lost_samples"]), (1.5, 1500, 2, 4))
        self.assertFalse(s["ended"])
        self.assertIsNone(s["reason"])

    def test_the_end_reason(self):
        base = {"periods": 10, "duration_s": 0.01, "lost_samples": 0, "deadline_misses": 0}
        cases = [({"complete": True}, None, "completed: 10 periods"),
                 ({"safe_stop": True, "diverged": True, "diverged_at_s": 0.5}, None, "safe stop: diverged at 0.5 s"),
                 ({"safe_stop": True}, None, "safe stop (command loss)"),
                 ({"complete": True}, {"processes": {"failed": ["scara_plant (exit 1)"]}},
                  "a process failed: scara_plant (exit 1)"),
                 ({"complete": False}, {"processes": {"interrupted_by_signal": 2}}, "interrupted by signal 2"),
                 ({"complete": False}, None, "ended incomplete (see report.json)")]
        for extra, launch, reason in cases:
            s = dashboard.run_status({}, {}, {}, {**base, **extra}, launch)
            self.assertTrue(s["ended"])
            self.assertEqual(s["reason"], reason, extra)


class SwapCommand(unittest.TestCase):
    def test_the_page_asks_through_deploy_swap(self):
        argv, why = dashboard.swap_command("/r", "/o", {"to_id": 2})
        self.assertIsNone(why)
        self.assertEqual(argv[1:], ["/r/deploy/swap", "--to-id", "2", "--out", "/o"])
        argv, _ = dashboard.swap_command("/r", "/o", {"to": "pid"})
        self.assertEqual(argv[1:], ["/r/deploy/swap", "--to", "pid", "--out", "/o"],
                         "an unknown law is deploy/swap's to refuse, with its own message")

    def test_a_malformed_request_is_refused_with_the_rule(self):
        for request, words in ((None, "JSON object"), ({"to_id": "two"}, "not a controller id"),
                               ({}, "names to_id")):
            argv, why = dashboard.swap_command("/r", "/o", request)
            self.assertIsNone(argv)
            self.assertIn(words, why)


class Stream(unittest.TestCase):
    def test_a_new_stream_gets_the_history_first_then_every_later_message(self):
        hub = dashboard.Hub()
        hub.publish("loop", {"buckets": [{"k": 0}], "miss_events": [], "type": "loop"})
        q = hub.subscribe()
        hub.publish("loop", {"buckets": [{"k": 20}], "miss_events": [], "type": "loop"})
        first, second = q.get_nowait().decode(), q.get_nowait().decode()
        self.assertTrue(first.startswith("event: history\n"), first)
        self.assertIn('"k": 0', first)
        self.assertNotIn('"k": 20', first)
        self.assertTrue(second.startswith("event: loop\n"))
        self.assertIn('"k": 20', second)
        self.assertEqual([b["k"] for b in hub.history()["buckets"]], [0, 20])


class LaunchOptions(unittest.TestCase):
    def test_dashboard_takes_an_optional_port(self):
        args, _ = parse(["--dashboard"])
        self.assertEqual(args.dashboard, 8050)
        args, _ = parse(["--dashboard", "0"])
        self.assertEqual(args.dashboard, 0)
        args, _ = parse([])
        self.assertIsNone(args.dashboard)

    def test_a_bad_port_and_inproc_are_refused(self):
        _, err = parse(["--dashboard", "70000"])
        self.assertIn("--dashboard: the port must be in 0..65535, got 70000", err)
        _, err = parse(["--inproc", "--dashboard"])
        self.assertIn("--dashboard", err)
        self.assertIn("multi-process only", err)


if __name__ == "__main__":
    unittest.main()
