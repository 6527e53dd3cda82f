"""deploy/scara_deploy/shm_segments.py and deploy/shm-clean: a segment is removed only when no live process
maps it (checked through /proc/*/maps). Real files and a real process that maps one, in a scratch
folder standing for /dev/shm; no DDS."""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import launcher_env
from scara_deploy import shm_segments

SHM_CLEAN = os.path.join(launcher_env.REPO, "deploy", "shm-clean")


class ShmSegments(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="scara-shm-")
        self.names = [shm_segments.PREFIX + suffix for suffix in ("01.0f_0.0.1.4", "01.0f_0.0.2.4", "01.0f_0.0.3.3")]
        for name in self.names:
            with open(os.path.join(self.dir, name), "wb") as handle:
                handle.write(b"\0" * 4096)
        with open(os.path.join(self.dir, "not_a_segment"), "wb") as handle:
            handle.write(b"x")
        # A live process maps the first segment, as a Fast DDS writer maps its data-sharing pool.
        mapped = os.path.join(self.dir, self.names[0])
        self.holder = subprocess.Popen(
            [sys.executable, "-c", "import mmap, sys, time\nf = open(sys.argv[1], 'r+b')\n"
             "m = mmap.mmap(f.fileno(), 4096)\nprint('mapped', flush=True)\ntime.sleep(60)", mapped],
            stdout=subprocess.PIPE, text=True)
        self.assertEqual(self.holder.stdout.readline().strip(), "mapped")

    def tearDown(self):
        self.holder.kill()
        self.holder.wait()
        for name in os.listdir(self.dir):
            os.unlink(os.path.join(self.dir, name))
        os.rmdir(self.dir)

    def test_only_segments_no_live_process_maps_are_removed(self):
        self.assertEqual(shm_segments.present(self.dir), sorted(self.names))
        names, _ = shm_segments.mapped(self.dir)
        self.assertEqual(names, {self.names[0]})
        gone, kept, _ = shm_segments.clean(dry_run=True, shm_dir=self.dir)
        self.assertEqual(gone, sorted(self.names[1:]))
        self.assertEqual(kept, [self.names[0]])
        self.assertEqual(len(os.listdir(self.dir)), 4, "a dry run removes nothing")
        gone, kept, _ = shm_segments.clean(shm_dir=self.dir)
        self.assertEqual(gone, sorted(self.names[1:]))
        self.assertEqual(sorted(os.listdir(self.dir)), sorted([self.names[0], "not_a_segment"]))
        self.holder.kill()
        self.holder.wait()
        gone, _, _ = shm_segments.clean(shm_dir=self.dir)
        self.assertEqual(gone, [self.names[0]], "once its process is gone, its segment goes too")

    def test_candidates_limit_what_is_removed(self):
        gone, _, _ = shm_segments.clean(candidates=[self.names[0], self.names[2]], shm_dir=self.dir)
        self.assertEqual(gone, [self.names[2]])
        self.assertTrue(os.path.exists(os.path.join(self.dir, self.names[1])), "not a candidate: kept")

    def test_a_segment_that_goes_while_we_look_is_no_error(self):
        """Two deployments at once: the other one's clean shutdown removes its segment between our
        listing and our owner check (seen: bench/two_deployments' launcher failed its teardown with
        FileNotFoundError)."""
        real = shm_segments.mapped
        calls = []

        def mapped_while_the_other_deployment_cleans_up(shm_dir, proc):
            calls.append(1)
            if len(calls) == 2:
                os.unlink(os.path.join(self.dir, self.names[2]))
            names, _ = real(shm_dir, proc)
            return names, 1  # one process's maps unreadable: the owner check runs
        shm_segments.mapped = mapped_while_the_other_deployment_cleans_up
        try:
            gone, _, _ = shm_segments.clean(candidates=self.names[1:], shm_dir=self.dir)
        finally:
            shm_segments.mapped = real
        self.assertEqual(gone, [self.names[1]])

    def test_the_script_dry_run_then_clean(self):
        run = lambda *a: subprocess.run([sys.executable, SHM_CLEAN, "--shm-dir", self.dir, *a],  # noqa: E731
                                        capture_output=True, text=True, timeout=60)
        dry = run("--dry-run")
        self.assertEqual(dry.returncode, 0, dry.stderr)
        self.assertIn("2 segment(s) to remove, 1 kept", dry.stdout)
        self.assertIn(f"would remove {os.path.join(self.dir, self.names[1])}", dry.stdout)
        self.assertEqual(len(os.listdir(self.dir)), 4)
        done = run()
        self.assertIn("2 segment(s) removed, 1 kept", done.stdout)
        self.assertEqual(len(os.listdir(self.dir)), 2)
        bad = subprocess.run([sys.executable, SHM_CLEAN, "--shm-dir", self.dir + "-missing"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("--shm-dir: no such folder", bad.stderr)


if __name__ == "__main__":
    unittest.main()
