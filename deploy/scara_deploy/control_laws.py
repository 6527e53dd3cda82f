"""The registered control laws, as the C++ registry lists them (scara/controller/control_laws.hpp).

Every Python entry point (deploy/launch, deploy/swap, deploy/sweep) takes its choices from here, so a
law registered in the controller core, or loaded from a plugin, is accepted everywhere without editing
a list.

Plugin laws (docs/control-laws.md "Loading"): `--law-plugin FILE` (repeatable) on each tool; the files
travel to every process a tool starts in the environment variable SCARA_LAW_PLUGINS (absolute paths,
':'-separated), which the C++ registry reads at start-up (scara/controller/control_laws.hpp).
"""
import os
import subprocess

from . import exit_codes
_CACHE = {}
PLUGINS_VARIABLE = "SCARA_LAW_PLUGINS"


def plugin_arguments(argv):
    """The FILE of every `--law-plugin FILE` / `--law-plugin=FILE` in argv (read before the parser is
    built: the --controller choices include the plugins' laws)."""
    files = []
    for i, a in enumerate(argv):
        if a == "--law-plugin" and i + 1 < len(argv):
            files.append(argv[i + 1])
        elif a.startswith("--law-plugin="):
            files.append(a.split("=", 1)[1])
    return files


def use_plugins(files, prog):
    """Adds `files` (checked to exist) to SCARA_LAW_PLUGINS, so that the registry listing below and
    every process started from here load them; returns the whole list."""
    current = [f for f in os.environ.get(PLUGINS_VARIABLE, "").split(":") if f]
    for f in files:
        path = os.path.abspath(f)
        if not os.path.isfile(path):
            exit_codes.refuse(prog, f"--law-plugin {f}: no such file (a control-law plugin, e.g. libpd_gravity.so "
                                    f"built with scara_add_control_law)")
        if path not in current:
            current.append(path)
    if current:
        os.environ[PLUGINS_VARIABLE] = ":".join(current)
    return current


def add_plugin_argument(parser):
    parser.add_argument("--law-plugin", action="append", default=[], metavar="FILE",
                        help="load a control-law plugin (.so built with scara_add_control_law; repeatable); "
                             "its law is then a KIND like dsc and fadsc (docs/control-laws.md); default: none")


def inproc_exe(build_dir):
    return os.path.join(os.path.abspath(build_dir), "components", "inproc", "scara_inproc")


def names_if_built(build_dir, prog="deploy/launch"):
    """The laws' names in registry order, read from `scara_inproc --list-control-laws`; None when
    there is no build to ask (a help text can still be printed: it then says how to get them)."""
    exe = inproc_exe(build_dir)
    key = (exe, os.environ.get(PLUGINS_VARIABLE, ""))
    if key not in _CACHE:
        if not os.access(exe, os.X_OK):
            return None
        try:
            listed = subprocess.run([exe, "--list-control-laws"], capture_output=True, text=True, timeout=60)
        except (subprocess.SubprocessError, OSError) as error:
            exit_codes.refuse(prog, f"could not list the control laws with {exe}: {error}")
        if listed.returncode != 0:
            # A refused plugin: scara_inproc names the file and what is wrong with it.
            exit_codes.refuse(prog, listed.stderr.strip().replace("scara_inproc: ", "", 1) or
                              f"{exe} --list-control-laws exited {listed.returncode}")
        _CACHE[key] = [line.split("\t", 1)[0] for line in listed.stdout.splitlines() if line.strip()]
    return _CACHE[key]


def build_first(build_dir):
    return (f"{inproc_exe(build_dir)} not found or not executable; build first: "
            f"cmake -S . -B build && cmake --build build -j2")


def names(build_dir, prog="deploy/launch"):
    """names_if_built, or refuse (exit 2) naming the missing binary and how to build it."""
    kinds = names_if_built(build_dir, prog)
    if kinds is None:
        exit_codes.refuse(prog, build_first(build_dir))
    return kinds
