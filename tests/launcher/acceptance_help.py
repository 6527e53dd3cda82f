"""Every script answers --help and -h by printing its usage and doing nothing else; deploy/launch's
help lists every option of both modes, with a build and without one. Runs the real scripts."""
import os
import subprocess
import sys
import unittest

import launcher_env
from scara_deploy import launch_options
from test_launch_options import EVERY_OPTION

REPO = launcher_env.REPO


def run(command, env_build=None, timeout=60):
    env = dict(os.environ)
    if env_build is not None:
        env["SCARA_BUILD_DIR"] = env_build
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env, cwd=REPO)


def scripts():
    """Every executable script in deploy/ and bench/ (deploy/install-deps has its own owner and
    installs packages: not run here)."""
    found = []
    for top in ("deploy", "bench"):
        for folder, dirs, names in os.walk(os.path.join(REPO, top)):
            dirs[:] = [d for d in dirs if d != "node_modules"]  # npm's packages (deploy/dashboard-web) are not ours
            for name in names:
                path = os.path.join(folder, name)
                if os.access(path, os.X_OK) and not name.endswith((".py", ".xml", ".yaml")):
                    found.append(path)
    found = [p for p in found if os.path.relpath(p, REPO) != "deploy/install-deps"]
    return sorted(found)


def as_run(path):
    """How a user runs it: by its shebang, or with python3 when it is not executable."""
    return [path] if os.access(path, os.X_OK) else [sys.executable, path]


class LaunchHelp(unittest.TestCase):
    def setUp(self):
        launcher_env.require_build(self)

    def test_the_help_lists_every_option_of_the_parser_and_of_the_tests_list(self):
        parser = launch_options.build_parser(["dsc"], REPO)
        self.assertEqual(sorted(launch_options.option_names(parser)), sorted(EVERY_OPTION))
        for flag in ("--help", "-h"):
            result = run([sys.executable, launcher_env.LAUNCH, flag, "--build-dir", launcher_env.BUILD])
            self.assertEqual(result.returncode, 0, result.stderr)
            for name in EVERY_OPTION:
                self.assertIn(name, result.stdout, f"{name} missing from deploy/launch {flag}")
            self.assertIn(launch_options.MODE_BOTH, result.stdout)
            self.assertIn(launch_options.MODE_MULTI, result.stdout)
            self.assertIn("dsc, fadsc, ctc", " ".join(result.stdout.split()), "the registered laws, from the build")
            self.assertEqual(result.stderr, "")

    def test_the_help_works_without_a_build(self):
        missing = os.path.join(launcher_env.scratch(self), "no-build")
        for command in ([sys.executable, launcher_env.LAUNCH, "--help"],
                        [sys.executable, launcher_env.LAUNCH, "--build-dir", missing, "-h"]):
            result = run(command, env_build=missing)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("run cmake --build first to list the registered laws", " ".join(result.stdout.split()))
            for name in EVERY_OPTION:
                self.assertIn(name, result.stdout)
        # and a run without a build is refused, naming the binary
        result = run([sys.executable, launcher_env.LAUNCH, "--duration", "1", "--domain", str(launcher_env.TEST_DOMAIN)],
                     env_build=missing)
        self.assertEqual(result.returncode, 2)
        self.assertIn("scara_inproc not found or not executable; build first", result.stderr)


class EveryScriptAnswersHelp(unittest.TestCase):
    def test_help_and_h_print_usage_and_do_nothing_else(self):
        listed = scripts()
        names = {os.path.relpath(p, REPO) for p in listed}
        for expected in ("deploy/launch", "deploy/swap", "deploy/watch", "deploy/ablation", "deploy/tables",
                         "deploy/figures", "deploy/security/setup", "bench/run"):
            self.assertIn(expected, names)
        for path in listed:
            for flag in ("--help", "-h"):
                with self.subTest(script=os.path.relpath(path, REPO), flag=flag):
                    scratch = launcher_env.scratch(self)
                    # In an empty folder: anything the script would write relative to it shows.
                    result = subprocess.run(as_run(path) + [flag], capture_output=True, text=True, timeout=60, cwd=scratch)
                    self.assertEqual(result.returncode, 0, result.stderr)
                    self.assertTrue(result.stdout.startswith("usage:"), result.stdout[:200])
                    self.assertEqual(result.stderr, "")
                    self.assertEqual(os.listdir(scratch), [])
                    self.assertNotIn("| variant |", result.stdout, "deploy/ablation ran instead of answering")

    def test_without_a_build_too(self):
        missing = os.path.join(launcher_env.scratch(self), "no-build")
        for path in scripts():
            with self.subTest(script=os.path.relpath(path, REPO)):
                result = run(as_run(path) + ["--help"], env_build=missing)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertTrue(result.stdout.startswith("usage:"), result.stdout[:200])


if __name__ == "__main__":
    unittest.main()
