#!/usr/bin/env python3
"""deploy/install-deps: what it installs and when it stays out of apt (ctest Install.InstallDeps).

A test cannot let the script reach the real apt-get (it would install packages on the machine,
as root), so apt-get, sudo and dpkg-query are small scripts put first on PATH: dpkg-query answers
"installed" for every package but those in FAKE_MISSING, and every call of the three is logged.
The script under test is the real one, run as a user runs it.
"""
import os
import stat
import subprocess
import tempfile
import textwrap
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "deploy", "install-deps")

STUBS = {
    "dpkg-query": """\
        #!/bin/sh
        echo "dpkg-query $*" >> "$FAKE_LOG"
        for package; do :; done  # the last argument
        for missing in $FAKE_MISSING; do
          [ "$missing" = "$package" ] && exit 1
        done
        printf 'install ok installed'
        """,
    "apt-get": """\
        #!/bin/sh
        echo "apt-get $*" >> "$FAKE_LOG"
        """,
    "sudo": """\
        #!/bin/sh
        echo "sudo $*" >> "$FAKE_LOG"
        exec "$@"
        """,
}


class InstallDepsTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="install-deps-test-")
        self.bin = os.path.join(self.dir.name, "bin")
        os.mkdir(self.bin)
        for name, text in STUBS.items():
            path = os.path.join(self.bin, name)
            with open(path, "w") as f:
                f.write(textwrap.dedent(text))
            os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
        self.log = os.path.join(self.dir.name, "calls.log")

    def tearDown(self):
        self.dir.cleanup()

    def run_script(self, *args, missing=()):
        env = dict(os.environ, PATH=self.bin + os.pathsep + os.environ["PATH"], FAKE_LOG=self.log,
                   FAKE_MISSING=" ".join(missing))
        return subprocess.run([SCRIPT, *args], env=env, capture_output=True, text=True, timeout=60)

    def calls(self):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as f:
            return f.read().splitlines()

    def listed(self):
        result = self.run_script("--list")
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout.split()

    def test_help_prints_usage_and_touches_nothing(self):
        for flag in ("--help", "-h"):
            result = self.run_script(flag)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertTrue(result.stdout.startswith("usage: deploy/install-deps"), result.stdout)
            self.assertEqual(self.calls(), [], "--help must not query or install packages")

    def test_unknown_argument_is_named_and_exits_2(self):
        result = self.run_script("--yes")
        self.assertEqual(result.returncode, 2)
        self.assertIn("unknown argument '--yes'", result.stderr)
        self.assertEqual(self.calls(), [])

    def test_list_has_the_python_modules_and_no_duplicates(self):
        packages = self.listed()
        for needed in ("python3-yaml", "python3-jsonschema", "openssl", "valgrind", "stress-ng", "rt-tests", "strace",
                       "iproute2"):
            self.assertIn(needed, packages)
        self.assertEqual(len(packages), len(set(packages)), packages)
        self.assertEqual(self.calls(), [])

    def test_everything_installed_skips_apt(self):
        result = self.run_script()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(f"all {len(self.listed())} packages already installed", result.stdout)
        self.assertFalse([c for c in self.calls() if not c.startswith("dpkg-query")], self.calls())

    def test_missing_packages_are_installed_and_only_they(self):
        result = self.run_script(missing=("python3-jsonschema", "valgrind"))
        self.assertEqual(result.returncode, 0, result.stderr)
        apt = [c for c in self.calls() if c.startswith("apt-get")]
        self.assertEqual(apt, ["apt-get update -q",
                               "apt-get install -y -q --no-install-recommends python3-jsonschema valgrind"])

    def test_check_names_the_missing_and_installs_nothing(self):
        result = self.run_script("--check", missing=("strace",))
        self.assertEqual(result.returncode, 1)
        self.assertIn("missing: strace", result.stdout)
        self.assertFalse([c for c in self.calls() if not c.startswith("dpkg-query")], self.calls())
        self.assertEqual(self.run_script("--check").returncode, 0)


if __name__ == "__main__":
    unittest.main()
