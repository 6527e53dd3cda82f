"""The launcher's hot-swap state machine (deploy/scara_deploy/swap_machine.py): requests and the plant's
live status in, actions out; every transition without a process."""
import json
import unittest

import launcher_env  # noqa: F401  (deploy/scara_deploy on the path)
from scara_deploy import swap_machine as sm

KINDS = ["dsc", "fadsc", "ctc"]
IDS = [1, 2, 3, 4]


def view(name, controller_id, kind, exit_code=None):
    return sm.ControllerView(name, controller_id, kind, exit_code)


def machine(timeout_s=50.0):
    return sm.SwapMachine(KINDS, IDS, default_settle=1000, timeout_s=timeout_s)


def live(periods, active, events=()):
    return {"periods": periods, "sim_time_s": periods * 1e-3, "active_controller": active, "events": list(events)}


def of(actions, kind):
    return [a for a in actions if isinstance(a, kind)]


class MalformedRequestsAreRefusedNamingTheFileAndTheRule(unittest.TestCase):
    def refused(self, text):
        request, why = sm.parse_request("/r/1.request.json", text, KINDS, 1000)
        self.assertIsNone(request)
        self.assertTrue(why.startswith("/r/1.request.json: "), why)
        return why

    def test_each_rule(self):
        self.assertIn("'settle': must be an integer >= 1, got 'abc'", self.refused('{"to": "dsc", "settle": "abc"}'))
        self.assertIn("'settle': must be an integer >= 1, got 0", self.refused('{"to": "dsc", "settle": 0}'))
        self.assertIn("'settle': must be an integer >= 1, got 2.5", self.refused('{"to": "dsc", "settle": 2.5}'))
        self.assertIn("must be a JSON object", self.refused('["dsc"]'))
        self.assertIn("got list", self.refused('["dsc"]'))
        self.assertIn("got null", self.refused("null"))
        self.assertIn("not valid JSON", self.refused('{"to": '))
        self.assertIn("cannot be read", self.refused(None))
        self.assertIn("'to': must be one of dsc, fadsc, ctc, got 'pid'", self.refused('{"to": "pid"}'))
        self.assertIn("exactly one of 'to'", self.refused('{"to": "dsc", "to_id": 2}'))
        self.assertIn("exactly one of 'to'", self.refused("{}"))
        self.assertIn("'to_id': must be an integer id, got True", self.refused('{"to_id": true}'))
        self.assertIn("'to_id': must be an integer id, got '2'", self.refused('{"to_id": "2"}'))
        self.assertIn("'settle': only with 'to'", self.refused('{"to_id": 2, "settle": 5}'))
        self.assertIn("'at': unknown key", self.refused('{"to": "dsc", "at": 3}'))

    def test_good_requests(self):
        self.assertEqual(sm.parse_request("p", '{"to": "ctc"}', KINDS, 1000),
                         ({"to": "ctc", "source": "deploy/swap", "settle": 1000}, None))
        self.assertEqual(sm.parse_request("p", '{"to": "ctc", "settle": 5}', KINDS, 1000)[0]["settle"], 5)
        self.assertEqual(sm.parse_request("p", '{"to_id": 2}', KINDS, 1000),
                         ({"switch_to": 2, "source": "deploy/swap --to-id"}, None))

    def test_the_machine_answers_a_refused_request_and_goes_on(self):
        m = machine()
        actions = m.receive("/r/1.request.json", '{"to": "dsc", "settle": "abc"}', "/r/1.done.json")
        reply = of(actions, sm.Reply)[0]
        self.assertEqual(reply.path, "/r/1.done.json")
        self.assertTrue(reply.summary["result"].startswith("failed: /r/1.request.json: 'settle'"))
        self.assertTrue(of(actions, sm.Say)[0].error)
        self.assertEqual(m.queue, [])
        self.assertEqual(m.receive("/r/2.request.json", '{"to": "dsc"}', "/r/2.done.json"), [])
        self.assertEqual(len(m.queue), 1)
        json.dumps(reply.summary)  # the reply is written as JSON


class ASwapToANewController(unittest.TestCase):
    def setUp(self):
        self.m = machine()
        self.m.receive("req", '{"to": "dsc", "settle": 300}', "done.json")
        self.running = [view("controller", 1, "fadsc")]

    def test_nothing_starts_before_the_plant_has_a_live_status(self):
        self.assertEqual(self.m.step(0.0, {}, self.running), [])
        self.assertEqual(len(self.m.queue), 1)

    def test_it_starts_a_standby_on_a_free_id_then_stops_the_old_after_the_blend(self):
        actions = self.m.step(1.0, live(500, 1), self.running)
        start = of(actions, sm.StartController)[0]
        self.assertEqual((start.kind, start.controller_id, start.settle, start.name), ("dsc", 2, 300, "controller-2-1"))
        running = self.running + [view("controller-2-1", 2, "dsc")]
        self.assertEqual(self.m.step(2.0, live(700, 1), running), [], "settling: nothing to do")
        event = {"kind": "swap", "period": 900, "to": 2, "from": 1, "blend_periods": 500, "torque_step": 0.1}
        self.assertEqual(self.m.step(3.0, live(1000, 2, [event]), running), [], "still blending")
        actions = self.m.step(4.0, live(1400, 2, [event]), running)
        self.assertEqual(of(actions, sm.StopController), [sm.StopController("controller")])
        self.assertIn("swap done: id 1 (fadsc) -> id 2 (dsc) by swap at period 900", of(actions, sm.Say)[0].text)
        self.assertTrue(of(actions, sm.WritePids))
        reply = of(actions, sm.Reply)[0]
        self.assertEqual(reply.path, "done.json")
        self.assertEqual(reply.summary["result"], "done")
        self.assertEqual(reply.summary["period"], 900)
        self.assertEqual(reply.summary["from_id"], 1)
        self.assertFalse(any(key.startswith("_") for key in reply.summary))
        self.assertIsNone(self.m.current)
        self.assertEqual(self.m.done, [reply.summary])

    def test_an_event_from_before_the_request_does_not_count(self):
        self.m.step(1.0, live(500, 1), self.running)
        running = self.running + [view("controller-2-1", 2, "dsc")]
        old = {"kind": "failover", "period": 100, "to": 2, "from": 1, "blend_periods": 0}
        self.assertEqual(self.m.step(2.0, live(600, 2, [old]), running), [])

    def test_a_failover_to_the_new_one_also_completes_it(self):
        self.m.step(1.0, live(500, 1), self.running)
        running = self.running + [view("controller-2-1", 2, "dsc")]
        event = {"kind": "failover", "period": 800, "to": 2, "from": 1}
        actions = self.m.step(2.0, live(801, 2, [event]), running)
        self.assertEqual(of(actions, sm.Reply)[0].summary["by"], "failover")

    def test_a_switch_the_plant_made_and_then_lost_by_failover_is_done_and_stops_nothing(self):
        # live_plant.json is sampled: the new active may lose control (a host stall of F periods)
        # before any step sees it active. The swap happened; nobody is stopped.
        self.m.step(1.0, live(2213, 1), self.running)
        running = self.running + [view("controller-2-1", 2, "dsc")]
        events = [{"kind": "swap", "period": 2236, "to": 2, "from": 1, "blend_periods": 500},
                  {"kind": "failover", "period": 2339, "to": 1, "from": 2, "blend_periods": 0}]
        actions = self.m.step(2.0, live(2400, 1, events), running)
        self.assertFalse(of(actions, sm.StopController), "the old one is the active again")
        summary = of(actions, sm.Reply)[0].summary
        self.assertEqual((summary["result"], summary["period"], summary["lost_by"], summary["lost_at_period"],
                          summary["lost_to_id"]), ("done", 2236, "failover", 2339, 1))
        self.assertIn("then id 2 lost control by failover at period 2339 to id 1", of(actions, sm.Say)[0].text)
        self.assertFalse(of(actions, sm.Say)[0].error)

    def test_the_new_controller_ending_fails_the_swap(self):
        self.m.step(1.0, live(500, 1), self.running)
        actions = self.m.step(2.0, live(600, 1), self.running + [view("controller-2-1", 2, "dsc", exit_code=-9)])
        reply = of(actions, sm.Reply)[0]
        self.assertEqual(reply.summary["result"], "failed: the new controller ended (killed by signal 9 (SIGKILL))")
        self.assertTrue(of(actions, sm.Say)[0].error)

    def test_no_promotion_within_the_timeout_stops_the_new_one(self):
        self.m.step(1.0, live(500, 1), self.running)
        running = self.running + [view("controller-2-1", 2, "dsc")]
        self.assertEqual(self.m.step(50.0, live(600, 1), running), [])
        actions = self.m.step(51.5, live(600, 1), running)
        self.assertEqual(of(actions, sm.StopController), [sm.StopController("controller-2-1")])
        self.assertIn("not promoted within the timeout", of(actions, sm.Reply)[0].summary["result"])

    def test_no_free_id_fails_at_once(self):
        full = [view(f"c{i}", i, "fadsc") for i in IDS]
        actions = self.m.step(1.0, live(500, 1), full)
        self.assertEqual(of(actions, sm.Reply)[0].summary["result"], "failed: no free controller id")
        self.assertFalse(of(actions, sm.StartController))

    def test_an_ended_controllers_id_is_free_again(self):
        running = self.running + [view("controller-2", 2, "fadsc", exit_code=0)]
        start = of(self.m.step(1.0, live(500, 1), running), sm.StartController)[0]
        self.assertEqual(start.controller_id, 2)
        self.assertEqual(start.name, "controller-2-2")

    def test_the_run_ending_first_leaves_it_not_completed(self):
        self.m.step(1.0, live(500, 1), self.running)
        actions = self.m.finish()
        self.assertEqual(of(actions, sm.Reply)[0].summary["result"], "not completed: the run ended first")
        self.assertEqual(self.m.finish(), [])


class ASwitchToARunningController(unittest.TestCase):
    def setUp(self):
        self.m = machine()
        self.running = [view("controller", 1, "fadsc"), view("controller-2", 2, "dsc")]

    def test_it_signals_the_target_and_keeps_the_old_one(self):
        self.m.receive("req", '{"to_id": 2}', "done.json")
        actions = self.m.step(1.0, live(500, 1), self.running)
        self.assertEqual(of(actions, sm.SignalPromotion), [sm.SignalPromotion("controller-2")])
        event = {"kind": "swap", "period": 502, "to": 2, "from": 1, "blend_periods": 500}
        actions = self.m.step(2.0, live(503, 2, [event]), self.running)
        self.assertFalse(of(actions, sm.StopController), "the old active stays a standby")
        summary = of(actions, sm.Reply)[0].summary
        self.assertEqual((summary["result"], summary["keep_old"], summary["to"]), ("done", True, "dsc"))

    def test_a_switch_lost_again_before_a_step_saw_it_is_done(self):
        # The fresh-clone CI of 94f5cf3..: id 2 took over at 2236 and failed back at 2339 (5 periods
        # unanswered on a stalled host); the launcher used to wait for id 2 to be active and reported
        # "not completed: the run ended first".
        self.m.receive("req", '{"to_id": 2}', "done.json")
        self.m.step(1.0, live(2213, 1), self.running)
        events = [{"kind": "swap", "period": 2236, "to": 2, "from": 1, "blend_periods": 500},
                  {"kind": "failover", "period": 2339, "to": 1, "from": 2, "blend_periods": 0}]
        summary = of(self.m.step(2.0, live(2400, 1, events), self.running), sm.Reply)[0].summary
        self.assertEqual((summary["result"], summary["lost_at_period"]), ("done", 2339))

    def test_an_id_that_is_not_running_or_already_active_fails(self):
        self.m.receive("a", '{"to_id": 7}', "a.done")
        self.m.receive("b", '{"to_id": 1}', "b.done")
        first = of(self.m.step(1.0, live(500, 1), self.running), sm.Reply)[0]
        self.assertEqual(first.summary["result"], "failed: no running controller has id 7")
        second = of(self.m.step(1.1, live(501, 1), self.running), sm.Reply)[0]
        self.assertEqual(second.summary["result"], "failed: id 1 is already the active controller")

    def test_requests_are_taken_one_at_a_time_in_arrival_order(self):
        self.m.receive("a", '{"to_id": 2}', "a.done")
        self.m.receive("b", '{"to": "ctc"}', "b.done")
        self.m.step(1.0, live(500, 1), self.running)
        self.assertEqual(len(self.m.queue), 1)
        self.assertEqual(self.m.current["switch_to"], 2)


class Helpers(unittest.TestCase):
    def test_free_id_and_kind_of(self):
        views = [view("a", 1, "fadsc"), view("b", 2, "dsc", exit_code=0), view("c", 2, "ctc")]
        self.assertEqual(sm.free_id(IDS, views), 3)
        self.assertEqual(sm.kind_of(views, 2), "ctc", "the last one that had the id")
        self.assertEqual(sm.kind_of(views, 9), "?")

    def test_describe_exit(self):
        self.assertEqual(sm.describe_exit(2), "exit status 2")
        self.assertEqual(sm.describe_exit(-15), "killed by signal 15 (SIGTERM)")


if __name__ == "__main__":
    unittest.main()
