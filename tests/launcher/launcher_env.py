"""Where the launcher's code, the repository and the build are, for tests/launcher (no test here).
The unit tests (test_*.py) need neither a build nor DDS; the acceptance tests (acceptance_*.py)
run the real scara_inproc of $SCARA_BUILD_DIR (ctest sets it to the build folder)."""
import os
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIB = os.path.join(REPO, "deploy")
if LIB not in sys.path:
    sys.path.insert(0, LIB)
BUILD = os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build"))
LAUNCH = os.path.join(REPO, "deploy", "launch")
# DDS domain of anything that could reach a node by mistake: the launcher tests' own (180..189).
TEST_DOMAIN = 189


def scratch(test):
    """A fresh folder removed after `test` (a unittest.TestCase)."""
    folder = tempfile.TemporaryDirectory(prefix="scara-launcher-test-")
    test.addCleanup(folder.cleanup)
    return folder.name


def inproc_exe():
    return os.path.join(BUILD, "components", "inproc", "scara_inproc")


def require_build(test):
    """The acceptance tests run the real binaries: a missing build is a failure, not a skip."""
    test.assertTrue(os.access(inproc_exe(), os.X_OK),
                    f"{inproc_exe()} not built (set SCARA_BUILD_DIR or build first); the acceptance tests need it")
