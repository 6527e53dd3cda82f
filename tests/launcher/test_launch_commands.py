"""deploy/launch's commands (deploy/scara_deploy/launch_commands.py): pure functions from the options to
argv lists, checked without starting anything."""
import os
import unittest

import launcher_env
from scara_deploy import launch_commands
from scara_deploy import launch_options

KINDS = ["dsc", "fadsc", "ctc"]
REPO = launcher_env.REPO


def options(*argv):
    """The options as deploy/launch has them after scara_inproc --check: the parsed swaps are the
    check's answer (launch_commands.swaps_of), given here as the check would give them."""
    p = launch_options.build_parser(KINDS, REPO)
    args = launch_options.finish(p, p.parse_args(list(argv)), KINDS)
    checked = {"swaps": [{"at_s": float(text.split(":")[0]), "kind": text.split(":")[1]} for text in args.swap_at]}
    args.swaps = launch_commands.swaps_of(checked)
    return args


def deployment(args, ids=(1, 2, 3, 4), roles=None):
    d = launch_commands.Deployment(build_dir="/b", scenario="/s/default.yaml", topics="/t/topics.yaml", domain=185,
                                   ids=list(ids), out="/o", plant_status="/o/live_plant.json", roles=roles)
    d.scripted = launch_commands.scripted_swaps(args, d.ids)
    return d


def value_after(command, option):
    return command[command.index(option) + 1]


def values_after(command, option):
    return [command[i + 1] for i, word in enumerate(command) if word == option]


class TheCheckRunsWithTheRunsOwnOptions(unittest.TestCase):
    def test_the_check_and_the_inproc_run_differ_only_in_check_and_out(self):
        args = options("--inproc", "--controller", "dsc", "--trajectory", "2", "--duration", "1.5", "--set", "a.b=1",
                       "--standby", "fadsc", "--swap-at", "0.5:ctc", "--settle", "7", "--fault", "silent:1@3+2",
                       "--disturbance", "off")
        check = launch_commands.check_command("/x/scara_inproc", args, REPO)
        run = launch_commands.inproc_command("/x/scara_inproc", args, REPO, "/out")
        self.assertEqual(check[:2], ["/x/scara_inproc", "--check"])
        self.assertEqual(run[-2:], ["--out", "/out"])
        self.assertEqual(check[2:], run[1:-2])
        for option, value in (("--scenario", "default"), ("--controller", "dsc"), ("--trajectory", "2"),
                              ("--duration", "1.5"), ("--set", "a.b=1"), ("--standby", "fadsc"),
                              ("--swap-at", "0.5:ctc"), ("--settle", "7"), ("--fault", "silent:1@3+2"),
                              ("--disturbance", "off")):
            self.assertEqual(value_after(check, option), value, option)
        self.assertEqual(value_after(check, "--scenario-dir"), os.path.join(REPO, "deploy", "scenarios"))

    def test_without_duration_and_settle_scara_inproc_resolves_them(self):
        check = launch_commands.check_command("/x", options("--inproc"), REPO)
        self.assertNotIn("--duration", check)
        self.assertNotIn("--settle", check)

    def test_the_multi_process_check_loads_the_file_the_nodes_load_with_their_overrides(self):
        args = options("--failover-after", "9", "--set", "x.y=2")
        check = launch_commands.check_command("/x", args, REPO, "/s/file.yaml")
        self.assertEqual(value_after(check, "--scenario"), "/s/file.yaml")
        self.assertNotIn("--scenario-dir", check)
        self.assertEqual(values_after(check, "--set"), ["x.y=2", "loop.failover_after_periods=9"])
        self.assertEqual(value_after(check, "--settle"), "1000")

    def test_a_scenario_name_is_a_file_of_deploy_scenarios_and_a_path_stays_a_path(self):
        self.assertEqual(launch_commands.scenario_file("paper", REPO), os.path.join(REPO, "deploy", "scenarios", "paper.yaml"))
        self.assertEqual(launch_commands.scenario_file("/a/b.yaml", REPO), "/a/b.yaml")
        self.assertEqual(launch_commands.scenario_file("x.yaml", REPO), os.path.abspath("x.yaml"))

    def test_default_out_folders(self):
        self.assertEqual(launch_commands.default_out(options("--inproc", "--controller", "dsc"), REPO),
                         os.path.join(REPO, "runs", "inproc-dsc-1"))
        self.assertEqual(launch_commands.default_out(options("--clock", "realtime", "--trajectory", "2"), REPO),
                         os.path.join(REPO, "runs", "dds-realtime-fadsc-2"))


class TheNodesCommands(unittest.TestCase):
    def test_every_node_gets_the_scenario_config_domain_and_overrides(self):
        args = options("--set", "k=1", "--failover-after", "3", "--fault", "nan:1@5+1")
        plan = launch_commands.start_plan(args, deployment(args))
        for spec in plan:
            self.assertEqual(value_after(spec.command, "--scenario"), "/s/default.yaml", spec.name)
            self.assertEqual(value_after(spec.command, "--dds-config"), "/t/topics.yaml", spec.name)
            self.assertEqual(value_after(spec.command, "--domain"), "185", spec.name)
            self.assertEqual(values_after(spec.command, "--set"), ["k=1", "loop.failover_after_periods=3"], spec.name)
        faulted = {spec.name for spec in plan if "--fault" in spec.command}
        self.assertEqual(faulted, {"controller", "plant"})

    def test_the_start_order_names_roles_and_ids(self):
        args = options("--standby", "dsc", "--swap-at", "2:ctc", "--swap-at", "4:fadsc", "--settle", "50")
        plan = launch_commands.start_plan(args, deployment(args))
        self.assertEqual([(s.name, s.role, s.kind, s.controller_id) for s in plan],
                         [("monitor", "monitor", None, None), ("trajgen", "trajgen", None, None),
                          ("controller", "controller", "fadsc", 1), ("controller-2", "standby", "dsc", 2),
                          ("controller-3", "standby", "ctc", 3), ("controller-4", "standby", "fadsc", 4),
                          ("plant", "plant", None, None)])
        self.assertEqual(value_after(plan[4].command, "--join-at"), "2.0")
        self.assertNotIn("--join-at", plan[2].command)
        plant = plan[-1].command
        self.assertEqual(value_after(plant, "--expect-state-readers"), "6")  # trajgen, monitor, 4 controllers
        self.assertEqual(value_after(plant, "--expect-command-writers"), "4")
        self.assertEqual(value_after(plant, "--launched-controllers"), "1,2")
        self.assertEqual(value_after(plant, "--active-controller"), "1")
        self.assertEqual(values_after(plant, "--scheduled-swap"), ["3:2.0:50", "4:4.0:50"])

    def test_the_plant_gets_the_duration_only_when_given(self):
        args = options()
        self.assertNotIn("--duration", launch_commands.NodeCommands(args, deployment(args)).plant())
        args = options("--duration", "2")
        commands = launch_commands.NodeCommands(args, deployment(args))
        self.assertEqual(value_after(commands.plant(), "--duration"), "2.0")
        self.assertEqual(value_after(commands.monitor(), "--duration"), "2.0")

    def test_the_expected_counts_can_be_given(self):
        args = options("--expect-command-writers", "2", "--expect-state-readers", "4")
        plant = launch_commands.NodeCommands(args, deployment(args)).plant()
        self.assertEqual(value_after(plant, "--expect-command-writers"), "2")
        self.assertEqual(value_after(plant, "--expect-state-readers"), "4")

    def test_a_swapped_in_controller_asks_for_promotion_after_settling(self):
        args = options()
        command = launch_commands.NodeCommands(args, deployment(args)).controller("dsc", 5, 300)
        self.assertEqual(value_after(command, "--promote-after"), "300")
        self.assertEqual(value_after(command, "--kind"), "dsc")
        self.assertEqual(value_after(command, "--id"), "5")
        self.assertEqual(value_after(command, "--clock"), "lockstep")

    def test_the_placement_wakes_the_plant_early_in_realtime_only(self):
        roles = {"plant_wake_early_us": 100, "plant_keep_awake": True}
        args = options("--clock", "realtime")
        plant = launch_commands.NodeCommands(args, deployment(args, roles=roles)).plant()
        self.assertEqual(value_after(plant, "--wake-early-us"), "100")
        self.assertIn("--keep-cpu-awake", plant)
        args = options()
        plant = launch_commands.NodeCommands(args, deployment(args, roles=roles)).plant()
        self.assertNotIn("--wake-early-us", plant)
        self.assertNotIn("--keep-cpu-awake", plant)

    def test_more_controllers_than_ids_is_refused(self):
        args = options("--standby", "dsc", "--swap-at", "1:ctc")
        with self.assertRaisesRegex(launch_commands.PlanError, "3 controllers .* but only 2 accepted ids"):
            launch_commands.scripted_swaps(args, [1, 2])


class TheWallClockBudget(unittest.TestCase):
    def test_it_follows_the_runs_real_duration(self):
        # A realtime scenario of 40 s must not be stopped at ~110 s (the old budget assumed 10 s).
        self.assertGreater(launch_commands.wall_budget_s(40.0, 20.0), 40.0 * 3)
        self.assertLess(launch_commands.wall_budget_s(1.0, 20.0), launch_commands.wall_budget_s(40.0, 20.0))


if __name__ == "__main__":
    unittest.main()
