"""Where a study's runs execute (deploy/sweep, deploy/tune; docs/sweep.md "On a cluster: Dask").

Three executors, one interface (`StudyExecutor`: submit, as_completed, close):
  dask (default)   a Dask LocalCluster on this machine: `jobs` single-threaded workers in this
                   process (threads; nothing listens on a network port, no dashboard);
  --scheduler URL  an existing Dask cluster (tcp://HOST:PORT);
  threads          a plain thread pool, the executor before Dask (bench/sweep_throughput compares).

Every run is one job: `run_inproc(argv)` runs scara_inproc into a temporary folder on the worker
and hands back (exit status, report.json's text, stderr). The client writes the run's folder, so
workers need the same binaries at the same paths (the same install prefix or checkout on every
machine) but no shared file system. The job uses the standard library only and travels by value
(cloudpickle), so a worker needs nothing of this repository on its sys.path.
"""
import concurrent.futures
import os
import sys

DEBIAN_PYTHON = "/usr/bin/python3"
EXECUTORS = ("dask", "threads")


def check_options(prog, executor, scheduler, jobs):
    """Refuses (exit 2, naming the option and the rule) what the executor cannot take; with
    --executor dask, imports Dask (import_dask: may re-execute under Debian's python3). Called
    before any run starts."""
    from scara_deploy import exit_codes
    if jobs < 1:
        exit_codes.refuse(prog, f"--jobs must be >= 1, got {jobs}")
    if scheduler and executor != "dask":
        exit_codes.refuse(prog, f"--scheduler {scheduler}: needs --executor dask, got --executor {executor}")
    if scheduler and not scheduler.startswith(("tcp://", "tls://")):
        exit_codes.refuse(prog, f"--scheduler {scheduler!r}: must be an address like tcp://HOST:PORT")
    if executor == "dask":
        import_dask(prog)


def import_dask(prog):
    """distributed, re-executing the running script under Debian's python3 when the python running
    it has no Dask: python3-distributed is a Debian package, and the python3 first on PATH need not
    be Debian's. Exits 2 naming the package when neither has it."""
    try:
        import distributed
        return distributed
    except ImportError:
        pass
    if (os.path.realpath(sys.executable) != os.path.realpath(DEBIAN_PYTHON) and os.access(DEBIAN_PYTHON, os.X_OK)
            and not os.environ.get("SCARA_DASK_REEXEC")):
        os.environ["SCARA_DASK_REEXEC"] = "1"  # once: a Debian python without Dask must not loop
        os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, os.path.abspath(sys.argv[0])] + sys.argv[1:])
    sys.stderr.write(f"{prog}: Dask not found: the Debian package python3-distributed (deploy/install-deps "
                     f"installs it) for {DEBIAN_PYTHON}; or run with --executor threads\n")
    sys.exit(2)


def run_inproc(argv):
    """The job, on a worker: scara_inproc `argv` (without --out) into a temporary folder.
    Returns (exit status, report.json text or None, stderr)."""
    import shutil
    import socket
    import subprocess
    import tempfile
    if not os.access(argv[0], os.X_OK):
        return 127, None, f"{argv[0]}: not found on worker {socket.gethostname()} (docs/sweep.md: same paths everywhere)"
    folder = tempfile.mkdtemp(prefix="scara-study-run-")
    try:
        result = subprocess.run(list(argv) + ["--out", folder], capture_output=True, text=True)
        path = os.path.join(folder, "report.json")
        report = None
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as handle:
                report = handle.read()
        return result.returncode, report, result.stderr
    finally:
        shutil.rmtree(folder, ignore_errors=True)


class StudyExecutor:
    """submit(fn, *args) -> future; map(fn, items) -> futures; as_completed(futures) yields them as
    they finish; close()."""

    def __init__(self, kind, jobs, scheduler, prog):
        """The options are check_options()'s, already checked."""
        self.kind, self.cluster, self.client, self.pool = kind, None, None, None
        if kind == "threads":
            self.pool = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
            self.where = f"a thread pool of {jobs}"
            return
        distributed = import_dask(prog)
        try:
            import cloudpickle
            cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the job travels by value
        except (ImportError, AttributeError):
            pass  # an older cloudpickle: workers then need deploy/ on their sys.path
        self._as_completed = distributed.as_completed
        if scheduler:
            try:
                self.client = distributed.Client(scheduler, timeout="20s")
            except (OSError, TimeoutError) as error:
                sys.stderr.write(f"{prog}: --scheduler {scheduler}: cannot connect ({error})\n")
                sys.exit(2)
            workers = len(self.client.scheduler_info().get("workers", {}))
            self.where = f"the Dask cluster at {scheduler} ({workers} workers)"
        else:
            self.cluster = distributed.LocalCluster(n_workers=jobs, threads_per_worker=1, processes=False,
                                                    dashboard_address=None)  # inproc://: no socket at all
            self.client = distributed.Client(self.cluster)
            self.where = f"a Dask LocalCluster of {jobs} workers"

    def submit(self, fn, *args):
        if self.pool is not None:
            return self.pool.submit(fn, *args)
        return self.client.submit(fn, *args, pure=False)

    def map(self, fn, items):
        """One job per item, submitted in one batch (one scheduler message, not one per job)."""
        if self.pool is not None:
            return [self.pool.submit(fn, item) for item in items]
        return self.client.map(fn, items, pure=False)

    def as_completed(self, futures):
        if self.pool is not None:
            return concurrent.futures.as_completed(futures)
        return self._as_completed(futures)

    def close(self):
        if self.pool is not None:
            self.pool.shutdown()
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
