"""deploy/sweep on Dask (issue 29 item 1): a `dask scheduler` and two `dask worker` processes on
127.0.0.1, started here and stopped by their pids, give the runs.csv rows of a thread pool; so
does the default LocalCluster. The scheduler and the workers listen on 127.0.0.1 only."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build"))
SWEEP = os.path.join(REPO, "deploy", "sweep")
GRID = ["--controller", "fadsc", "--controller", "dsc", "--trajectory", "1", "--trajectory", "2",
        "--grid", "controllers.fadsc.c1=0.5,2,5", "--duration", "0.3", "--no-plots"]


def sweep(out, *args):
    result = subprocess.run([sys.executable, SWEEP, "--build-dir", BUILD, *GRID, "--out", out, *args],
                            capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        raise AssertionError(f"deploy/sweep {' '.join(args)} exited {result.returncode}:\n{result.stderr}")
    return result


def rows(out):
    with open(os.path.join(out, "runs.csv")) as handle:
        return sorted(map(dict, csv.DictReader(handle)), key=json.dumps)


def listening_addresses(pid):
    """The local addresses of the TCP sockets `pid` listens on (ss -ltnp)."""
    output = subprocess.run(["ss", "-Hltnp"], capture_output=True, text=True, check=True).stdout
    return [line.split()[3] for line in output.splitlines() if f"pid={pid}," in line]


class SweepOnDask(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sweep-dask-test-")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.processes = []
        self.addCleanup(self.stop_all)

    def start(self, argv, name):
        log = open(os.path.join(self.dir, name + ".log"), "w")
        self.addCleanup(log.close)
        process = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                   cwd=self.dir)  # not the repository: the job must travel by value
        self.processes.append(process)
        return process

    def stop_all(self):
        for process in reversed(self.processes):  # by pid (each in its own process group)
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
                try:
                    process.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(process.pid, signal.SIGKILL)
                    process.wait()

    def test_a_scheduler_and_two_workers_on_loopback_give_the_rows_of_a_thread_pool(self):
        scheduler_file = os.path.join(self.dir, "scheduler.json")
        scheduler = self.start(["dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                # without it the HTTP server (health, metrics) still binds :8787 on every
                                # interface, --no-dashboard or not (distributed 2022.12; docs/sweep.md)
                                "--dashboard-address", "127.0.0.1:0",
                                "--scheduler-file", scheduler_file], "scheduler")
        deadline = time.monotonic() + 60
        while not os.path.isfile(scheduler_file) and time.monotonic() < deadline:
            self.assertIsNone(scheduler.poll(), "dask scheduler exited")
            time.sleep(0.1)
        with open(scheduler_file) as handle:
            address = json.load(handle)["address"]
        self.assertTrue(address.startswith("tcp://127.0.0.1:"), address)
        workers = [self.start(["dask", "worker", "--scheduler-file", scheduler_file, "--host", "127.0.0.1",
                               "--nthreads", "1", "--no-nanny", "--no-dashboard",
                               "--dashboard-address", "127.0.0.1:0",
                               "--local-directory", os.path.join(self.dir, f"worker{i}")], f"worker{i}")
                   for i in range(2)]
        import distributed
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        on_cluster = os.path.join(self.dir, "cluster")
        result = sweep(on_cluster, "--scheduler", address)
        self.assertIn("(2 workers)", result.stderr)
        for process in [scheduler] + workers:
            addresses = listening_addresses(process.pid)
            self.assertTrue(addresses, f"pid {process.pid} listens on nothing")
            for local in addresses:
                self.assertTrue(local.startswith("127.0.0.1:"), f"pid {process.pid} listens on {local}")
        threads = os.path.join(self.dir, "threads")
        sweep(threads, "--executor", "threads")
        self.assertEqual(len(rows(on_cluster)), 2 * 2 * 3)
        self.assertEqual(rows(on_cluster), rows(threads))

    def test_the_default_local_cluster_gives_the_rows_of_a_thread_pool(self):
        local = os.path.join(self.dir, "local")
        result = sweep(local)
        self.assertIn("a Dask LocalCluster of", result.stderr)
        threads = os.path.join(self.dir, "threads")
        sweep(threads, "--executor", "threads")
        self.assertEqual(len(rows(local)), 2 * 2 * 3)
        self.assertEqual(rows(local), rows(threads))
        # Resumable as before: a second run into the same folder runs nothing.
        again = sweep(local)
        self.assertIn("12 runs (0 ran, 12 kept", again.stdout)

    def test_a_scheduler_that_is_no_address_is_refused_before_any_run(self):
        result = subprocess.run([sys.executable, SWEEP, "--build-dir", BUILD, *GRID, "--out",
                                 os.path.join(self.dir, "bad"), "--scheduler", "127.0.0.1:8786"],
                                capture_output=True, text=True, timeout=60)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--scheduler '127.0.0.1:8786': must be an address like tcp://HOST:PORT", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "bad", "runs")))


if __name__ == "__main__":
    unittest.main()
