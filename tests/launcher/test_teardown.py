"""The end of a multi-process run (deploy/scara_deploy/teardown.py): stop order, the codes that count, the
launcher's exit status, the launcher's record (launch.json) and the stand-in report."""
import json
import os
import unittest

import launcher_env
from scara_deploy import teardown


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

    # The kinds, fates and stand-in assertions that were here moved with the code to the report
    # library: tests/report/run_record_test.cpp (RunRecord.TheLaunchersRecordGivesKindsAndFates,
    # RunRecord.WithoutTheMonitorsReportThePlantsStatusStandsInAndSaysSo).
    def test_the_launch_record_holds_what_only_the_launcher_knows(self):
        record = teardown.launch_record({"final": True}, self.controllers, [{"result": "done"}],
                                        [("scara_controller id 2", -9)], [])
        self.assertEqual(record["processes"]["controllers"], self.controllers)
        self.assertEqual(record["processes"]["failed"], [{"process": "scara_controller id 2", "exit": -9}])
        self.assertIsNone(record["processes"]["interrupted_by_signal"])
        self.assertEqual(record["launcher_swaps"], [{"result": "done"}])
        self.assertTrue(record["plant_status_final"])
        self.assertEqual(record["plant_status"], {"final": True})
        self.assertEqual(teardown.launch_record({}, [], [], [], [15, 2])["processes"]["interrupted_by_signal"], 2)

    def test_the_launcher_never_rewrites_the_monitors_report(self):
        out = launcher_env.scratch(self)
        path = os.path.join(out, "report.json")
        with open(path, "w") as handle:
            json.dump({"joints": [], "arbitration": {"events": []}}, handle)
        with open(path, "rb") as handle:
            before = handle.read()
        # A stand-in command that would fail if it ran: with a report there, it must not run.
        report = teardown.report_or_stand_in(out, ["false"])
        self.assertEqual(report, {"joints": [], "arbitration": {"events": []}})
        with open(path, "rb") as handle:
            self.assertEqual(handle.read(), before)

    def test_without_a_report_the_stand_in_command_writes_it(self):
        out = launcher_env.scratch(self)
        writer = ["/bin/sh", "-c", f"echo '{{\"note\": \"stand-in\"}}' > {out}/report.json"]
        self.assertEqual(teardown.report_or_stand_in(out, writer), {"note": "stand-in"})
        self.assertIsNone(teardown.report_or_stand_in(launcher_env.scratch(self), ["false"]))

    def test_write_launch_record(self):
        out = launcher_env.scratch(self)
        teardown.write_launch_record(out, {"processes": {}})
        with open(os.path.join(out, "launch.json")) as handle:
            self.assertEqual(json.load(handle), {"processes": {}})

    def test_scripted_outcomes(self):
        scripted = [{"to_id": 3, "to": "dsc"}, {"to_id": 4, "to": "ctc"}]
        live = {"events": [{"kind": "swap", "to": 3, "from": 1, "period": 4000}]}
        done, missing = teardown.scripted_outcomes(scripted, live)
        self.assertEqual((done["result"], done["period"], done["from_id"]), ("done", 4000, 1))
        self.assertTrue(missing["result"].startswith("not done"))


if __name__ == "__main__":
    unittest.main()
