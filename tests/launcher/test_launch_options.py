"""deploy/launch's one parser (deploy/scara_deploy/launch_options.py): every option of both modes, each
with its default and its mode; the checks argparse cannot make; no build, no DDS."""
import argparse
import contextlib
import io
import unittest

import launcher_env
from scara_deploy import launch_options

KINDS = ["dsc", "fadsc", "ctc"]

# Every option deploy/launch takes, both modes (the parser must have exactly these).
BOTH_MODES = ["--scenario", "--law-plugin", "--controller", "--trajectory", "--duration", "--out", "--disturbance", "--set",
              "--standby", "--swap-at", "--settle", "--fault", "--build-dir"]
MULTI_PROCESS_ONLY = ["--clock", "--domain", "--failover-after", "--deadline-fraction", "--expect-command-writers",
                      "--expect-state-readers", "--rt-priority", "--cpu", "--discovery-timeout", "--status-interval",
                      "--secure", "--security-dir", "--placement", "--dds-config", "--hosts",
                      "--dashboard", "--controller-vendor"]
EVERY_OPTION = ["--help", "--inproc"] + BOTH_MODES + MULTI_PROCESS_ONLY


def parser(kinds=KINDS):
    return launch_options.build_parser(kinds, launcher_env.REPO)


def parse(argv, kinds=KINDS):
    """(args, None) or (None, the error text argparse printed) for a command line."""
    p = parser(kinds)
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            return launch_options.finish(p, p.parse_args(argv), kinds), None
    except SystemExit as stop:
        if stop.code != 2:
            raise AssertionError(f"exit {stop.code}, not 2 (bad input)")
        return None, err.getvalue()


def help_text(kinds=KINDS):
    return parser(kinds).format_help()


class TheParserHasEveryOptionOfBothModes(unittest.TestCase):
    def test_the_option_names_are_exactly_those_of_both_modes(self):
        self.assertEqual(sorted(launch_options.option_names(parser())), sorted(EVERY_OPTION))

    def test_the_help_text_names_every_option(self):
        text = help_text()
        for name in EVERY_OPTION:
            self.assertIn(name, text)

    def test_each_option_says_its_default(self):
        for action in parser()._actions:
            if action.option_strings == ["-h", "--help"]:
                continue
            self.assertIn("default:", action.help or "", f"{action.option_strings[0]} says no default")

    def test_each_option_is_listed_under_its_mode(self):
        groups = {g.title: [a.option_strings[0] for a in g._group_actions] for g in parser()._action_groups}
        self.assertEqual(groups[launch_options.MODE_BOTH], BOTH_MODES)
        self.assertEqual(groups[launch_options.MODE_MULTI], MULTI_PROCESS_ONLY)
        # and the help prints them so: each option's line in its group's section
        text = help_text()
        both = text[text.index(launch_options.MODE_BOTH + ":"):text.index(launch_options.MODE_MULTI + ":")]
        multi = text[text.index(launch_options.MODE_MULTI + ":"):]
        for name in BOTH_MODES:
            self.assertIn(f"\n  {name}", both)
        for name in MULTI_PROCESS_ONLY:
            self.assertIn(f"\n  {name}", multi)

    def test_without_a_build_the_help_says_how_to_list_the_laws(self):
        text = help_text(kinds=None)
        self.assertIn(launch_options.BUILD_FIRST.split()[0], text)
        self.assertIn("run cmake --build first", " ".join(text.split()))
        for name in EVERY_OPTION:
            self.assertIn(name, text)

    def test_with_a_build_the_help_lists_the_laws(self):
        self.assertIn("dsc, fadsc, ctc", " ".join(help_text().split()))


class TheChecksArgparseCannotMake(unittest.TestCase):
    def test_multi_process_defaults_are_filled_in(self):
        args, _ = parse([])
        self.assertEqual(args.clock, "lockstep")
        self.assertEqual(args.settle, 1000)
        self.assertEqual(args.discovery_timeout, 20.0)
        self.assertEqual(args.status_interval, 1.0)
        self.assertIs(args.secure, False)
        self.assertIsNone(args.domain)

    def test_inproc_leaves_settle_to_scara_inproc(self):
        args, _ = parse(["--inproc"])
        self.assertIsNone(args.settle)

    def test_a_multi_process_option_is_refused_with_inproc_naming_it(self):
        for argv in (["--inproc", "--clock", "realtime"], ["--inproc", "--secure"], ["--inproc", "--domain", "3"],
                     ["--inproc", "--clock", "lockstep"]):
            args, error = parse(argv)
            self.assertIsNone(args, argv)
            self.assertIn(f"{argv[1]}: multi-process only; not with --inproc", error)

    def test_the_options_of_both_modes_are_taken_with_inproc(self):
        args, error = parse(["--inproc", "--standby", "dsc", "--swap-at", "2.5:ctc", "--settle", "10",
                             "--fault", "silent:1@5+2", "--set", "a.b=1"])
        self.assertIsNone(error)
        self.assertEqual(args.swap_at, ["2.5:ctc"])
    # The swap and fault grammar is the C++ one, parsed once by scara_inproc --check: the refusals
    # of a bad --swap-at or --fault moved to acceptance_refusals.py (deploy/launch end to end) and
    # the parsed swaps to acceptance_check.py.

    def test_ranges(self):
        for argv, text in ((["--settle", "0"], "--settle: must be >= 1, got 0"),
                           (["--domain", "233"], "--domain: must be in 0..232, got 233"),
                           (["--deadline-fraction", "1.5"], "--deadline-fraction: must be in 0.05..0.99, got 1.5"),
                           (["--rt-priority", "100"], "--rt-priority: must be in 0..99, got 100"),
                           (["--status-interval", "-1"], "--status-interval: must be >= 0, got -1"),
                           (["--expect-state-readers", "-1"], "--expect-state-readers: must be >= 0, got -1"),
                           (["--duration", "0"], "must be a finite number > 0, got 0"),
                           (["--duration", "inf"], "must be a finite number > 0, got inf"),
                           (["--discovery-timeout", "abc"], "'abc' is not a number")):
            args, error = parse(argv)
            self.assertIsNone(args, argv)
            self.assertIn(text, error)

    def test_an_unregistered_kind_is_refused_by_the_choices(self):
        _, error = parse(["--controller", "pid"])
        self.assertIn("invalid choice: 'pid'", error)
        _, error = parse(["--standby", "pid"])
        self.assertIn("invalid choice: 'pid'", error)

    def test_without_a_build_any_kind_parses_and_the_run_is_refused_later(self):
        args, error = parse(["--controller", "anything"], kinds=None)
        self.assertIsNone(error)
        self.assertEqual(args.controller, "anything")


if __name__ == "__main__":
    unittest.main()
