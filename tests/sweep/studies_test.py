"""deploy/studies (issue 29 item 3): one command runs every study and writes the page, with
(a)-(d), each with its command and wall time. Small (--scale 0.05, 1 s runs) so it takes seconds;
docs/studies.md is the same command at full scale."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build"))
STUDIES = os.path.join(REPO, "deploy", "studies")


class Studies(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="studies-test-")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def test_one_command_writes_the_page_with_every_study_and_its_command(self):
        out, page = os.path.join(self.dir, "out"), os.path.join(self.dir, "page.md")
        result = subprocess.run([sys.executable, STUDIES, "--build-dir", BUILD, "--out", out, "--page", page,
                                 "--scale", "0.05", "--duration", "1"], capture_output=True, text=True, timeout=600)
        self.assertEqual(result.returncode, 0, result.stderr[-3000:])
        with open(page) as handle:
            text = handle.read()
        with open(os.path.join(out, "studies.md")) as handle:
            self.assertEqual(handle.read(), text)
        self.assertIn("At --scale 0.05", text)
        sections = re.split(r"^## ", text, flags=re.M)[1:]
        self.assertEqual([s[:3] for s in sections], ["(a)", "(b)", "(c)", "(d)"])
        for section in sections:
            self.assertRegex(section, r"\n    deploy/(sweep|tune) ", section[:80])
            self.assertRegex(section, r"\d+\.\d s", section[:80])  # its wall time
        # (a) sets the paper's FADSC MAPE beside the best per joint, both trajectories.
        self.assertEqual(len(re.findall(r"^\| [12] \| [1-4] \| ", sections[0], flags=re.M)), 8)
        self.assertIn("**The answer.**", sections[0])
        # (b) every law on both trajectories; (c) the four periods.
        self.assertEqual(len(re.findall(r"^\| [12] \| (dsc|fadsc|ctc) \| \d+ of \d+ \|", sections[1], flags=re.M)), 6)
        for period in ("0.2 ms", "0.5 ms", "1 ms", "2 ms"):
            self.assertIn(period, sections[2])
        self.assertIn("FADSC's tuned gains", sections[3])

    def test_a_scale_out_of_range_is_refused(self):
        result = subprocess.run([sys.executable, STUDIES, "--build-dir", BUILD, "--out", self.dir, "--scale", "2"],
                                capture_output=True, text=True, timeout=60)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--scale must be in (0, 1], got 2.0", result.stderr)


if __name__ == "__main__":
    unittest.main()
