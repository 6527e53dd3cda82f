"""Errors before anything starts: a bad --set (or another bad input) is refused by deploy/launch in
both modes before any process starts, with the key on stderr and exit status 2. Runs the real
launcher and scara_inproc --check; a refused run starts no node, so it never reaches DDS (the
domain given is the launcher tests' own anyway)."""
import os
import subprocess
import sys
import unittest

import launcher_env


def launch(test, *options):
    """deploy/launch with `options` into a fresh --out that must stay absent when refused."""
    out = os.path.join(launcher_env.scratch(test), "run")
    command = [sys.executable, launcher_env.LAUNCH, "--build-dir", launcher_env.BUILD, "--out", out, *options]
    if "--inproc" not in options:
        command += ["--domain", str(launcher_env.TEST_DOMAIN), "--clock", "lockstep"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, cwd=launcher_env.REPO)
    return result, out


class RefusedBeforeAnyProcessStarts(unittest.TestCase):
    def setUp(self):
        launcher_env.require_build(self)

    def assert_refused(self, result, out, *parts):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        for part in parts:
            self.assertIn(part, result.stderr)
        self.assertNotIn("started scara_", result.stdout + result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        # The launcher makes --out before it starts the first process, whose log goes there.
        if os.path.exists(out):
            self.fail(f"{out} exists: something started ({os.listdir(out)})")

    def test_a_bad_swap_at_names_the_option_and_the_form(self):
        # Moved from test_launch_options.py: one grammar now, scara_inproc --check's, in both modes.
        for text in ("3", "x:dsc", "3:pid", "-1:dsc"):
            for mode in ([], ["--inproc"]):
                with self.subTest(text=text, mode=mode):
                    result, out = launch(self, f"--swap-at={text}", *mode)
                    self.assert_refused(result, out, f"--swap-at '{text}'", "(form: T:KIND")

    def test_a_bad_fault_names_the_spec(self):
        # Moved from test_launch_options.py, as above.
        for spec in ("silent:1@5", "loud:1@5+1", "drop-state@5+0"):
            for mode in ([], ["--inproc"]):
                with self.subTest(spec=spec, mode=mode):
                    result, out = launch(self, "--fault", spec, *mode)
                    self.assert_refused(result, out, f"--fault '{spec}'", "(forms: silent:ID@P+N")

    def test_a_bad_set_in_the_multi_process_mode(self):
        result, out = launch(self, "--set", "controllers.fadsc.k=abc", "--duration", "1")
        self.assert_refused(result, out, "controllers.fadsc.k", "must be a number, got 'abc'",
                            os.path.join("deploy", "scenarios", "default.yaml"), "refused before any process started")

    def test_a_bad_set_in_the_inproc_mode(self):
        result, out = launch(self, "--inproc", "--set", "controllers.fadsc.k=abc", "--duration", "1")
        self.assert_refused(result, out, "controllers.fadsc.k", "must be a number, got 'abc'")

    def test_an_unknown_key(self):
        result, out = launch(self, "--set", "controllers.fadsc.nope=1", "--duration", "1")
        self.assert_refused(result, out, "controllers.fadsc.nope", "unknown key")

    def test_a_failover_after_the_scenario_refuses(self):
        result, out = launch(self, "--failover-after", "0", "--duration", "1")
        self.assert_refused(result, out, "loop.failover_after_periods")

    def test_a_fault_for_a_controller_the_run_does_not_have(self):
        result, out = launch(self, "--fault", "silent:4@10+5", "--standby", "dsc", "--duration", "1")
        self.assert_refused(result, out, "--fault 'silent:4@10+5': there is no controller id 4 in this run")

    def test_a_missing_scenario_a_bad_dds_config_and_a_bad_placement(self):
        folder = launcher_env.scratch(self)
        topics = os.path.join(folder, "topics.yaml")
        with open(topics, "w") as handle:
            handle.write("domain_id: 999\nloop: {accepted_controller_ids: [1]}\n")
        placement = os.path.join(folder, "placement.yaml")
        with open(placement, "w") as handle:
            handle.write("lockstep:\n  plant: {cpus: [1], fifo_priority: 500}\n")
        for options, parts in ((["--scenario", "nope"], ["--scenario: no scenario file", "nope.yaml"]),
                               (["--dds-config", topics], [topics + ":1: 'domain_id': must be in 0..232, got 999"]),
                               (["--placement", placement], [placement + ":2: lockstep.plant.fifo_priority: "
                                                             "must be in 0..99, got 500"])):
            with self.subTest(options=options):
                result, out = launch(self, *options, "--duration", "1")
                self.assert_refused(result, out, *parts)

    def test_a_multi_process_option_with_inproc(self):
        result, out = launch(self, "--inproc", "--clock", "realtime")
        self.assert_refused(result, out, "--clock: multi-process only; not with --inproc")


if __name__ == "__main__":
    unittest.main()
