"""The end-of-run summary (deploy/scara_deploy/run_summary.py): the tracking table in scara_inproc's format,
the DDS figures, only files that exist, the line of a log that says why a process failed."""
import json
import os
import unittest

import launcher_env
from scara_deploy import run_summary as results

REPORT = {"scenario": "default", "controller": "fadsc", "trajectory": 1, "disturbance": True, "clock": "lockstep",
          "periods": 2000, "deadline_misses": 0, "lost_samples": 0,
          "loop_latency_us": {"p50": 170.025, "p99": 3583.832, "max": 9033.025},
          "joints": [{"mape": 0.03989661881511042, "iae": 0.024131541675056666, "iae_mean": 0.012065770837528994,
                      "tau_rms": 61.23456, "tau_tv_per_s": 2345.67},
                     {"mape": 0.1, "iae": 12.345678, "iae_mean": 1.0, "tau_rms": 0.0, "tau_tv_per_s": 0.0},
                     {"mape": 0.0, "iae": 0.0, "iae_mean": 0.0, "tau_rms": 123.4567, "tau_tv_per_s": 0.05},
                     {"mape": 0.000004999, "iae": 0.000005, "iae_mean": 0.5, "tau_rms": 1.0005, "tau_tv_per_s": 99999.94}]}


class TheTrackingTable(unittest.TestCase):
    def test_it_is_print_summarys_printf_format(self):
        # printf("  %d     %9.5f    %9.5f   %9.5f  %9.3f  %9.1f\n") of components/inproc/src/inproc_main.cpp, by hand
        self.assertEqual(results.tracking_table(REPORT), [
            "  joint      MAPE          IAE       IAE/T     tau RMS   tau TV/s",
            "  1       0.03990      0.02413     0.01207     61.235     2345.7",
            "  2       0.10000     12.34568     1.00000      0.000        0.0",
            "  3       0.00000      0.00000     0.00000    123.457        0.1",
            "  4       0.00000      0.00001     0.50000      1.000    99999.9",
        ])

    def test_the_header(self):
        self.assertEqual(results.run_header(REPORT),
                         "scenario default, controller fadsc, trajectory 1, disturbance on, clock lockstep: 2000 periods")


class TheMultiProcessSummary(unittest.TestCase):
    def test_it_lists_only_the_files_that_exist(self):
        out = launcher_env.scratch(self)
        for name in ("report.json", "plant.log", "monitor.log"):
            open(os.path.join(out, name), "w").close()
        lines = results.multiprocess_summary(REPORT, out, 185)
        self.assertEqual(lines[0], results.run_header(REPORT))
        self.assertEqual(lines[1:6], results.tracking_table(REPORT))
        self.assertEqual(lines[6], "  deadline misses 0, lost samples 0, loop latency p50 170.025 us, "
                                   "p99 3583.832 us, max 9033.025 us (DDS domain 185)")
        self.assertEqual(lines[-1], f"  run folder {out}: report.json, monitor.log, plant.log")
        self.assertNotIn("trace.csv", "\n".join(lines))

    def test_misses_are_split_by_cause_when_there_are_any(self):
        report = dict(REPORT, deadline_misses=5, deadline_miss_causes={"host": 1, "loop": 4})
        self.assertTrue(results.dds_figures(report, 185).startswith("  deadline misses 5 (host 1, loop 4), lost samples 0"))
        killed = dict(REPORT, deadline_misses=None, deadline_miss_causes=None)  # the plant's figures are null
        self.assertTrue(results.dds_figures(killed, 185).startswith("  deadline misses no, lost samples"))

    def test_a_report_the_launcher_wrote_says_so_and_claims_no_figures(self):
        out = launcher_env.scratch(self)
        open(os.path.join(out, "report.json"), "w").close()
        lines = results.multiprocess_summary({"complete": False, "periods": None, "deadline_misses": None,
                                              "note": "the monitor wrote no report; figures from the plant's status "
                                                      "file"}, out, 185)
        self.assertEqual(lines[0], "no tracking figures: the monitor wrote no report; figures from the plant's "
                                   "status file (no periods, no deadline misses)")
        self.assertIn("report.json (by the launcher: the monitor wrote none)", lines[-1])
        self.assertNotIn("None", "\n".join(lines))

    def test_no_report_at_all(self):
        out = launcher_env.scratch(self)
        self.assertEqual(results.multiprocess_summary(None, out, 185),
                         ["no report.json: the run wrote no figures", f"  run folder {out}: no output files"])

    def test_events_and_divergence(self):
        report = dict(REPORT, diverged=True, diverged_at_s=1.25,
                      arbitration={"events": [{"kind": "failover", "t_s": 0.363, "period": 363, "from": 1, "to": 2,
                                               "from_kind": "fadsc", "to_kind": "dsc", "torque_step": 1.533,
                                               "missed_periods": 1, "takeover_ms": 0.257}]})
        text = "\n".join(results.multiprocess_summary(report, launcher_env.scratch(self), 185))
        self.assertIn("  DIVERGED at t = 1.250 s (plant state left its bounds)", text)
        self.assertIn("  failover at t=0.363 s (period 363): id 1 (fadsc) -> id 2 (dsc), torque step 1.533, "
                      "missed periods 1, takeover 0.257 ms", text)


class TheLastErrorLine(unittest.TestCase):
    def log(self, text):
        path = os.path.join(launcher_env.scratch(self), "x.log")
        with open(path, "w") as handle:
            handle.write(text)
        return path

    def test_the_last_spdlog_error_without_its_timestamp(self):
        path = self.log("[2026-12-15 19:42:18.600] [info] scara_plant: starting\n"
                        "[2026-12-15 19:42:18.670] [error] scara_plant: first\n"
                        "[2026-12-15 19:42:18.680] [error] scara_plant: key 'k': must be a number\n"
                        "[2026-12-15 19:42:18.690] [info] scara_plant: bye\n")
        self.assertEqual(results.last_error_line(path), "scara_plant: key 'k': must be a number")

    def test_else_a_line_that_mentions_an_error_else_the_last(self):
        self.assertEqual(results.last_error_line(self.log("a\nError: boom\nb\n")), "Error: boom")
        self.assertEqual(results.last_error_line(self.log("a\nlast words\n\n")), "last words")
        self.assertIsNone(results.last_error_line(self.log("")))
        self.assertIsNone(results.last_error_line("/nonexistent/x.log"))


if __name__ == "__main__":
    unittest.main()
