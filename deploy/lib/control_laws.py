"""The registered control laws, as the C++ registry lists them (scara/controller/control_laws.hpp).

Every Python entry point (deploy/launch, deploy/swap) takes its choices from here, so a law
registered in the controller core is accepted everywhere without editing a list.
"""
import os
import subprocess
import sys

_CACHE = {}


def names(build_dir, prog="deploy/launch"):
    """The laws' names in registry order, read from `scara_inproc --list-control-laws`."""
    build_dir = os.path.abspath(build_dir)
    if build_dir not in _CACHE:
        exe = os.path.join(build_dir, "components", "inproc", "scara_inproc")
        if not os.access(exe, os.X_OK):
            sys.exit(f"{prog}: {exe} not found or not executable; build first: "
                     f"cmake -S . -B build && cmake --build build -j2")
        try:
            listed = subprocess.run([exe, "--list-control-laws"], check=True, capture_output=True, text=True,
                                    timeout=60).stdout
        except (subprocess.SubprocessError, OSError) as error:
            sys.exit(f"{prog}: could not list the control laws with {exe}: {error}")
        _CACHE[build_dir] = [line.split("\t", 1)[0] for line in listed.splitlines() if line.strip()]
    return _CACHE[build_dir]
