"""What the dashboard's Python tests share: stopping what they started by its process group."""
import os
import signal
import subprocess


def stop_group(proc, timeout=60):
    """SIGTERM to `proc`'s process group (it was started with start_new_session), SIGKILL after
    `timeout` s; nothing when it has ended already."""
    if proc is None or proc.poll() is not None:
        return
    os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
