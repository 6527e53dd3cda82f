#!/usr/bin/env python3
"""Real report.json files against docs/report.schema.json, and their provenance against the run.

An in-process run (deploy/launch --inproc, and scara_inproc started directly) and a short lockstep
run over Fast DDS (deploy/launch --clock lockstep --duration 1) are validated with jsonschema; then
the provenance must be the run's: the scenario file's SHA-256, the --set list in order, the
source tree's `git rev-parse HEAD` and dirty state, the command line as given, the versions the
build found, this host, a start time within the run. The schema itself must refuse a report with
a field missing, renamed or re-typed. build_commit.cmake is run on scratch git repositories.

Run by ctest (tests/report/CMakeLists.txt, label report) with /usr/bin/python3, the Debian
interpreter that has python3-jsonschema; any python3 with jsonschema runs it too:

  /usr/bin/python3 tests/report/report_provenance_test.py --build-dir build --eigen-version 3.4.0 \
      --compiler-version 12.2.0 [--domain 199 --fastdds-version 2.9.1] [InprocReport|LockstepReport|RealtimeReport|BuildCommitScript]
"""
import argparse
import copy
import datetime
import hashlib
import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

try:
    import jsonschema
except ImportError:
    sys.exit(f"{sys.argv[0]}: needs the jsonschema module (Debian: apt-get install python3-jsonschema), "
             f"not found for {sys.executable}")

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAUNCH = os.path.join(SOURCE_DIR, "deploy", "launch")
SCHEMA_PATH = os.path.join(SOURCE_DIR, "docs", "report.schema.json")
OPTIONS = argparse.Namespace()  # filled from the command line in __main__


def run_command(argv, timeout_s, env=None):
    """Runs argv in its own process group; on a timeout the whole group is killed, so that no
    process of a deployment is left behind. Returns the CompletedProcess (output as text)."""
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               env=env, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        raise AssertionError(f"{shlex.join(argv)} did not end within {timeout_s} s:\n{output}")
    return subprocess.CompletedProcess(argv, process.returncode, output, None)


def environment_without_command_line():
    """The environment of this test minus SCARA_COMMAND_LINE: a value inherited from whatever
    started ctest would otherwise stand for the command of every run below."""
    env = dict(os.environ)
    env.pop("SCARA_COMMAND_LINE", None)
    return env


def git(*args):
    result = subprocess.run(["git", "-C", SOURCE_DIR, *args], capture_output=True, text=True)
    return result.stdout.strip() if result.returncode == 0 else None


def expected_commit():
    """(id, dirty) as build_commit.cmake finds them for this source tree."""
    toplevel = git("rev-parse", "--show-toplevel")
    if toplevel is None or os.path.realpath(toplevel) != os.path.realpath(SOURCE_DIR):
        return "unknown", None
    status = git("--no-optional-locks", "status", "--porcelain", "--untracked-files=no")
    return git("rev-parse", "--verify", "HEAD"), (None if status is None else status != "")


def utc_now_whole_seconds():
    return datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)


def load_schema():
    with open(SCHEMA_PATH) as handle:
        schema = json.load(handle)
    jsonschema.Draft202012Validator.check_schema(schema)
    return schema


def schema_errors(report):
    validator = jsonschema.Draft202012Validator(load_schema())
    return [f"{'/'.join(str(p) for p in error.absolute_path) or '(top)'}: {error.message}"
            for error in validator.iter_errors(report)]


def make_scenario_copy(folder):
    """A copy of the default scenario under a name with a space (quoted in the command line), with
    one more comment line: its hash differs from default.yaml's, so the report must have hashed
    the file this run was given."""
    with open(os.path.join(SOURCE_DIR, "deploy", "scenarios", "default.yaml"), "rb") as handle:
        text = handle.read()
    path = os.path.join(folder, "scenario copy.yaml")
    with open(path, "wb") as handle:
        handle.write(text + b"\n# copied by tests/report/report_provenance_test.py\n")
    return path


class ProvenanceChecks:
    """The checks every report's provenance must pass, shared by the run classes below."""

    def check_report(self, report, argv, scenario, overrides, started_after, ended_before, fastdds):
        errors = schema_errors(report)
        self.assertEqual(errors, [], "report.json does not match docs/report.schema.json")
        self.assertEqual(report["schema_version"], 1)
        p = report["provenance"]
        self.assertEqual(p["scenario"]["file"], os.path.abspath(scenario))
        with open(scenario, "rb") as handle:
            self.assertEqual(p["scenario"]["sha256"], hashlib.sha256(handle.read()).hexdigest())
        self.assertEqual(p["overrides"], overrides)
        commit, dirty = expected_commit()
        self.assertEqual(p["commit"]["id"], commit,
                         "the binary was built from another commit than the source tree's HEAD: rebuild")
        self.assertEqual(p["commit"]["dirty"], dirty,
                         "the tree's tracked files changed since the binary was built: rebuild")
        self.assertEqual(p["command_line"], shlex.join(argv))
        self.assertEqual(shlex.split(p["command_line"]), argv)
        self.assertEqual(p["versions"]["fastdds"], fastdds)
        self.assertIsNone(p["versions"]["cyclonedds"])
        self.assertEqual(p["versions"]["eigen"], OPTIONS.eigen_version)
        self.assertIn(OPTIONS.compiler_version, p["versions"]["compiler"])
        self.assertEqual(p["host"], socket.gethostname())
        started = datetime.datetime.strptime(p["started_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(
            tzinfo=datetime.timezone.utc)
        self.assertLessEqual(started_after, started)
        self.assertLessEqual(started, ended_before)


class InprocReport(ProvenanceChecks, unittest.TestCase):
    """deploy/launch --inproc, then scara_inproc started directly."""

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="scara-report-inproc-")
        cls.scenario = make_scenario_copy(cls.folder)
        cls.overrides = ["controllers.fadsc.k=0.2", "loop.command_loss.hold_periods=25"]
        cls.out = os.path.join(cls.folder, "launch")
        # A standby, a scripted swap and a fault: the report's arbitration events and fault list are
        # then not empty, so their parts of the schema are checked against real values too.
        cls.argv = [LAUNCH, "--inproc", "--build-dir", OPTIONS.build_dir, "--scenario", cls.scenario,
                    "--duration", "0.5", "--standby", "fadsc", "--swap-at", "0.3:dsc", "--settle", "100",
                    "--fault", "silent:1@100+10", "--set", cls.overrides[0], "--set", cls.overrides[1],
                    "--out", cls.out]
        cls.started_after = utc_now_whole_seconds()
        cls.result = run_command(cls.argv, 60, environment_without_command_line())
        cls.ended_before = utc_now_whole_seconds() + datetime.timedelta(seconds=1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    def report(self, out):
        with open(os.path.join(out, "report.json")) as handle:
            return json.load(handle)

    def test_launched_report_matches_the_schema_and_the_run(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout)
        report = self.report(self.out)
        self.assertEqual([e["kind"] for e in report["arbitration"]["events"]], ["swap"])
        self.assertEqual(report["faults"], ["silent:1@100+10"])
        self.check_report(report, self.argv, self.scenario, self.overrides, self.started_after,
                          self.ended_before, fastdds=None)

    def test_a_binary_started_directly_reports_its_own_argv(self):
        # A folder name with a space and a quote: the C++ quoting must read back as Python's.
        out = os.path.join(self.folder, "direct run's out")
        argv = [os.path.join(OPTIONS.build_dir, "components", "inproc", "scara_inproc"), "--scenario", self.scenario,
                "--duration", "0.2", "--set", "controllers.ctc.kp=[4.0e4, 4.0e4, 4.0e4, 4.0e4]", "--controller", "dsc",
                "--out", out, "--quiet"]
        started_after = utc_now_whole_seconds()
        result = run_command(argv, 60, environment_without_command_line())
        ended_before = utc_now_whole_seconds() + datetime.timedelta(seconds=1)
        self.assertEqual(result.returncode, 0, result.stdout)
        self.check_report(self.report(out), argv, self.scenario, ["controllers.ctc.kp=[4.0e4, 4.0e4, 4.0e4, 4.0e4]"],
                          started_after, ended_before, fastdds=None)

    def test_the_schema_refuses_a_missing_renamed_or_retyped_field(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout)
        report = self.report(self.out)
        self.assertEqual(schema_errors(report), [])

        def broken(change):
            copied = copy.deepcopy(report)
            change(copied)
            return schema_errors(copied)

        self.assertTrue(broken(lambda r: r.pop("schema_version")))
        self.assertTrue(broken(lambda r: r.__setitem__("version", r.pop("schema_version"))))   # renamed
        self.assertTrue(broken(lambda r: r["provenance"]["scenario"].pop("sha256")))
        self.assertTrue(broken(lambda r: r["provenance"].__setitem__("overrides", "controllers.fadsc.k=0.2")))
        self.assertTrue(broken(lambda r: r["provenance"]["commit"].__setitem__("id", "main")))
        self.assertTrue(broken(lambda r: r["provenance"]["versions"].pop("eigen")))
        self.assertTrue(broken(lambda r: r["joints"][0].__setitem__("mape", None)))   # in-process: never null
        self.assertTrue(broken(lambda r: r.__setitem__("deadline_misses", None)))
        self.assertTrue(broken(lambda r: r.pop("faults")))
        self.assertTrue(broken(lambda r: r.__setitem__("joints", r["joints"][:3])))
        self.assertTrue(broken(lambda r: r.__setitem__("undocumented", 1)))


class LockstepReport(ProvenanceChecks, unittest.TestCase):
    """deploy/launch --clock lockstep --duration 1: the report scara_monitor writes and deploy/launch
    completes."""

    @classmethod
    def setUpClass(cls):
        if OPTIONS.fastdds_version is None:
            raise AssertionError("LockstepReport needs --fastdds-version (the version the build found)")
        cls.folder = tempfile.mkdtemp(prefix="scara-report-lockstep-")
        cls.scenario = make_scenario_copy(cls.folder)
        cls.overrides = ["controllers.fadsc.k=0.2", "loop.command_loss.hold_periods=25"]
        cls.out = os.path.join(cls.folder, "run")
        # A scripted swap: the plant's arbitration events and what deploy/launch adds to them.
        cls.argv = [LAUNCH, "--clock", "lockstep", "--duration", "1", "--domain", str(OPTIONS.domain),
                    "--build-dir", OPTIONS.build_dir, "--scenario", cls.scenario, "--swap-at", "0.4:dsc",
                    "--settle", "100",
                    "--set", cls.overrides[0], "--set", cls.overrides[1], "--out", cls.out]
        cls.started_after = utc_now_whole_seconds()
        cls.result = run_command(cls.argv, 150, environment_without_command_line())
        cls.ended_before = utc_now_whole_seconds() + datetime.timedelta(seconds=1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    def test_report_matches_the_schema_and_the_run(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout)
        with open(os.path.join(self.out, "report.json")) as handle:
            report = json.load(handle)
        self.assertEqual(report["clock"], "lockstep")
        self.assertTrue(report["complete"])
        self.assertIn("processes", report)   # deploy/launch completed it, and the result still validates
        self.assertEqual([e["kind"] for e in report["arbitration"]["swaps"]], ["swap"])
        self.assertEqual(report["arbitration"]["launcher_swaps"][0]["result"], "done")
        self.check_report(report, self.argv, self.scenario, self.overrides, self.started_after, self.ended_before,
                          fastdds=OPTIONS.fastdds_version)
        # A distributed report without the plant's final figures (null) is valid; a null
        # where the monitor always has a figure is not.
        without_plant = dict(report, deadline_misses=None, loop_latency_us=None, arbitration=None, diverged=None)
        self.assertEqual(schema_errors(without_plant), [])
        self.assertTrue(schema_errors(dict(report, lost_samples=None)))
        self.assertTrue(schema_errors({k: v for k, v in report.items() if k != "coverage"}))

    def test_the_stand_in_comes_from_the_same_library_and_validates(self):
        """The monitor died: scara_monitor --stand-in writes report.json from the plant's status file,
        the trace and the launcher's record (as deploy/launch runs it), and it validates too."""
        self.assertEqual(self.result.returncode, 0, self.result.stdout)
        scratch = os.path.join(self.folder, "stand-in")
        os.makedirs(scratch)
        for name in ("live_plant.json", "trace.csv", "launch.json"):
            shutil.copy(os.path.join(self.out, name), scratch)
        monitor = os.path.join(OPTIONS.build_dir, "components", "nodes", "monitor", "scara_monitor")
        argv = [monitor, "--domain", str(OPTIONS.domain), "--scenario", self.scenario, "--clock", "lockstep",
                "--out", scratch, "--launch-record", os.path.join(scratch, "launch.json"),
                "--stand-in", os.path.join(scratch, "live_plant.json")]
        result = run_command(argv, 30)
        self.assertEqual(result.returncode, 0, result.stdout)
        with open(os.path.join(scratch, "report.json")) as handle:
            stand_in = json.load(handle)
        self.assertEqual(schema_errors(stand_in), [])
        with open(os.path.join(self.out, "report.json")) as handle:
            report = json.load(handle)
        self.assertFalse(stand_in["complete"])
        self.assertIn("the monitor wrote no report", stand_in["note"])
        self.assertIn("status file", stand_in["arbitration"]["source"])
        self.assertEqual(stand_in["periods"], report["periods"])
        self.assertEqual(stand_in["processes"], report["processes"])
        # The tracking figures of the whole trace are the monitor's own, to the last bit.
        self.assertEqual(stand_in["joints"], report["joints"])
        self.assertEqual([e["to_kind"] for e in stand_in["arbitration"]["swaps"]],
                         [e["to_kind"] for e in report["arbitration"]["swaps"]])


class RealtimeReport(unittest.TestCase):
    """deploy/launch --clock realtime --duration 1 with a standby: the report of the clock a user
    runs validates too (its keys only a clock has: takeover_ms, loop_latency_us, release_slips)."""

    def test_a_realtime_report_matches_the_schema(self):
        folder = tempfile.mkdtemp(prefix="scara-report-realtime-")
        self.addCleanup(shutil.rmtree, folder, True)
        out = os.path.join(folder, "run")
        argv = [LAUNCH, "--clock", "realtime", "--duration", "1", "--domain", str(OPTIONS.domain),
                "--build-dir", OPTIONS.build_dir, "--standby", "dsc", "--out", out]
        result = run_command(argv, 150, environment_without_command_line())
        # 3: a host stall long enough for the command-loss policy's safe stop; never a failed process
        self.assertIn(result.returncode, (0, 3), result.stdout)
        with open(os.path.join(out, "report.json")) as handle:
            report = json.load(handle)
        self.assertEqual(report["clock"], "realtime")
        self.assertEqual(schema_errors(report), [])
        self.assertIn("processes", report)
        self.assertEqual(report["arbitration"]["source"], "the plant's final Metrics (DDS)")
        for key in ("loop_latency_us", "release_slips", "lockstep_watchdog_expiries"):
            self.assertIn(key, report)


class BuildCommitScript(unittest.TestCase):
    """components/monitor/provenance/build_commit.cmake on scratch repositories: the commit and the
    dirty flag of the tree it is pointed at, "unknown" outside a checkout of its own, and a header
    rewritten only when its text changes (so that an unchanged tree rebuilds nothing)."""

    SCRIPT = os.path.join(SOURCE_DIR, "components", "monitor", "provenance", "build_commit.cmake")

    def setUp(self):
        self.folder = tempfile.mkdtemp(prefix="scara-build-commit-")
        self.header = os.path.join(self.folder, "out", "scara_build_commit.hpp")
        self.env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@localhost", GIT_COMMITTER_NAME="t",
                        GIT_COMMITTER_EMAIL="t@localhost", GIT_CONFIG_NOSYSTEM="1", HOME=self.folder)

    def tearDown(self):
        shutil.rmtree(self.folder, ignore_errors=True)

    def git(self, repo, *args):
        return subprocess.run(["git", "-C", repo, *args], check=True, capture_output=True, text=True,
                              env=self.env).stdout.strip()

    def generate(self, source):
        subprocess.run([OPTIONS.cmake, f"-DSOURCE_DIR={source}", f"-DOUTPUT={self.header}", "-P", self.SCRIPT],
                       check=True, capture_output=True, env=self.env)
        with open(self.header) as handle:
            text = handle.read()
        commit = text.split('#define SCARA_BUILD_COMMIT "')[1].split('"')[0]
        dirty = int(text.split("#define SCARA_BUILD_DIRTY ")[1].split()[0])
        return commit, dirty

    def test_commit_dirty_flag_and_rewrites(self):
        repo = os.path.join(self.folder, "repo")
        os.makedirs(repo)
        self.git(repo, "init", "-q")
        with open(os.path.join(repo, "a.txt"), "w") as handle:
            handle.write("one\n")
        self.git(repo, "add", "a.txt")
        self.git(repo, "commit", "-q", "-m", "one")
        first = self.git(repo, "rev-parse", "HEAD")
        self.assertEqual(self.generate(repo), (first, 0))
        mtime = os.stat(self.header).st_mtime_ns
        os.utime(self.header, ns=(mtime - 10**9, mtime - 10**9))   # a rewrite would move it forward again
        self.assertEqual(self.generate(repo), (first, 0))
        self.assertEqual(os.stat(self.header).st_mtime_ns, mtime - 10**9, "unchanged text was rewritten")
        with open(os.path.join(repo, "untracked.txt"), "w") as handle:
            handle.write("never built\n")
        self.assertEqual(self.generate(repo), (first, 0))          # untracked files are not built in
        with open(os.path.join(repo, "a.txt"), "a") as handle:
            handle.write("two\n")
        self.assertEqual(self.generate(repo), (first, 1))
        self.git(repo, "commit", "-q", "-am", "two")
        second = self.git(repo, "rev-parse", "HEAD")
        self.assertNotEqual(first, second)
        self.assertEqual(self.generate(repo), (second, 0))

    def test_unknown_outside_a_checkout_of_its_own(self):
        plain = os.path.join(self.folder, "plain")
        os.makedirs(plain)
        self.assertEqual(self.generate(plain), ("unknown", -1))
        # A folder inside some other repository (a tarball unpacked in one): that HEAD is not its.
        outer = os.path.join(self.folder, "outer")
        inner = os.path.join(outer, "unpacked")
        os.makedirs(inner)
        self.git(outer, "init", "-q")
        with open(os.path.join(outer, "x"), "w") as handle:
            handle.write("x\n")
        self.git(outer, "add", "x")
        self.git(outer, "commit", "-q", "-m", "x")
        self.assertEqual(self.generate(inner), ("unknown", -1))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", required=True, help="the build folder with the binaries")
    parser.add_argument("--domain", type=int, default=199, help="DDS domain id of the lockstep run")
    parser.add_argument("--fastdds-version", default=None, help="the Fast DDS version the build found")
    parser.add_argument("--eigen-version", required=True, help="the Eigen version the build found")
    parser.add_argument("--compiler-version", required=True, help="CMAKE_CXX_COMPILER_VERSION")
    parser.add_argument("--cmake", default="cmake", help="the cmake executable")
    OPTIONS, rest = parser.parse_known_args()
    OPTIONS.build_dir = os.path.abspath(OPTIONS.build_dir)
    if not 0 <= OPTIONS.domain <= 232:
        parser.error(f"--domain {OPTIONS.domain}: a DDS domain id is 0..232")
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
