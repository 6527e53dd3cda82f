"""The end of a multi-process run (deploy/lib/teardown.py): stop order, the codes that count, the
launcher's exit status, the report.json merge."""
import json
import os
import unittest

import launcher_env
import teardown


class StopOrderAndCodes(unittest.TestCase):
    def test_the_plant_first_the_monitor_last(self):
        self.assertEqual(teardown.stop_order(["monitor", "trajgen", "controller", "controller-2", "plant",
                                              "controller-3-5"]),
                         ["plant", "trajgen", "controller", "controller-2", "controller-3-5", "monitor"])
        self.assertEqual(teardown.stop_order(["monitor", "trajgen"]), ["trajgen", "monitor"])

    def test_the_code_that_counts(self):
        # Ended by itself: its code, unless we had asked it to stop.
        self.assertEqual(teardown.code_after_stop("controller", True, False, False, -9), -9)
        self.assertEqual(teardown.code_after_stop("controller", True, False, True, -15), 0)
        # Stopped now: controllers and trajgen run until told, so SIGTERM's clean 0 is good ...
        self.assertEqual(teardown.code_after_stop("controller-2", True, True, True, 0), 0)
        self.assertEqual(teardown.code_after_stop("trajgen", False, True, True, 0), 0)
        # ... the plant and the monitor end by themselves: one still running at the end failed.
        self.assertEqual(teardown.code_after_stop("monitor", False, True, True, 0), -1)
        self.assertEqual(teardown.code_after_stop("plant", False, True, True, 8), 8)


class ExitStatus(unittest.TestCase):
    def test_every_case(self):
        good = {"plant": 0, "monitor": 0, "trajgen": 0, "controller": 0}
        self.assertEqual(teardown.exit_status(good, [], []), 0)
        self.assertEqual(teardown.exit_status({**good, "plant": 3}, [], []), 3, "a safe stop, as scara_inproc")
        self.assertEqual(teardown.exit_status({**good, "plant": 3, "monitor": 1}, [], []), 1)
        self.assertEqual(teardown.exit_status({**good, "plant": 3}, [("x", -9)], []), 1)
        self.assertEqual(teardown.exit_status({**good, "controller": -9}, [("c", -9)], []), 1)
        self.assertEqual(teardown.exit_status(good, [], [15]), 1, "interrupted")
        self.assertEqual(teardown.exit_status({**good, "plant": 2}, [], []), 1)


class Report(unittest.TestCase):
    controllers = [{"id": 1, "kind": "fadsc", "pid": 10, "exit": 0, "stopped_by_launcher": True},
                   {"id": 2, "kind": "dsc", "pid": 11, "exit": -9, "stopped_by_launcher": False}]
    event = {"kind": "failover", "period": 40, "t_s": 0.04, "from": 1, "to": 2, "torque_step": 1.0,
             "missed_periods": 1}

    def test_the_monitors_report_gets_kinds_and_fates(self):
        monitor = {"joints": [], "arbitration": {"final_active_id": 2, "events": [self.event]}}
        report = teardown.merged_report(monitor, {"final": True}, self.controllers, [{"result": "done"}],
                                        [("scara_controller id 2", -9)], [])
        a = report["arbitration"]
        self.assertEqual(a["source"], "the plant's final Metrics (DDS)")
        self.assertEqual(a["failovers"][0]["from_kind"], "fadsc")
        self.assertEqual(a["failovers"][0]["to_kind"], "dsc")
        self.assertEqual(a["active_kind_final"], "dsc")
        self.assertTrue(a["plant_status_final"])
        self.assertEqual(a["launcher_swaps"], [{"result": "done"}])
        self.assertEqual(report["processes"]["failed"], [{"process": "scara_controller id 2", "exit": -9}])
        self.assertIsNone(report["processes"]["interrupted_by_signal"])

    def test_without_the_monitors_report_the_plants_status_stands_in_and_says_so(self):
        live = {"periods": 120, "deadline_misses": 3, "active_controller": 1, "events": [self.event]}
        report = teardown.merged_report(None, live, self.controllers, [], [], [2])
        self.assertFalse(report["complete"])
        self.assertEqual(report["periods"], 120)
        self.assertIn("the monitor wrote no report", report["note"])
        self.assertIn("status file", report["arbitration"]["source"])
        self.assertEqual(report["processes"]["interrupted_by_signal"], 2)

    def test_merge_report_rewrites_the_file(self):
        out = launcher_env.scratch(self)
        with open(os.path.join(out, "report.json"), "w") as handle:
            json.dump({"joints": [], "arbitration": {"events": []}}, handle)
        teardown.merge_report(out, os.path.join(out, "missing.json"), self.controllers, [], [], [])
        with open(os.path.join(out, "report.json")) as handle:
            self.assertIn("processes", json.load(handle))

    def test_scripted_outcomes(self):
        scripted = [{"to_id": 3, "to": "dsc"}, {"to_id": 4, "to": "ctc"}]
        live = {"events": [{"kind": "swap", "to": 3, "from": 1, "period": 4000}]}
        done, missing = teardown.scripted_outcomes(scripted, live)
        self.assertEqual((done["result"], done["period"], done["from_id"]), ("done", 4000, 1))
        self.assertTrue(missing["result"].startswith("not done"))


if __name__ == "__main__":
    unittest.main()
