"""The registered control laws, as the C++ registry lists them (scara/controller/control_laws.hpp).

Every Python entry point (deploy/launch, deploy/swap) takes its choices from here, so a law
registered in the controller core is accepted everywhere without editing a list.
"""
import os
import subprocess

from . import exit_codes
_CACHE = {}


def inproc_exe(build_dir):
    return os.path.join(os.path.abspath(build_dir), "components", "inproc", "scara_inproc")


def names_if_built(build_dir, prog="deploy/launch"):
    """The laws' names in registry order, read from `scara_inproc --list-control-laws`; None when
    there is no build to ask (a help text can still be printed: it then says how to get them)."""
    exe = inproc_exe(build_dir)
    if exe not in _CACHE:
        if not os.access(exe, os.X_OK):
            return None
        try:
            listed = subprocess.run([exe, "--list-control-laws"], check=True, capture_output=True, text=True,
                                    timeout=60).stdout
        except (subprocess.SubprocessError, OSError) as error:
            exit_codes.refuse(prog, f"could not list the control laws with {exe}: {error}")
        _CACHE[exe] = [line.split("\t", 1)[0] for line in listed.splitlines() if line.strip()]
    return _CACHE[exe]


def build_first(build_dir):
    return (f"{inproc_exe(build_dir)} not found or not executable; build first: "
            f"cmake -S . -B build && cmake --build build -j2")


def names(build_dir, prog="deploy/launch"):
    """names_if_built, or refuse (exit 2) naming the missing binary and how to build it."""
    kinds = names_if_built(build_dir, prog)
    if kinds is None:
        exit_codes.refuse(prog, build_first(build_dir))
    return kinds
