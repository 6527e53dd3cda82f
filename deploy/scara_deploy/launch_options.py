"""deploy/launch's one command-line parser: every option of both modes, each with its default and
the mode it applies to, so that `deploy/launch --help` lists them all.

The multi-process-only options have no argparse default (None): whether the user gave one is what
refuses it with --inproc, and `apply_defaults` then fills in MULTIPROCESS_DEFAULTS, the same table
the help text quotes.
"""
import argparse
import os

from . import control_laws

BUILD_FIRST = "run cmake --build first to list the registered laws"

# Multi-process defaults, applied after parsing (help texts quote them from here).
MULTIPROCESS_DEFAULTS = {
    "clock": "lockstep",
    "domain": None,                 # the domain_id of --dds-config
    "failover_after": None,         # the scenario's loop.failover_after_periods
    "deadline_fraction": None,      # the plant's own (0.9)
    "expect_command_writers": None,  # one per controller started
    "expect_state_readers": None,   # trajgen + monitor + one per controller
    "rt_priority": None,
    "cpu": None,
    "discovery_timeout": 20.0,
    "status_interval": 1.0,
    "secure": False,
    "security_dir": None,           # <build>/security
    "placement": None,              # deploy/placement.yaml
    "dds_config": None,             # deploy/dds/topics.yaml
    "hosts": None,                  # every process on this host, on 127.0.0.1
    "controller_vendor": "fastdds",
}
SETTLE_DEFAULT = 1000


MODE_BOTH = "options of both modes (--inproc and multi-process)"
MODE_MULTI = "multi-process only (without --inproc)"


def default_build_dir(repo):
    return os.environ.get("SCARA_BUILD_DIR", os.path.join(repo, "build"))


def build_dir_of(argv, repo):
    """--build-dir from the command line (or the default) before the real parse: the control laws
    the parser offers come from that build."""
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--build-dir", default=default_build_dir(repo))
    known, _ = pre.parse_known_args(argv)
    return known.build_dir


def topics_domain(repo):
    """For the help text: the default domain as deploy/dds/topics.yaml has it now."""
    from . import dds_config
    path = os.path.join(repo, "deploy", "dds", "topics.yaml")
    try:
        return f"{dds_config.load(path)['domain_id']} in deploy/dds/topics.yaml"
    except dds_config.DdsConfigError as error:
        return f"deploy/dds/topics.yaml: {error}"


def positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not (value > 0.0) or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return value


def build_parser(kinds, repo, description=None):
    """The parser. `kinds`: the registered control laws, or None when there is no build to ask
    (the help text then says how to get the list, and any kind is parsed; the run is refused later
    for want of a build anyway)."""
    laws = ", ".join(kinds) if kinds else f"a registered control law ({BUILD_FIRST})"
    parser = argparse.ArgumentParser(prog="deploy/launch", description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--inproc", action="store_true",
                        help="run every core in one process, no DDS (scara_inproc); default: off, the multi-process "
                             "deployment over Fast DDS")
    both = parser.add_argument_group(MODE_BOTH)
    both.add_argument("--scenario", default="default", metavar="NAME|FILE.yaml",
                      help="scenario name in deploy/scenarios, or a .yaml path; default: default")
    control_laws.add_plugin_argument(both)
    both.add_argument("--controller", default="fadsc", choices=kinds, metavar="KIND",
                      help=f"the active controller (id 1): {laws}; default: fadsc")
    both.add_argument("--trajectory", type=int, default=1, choices=[1, 2],
                      help="1 = mixed sine, 2 = triangle; default: 1")
    both.add_argument("--duration", type=positive_float, default=None, metavar="S",
                      help="simulated seconds; default: the scenario's duration")
    both.add_argument("--out", default=None, metavar="DIR",
                      help="output folder; default: runs/inproc-<controller>-<trajectory> with --inproc, "
                           "runs/dds-<clock>-<controller>-<trajectory> otherwise")
    both.add_argument("--disturbance", default="on", choices=["on", "off"],
                      help="on: friction and model uncertainty as in the scenario; off: none; default: on")
    both.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                      help="override a scenario value, e.g. controllers.fadsc.k=15 (repeatable); default: none")
    both.add_argument("--standby", action="append", default=[], choices=kinds, metavar="KIND",
                      help=f"also start a standby controller of KIND (ids 2.. in order; repeatable): {laws}; "
                           f"default: none")
    both.add_argument("--swap-at", action="append", default=[], metavar="T:KIND",
                      help="a KIND controller joins at period round(T / T_s) and takes over --settle periods later, "
                           "the same period in every clock (repeatable); default: none")
    both.add_argument("--settle", type=int, default=None, metavar="N",
                      help=f"periods a swapped-in controller answers before its promotion; default: {SETTLE_DEFAULT}")
    both.add_argument("--fault", action="append", default=[], metavar="SPEC",
                      help="inject a fault by period (repeatable): silent:ID@P+N, nan:ID@P+N, late:ID@P+N, drop-state@P+N, "
                           "drop-reference@P+N, lose-state:ID@P+N (DDS only; docs/loop-decisions.md); default: none")
    both.add_argument("--build-dir", default=default_build_dir(repo), metavar="DIR",
                      help="where the binaries are; default: $SCARA_BUILD_DIR, else <repo>/build")

    multi = parser.add_argument_group(MODE_MULTI)
    d = MULTIPROCESS_DEFAULTS
    multi.add_argument("--clock", choices=["lockstep", "realtime"], default=None,
                       help=f"lockstep: the plant waits for every answer (deterministic); realtime: 1 ms wall-clock "
                            f"periods; default: {d['clock']}")
    multi.add_argument("--domain", type=int, default=None, metavar="N",
                       help=f"DDS domain id, 0..232; default: domain_id of --dds-config ({topics_domain(repo)})")
    multi.add_argument("--failover-after", type=int, default=None, metavar="N",
                       help="the plant promotes a standby after N unanswered periods (= --set "
                            "loop.failover_after_periods=N); default: the scenario's loop.failover_after_periods")
    multi.add_argument("--deadline-fraction", type=float, default=None, metavar="F",
                       help="realtime: a command must arrive within F of the period, 0.05..0.99; default: "
                            "scara_plant's (0.9, components/nodes/plant/plant_node.hpp)")
    multi.add_argument("--expect-command-writers", type=int, default=None, metavar="N",
                       help="the plant waits for N command writers (tests add a rogue); default: one per controller")
    multi.add_argument("--expect-state-readers", type=int, default=None, metavar="N",
                       help="the plant waits for N state readers; default: trajgen + monitor + one per controller")
    multi.add_argument("--rt-priority", type=int, default=None, metavar="P",
                       help="SCHED_FIFO priority of the plant's loop thread; default: none (the placement's)")
    multi.add_argument("--cpu", type=int, default=None, metavar="C",
                       help="pin the plant's loop thread to CPU C; default: none (the placement's)")
    multi.add_argument("--discovery-timeout", type=positive_float, default=None, metavar="S",
                       help=f"seconds each node waits for its peers; default: {d['discovery_timeout']:g}")
    multi.add_argument("--status-interval", type=float, default=None, metavar="S",
                       help=f"seconds between status lines (0: none); default: {d['status_interval']:g}")
    multi.add_argument("--secure", action="store_true", default=None,
                       help="DDS Security (docs/security.md): each process gets its own secure profile from "
                            "--security-dir; default: off")
    multi.add_argument("--security-dir", default=None, metavar="DIR",
                       help="the output folder of deploy/security/setup; default: <build-dir>/security, made with "
                            "--protection access-only (one host), or <build-dir>/security-hosts, made with --protection "
                            "encrypt (--hosts); either is (re)made when missing, stale or of the other protection")
    multi.add_argument("--placement", default=None, metavar="FILE|none",
                       help="CPU affinity and SCHED_FIFO per process and clock (none: leave it to the OS); "
                            "default: deploy/placement.yaml")
    multi.add_argument("--dds-config", default=None, metavar="FILE",
                       help="topics, QoS profiles and domain for every node; default: deploy/dds/topics.yaml")
    multi.add_argument("--hosts", default=None, metavar="FILE",
                       help="place each role on a host of FILE (deploy/hosts/*.yaml, docs/multi-host.md): network "
                            "namespaces on this machine (made when missing, removed after) or real hosts; "
                            "default: every process on this host, loopback only")
    multi.add_argument("--dashboard", type=int, nargs="?", const=DASHBOARD_PORT, default=None, metavar="PORT",
                       help=f"serve the live view on http://127.0.0.1:PORT/ (deploy/dashboard, docs/dashboard.md; 0: "
                            f"any free port, named in <out>/dashboard.json); after the run the page stays up with the "
                            f"whole run until Ctrl-C; PORT defaults to {DASHBOARD_PORT}; default: no dashboard")
    multi.add_argument("--controller-vendor", choices=["fastdds", "cyclone"], default=None,
                       help=f"the active controller's DDS: fastdds (scara_controller) or cyclone "
                            f"(scara_cyclone_controller, docs/interop.md); standbys are Fast DDS; default: "
                            f"{d['controller_vendor']}")
    return parser


DASHBOARD_PORT = 8050


def multiprocess_only(parser):
    """The actions of the multi-process-only group."""
    group = next(g for g in parser._action_groups if g.title == MODE_MULTI)
    return list(group._group_actions)


def option_names(parser):
    """Every long option of the parser (for the help test and for callers that list them)."""
    return [name for action in parser._actions for name in action.option_strings if name.startswith("--")]


class InputError(Exception):
    """Bad command line input; the text names the option and the rule."""


def finish(parser, args, kinds):
    """Checks what argparse cannot (mode, ranges; not the swap and fault grammar) and fills in the
    multi-process defaults. Refuses through parser.error (exit 2, usage on stderr)."""
    try:
        check(parser, args, kinds)
    except InputError as error:
        parser.error(str(error))
    apply_defaults(args)
    return args


def check(parser, args, kinds):
    """Raises InputError naming the option and the rule; pure (no files, no processes)."""
    if args.inproc:
        given = [action.option_strings[0] for action in multiprocess_only(parser)
                 if getattr(args, action.dest) is not None]
        if given:
            raise InputError(f"{', '.join(given)}: multi-process only; not with --inproc")
    # --swap-at and --fault have one grammar, the C++ one: scara_inproc --check parses them (and
    # refuses a bad one naming it and the form) before anything starts, and the launcher takes the
    # parsed swaps from its answer (launch_commands.swaps_of).
    # The Cyclone controller has every registered law (the same registry), so --controller needs
    # no check of its own here.
    if args.controller_vendor == "cyclone":
        if args.secure:
            raise InputError("--controller-vendor cyclone: no --secure: Cyclone DDS 0.10.2 and Fast DDS 2.9.1 "
                             "fail the DDS Security handshake with each other (docs/interop.md \"DDS Security "
                             "across vendors\")")
    if args.settle is not None and args.settle < 1:
        raise InputError(f"--settle: must be >= 1, got {args.settle}")
    if args.domain is not None and not 0 <= args.domain <= 232:
        raise InputError(f"--domain: must be in 0..232, got {args.domain}")
    # --failover-after becomes a --set, checked with the scenario by scara_inproc --check.
    if args.deadline_fraction is not None and not 0.05 <= args.deadline_fraction <= 0.99:
        raise InputError(f"--deadline-fraction: must be in 0.05..0.99, got {args.deadline_fraction:g}")
    if args.dashboard is not None and not 0 <= args.dashboard <= 65535:
        raise InputError(f"--dashboard: the port must be in 0..65535, got {args.dashboard}")
    if args.dashboard is not None and args.hosts:
        raise InputError("--dashboard: not with --hosts (the page and its feed run on this host's loopback; "
                         "attach deploy/dashboard inside the monitor's namespace instead)")
    if args.rt_priority is not None and not 0 <= args.rt_priority <= 99:
        raise InputError(f"--rt-priority: must be in 0..99, got {args.rt_priority}")
    if args.status_interval is not None and args.status_interval < 0:
        raise InputError(f"--status-interval: must be >= 0, got {args.status_interval}")
    for name in ("expect_command_writers", "expect_state_readers"):
        value = getattr(args, name)
        if value is not None and value < 0:
            raise InputError(f"--{name.replace('_', '-')}: must be >= 0, got {value}")


def apply_defaults(args):
    for name, value in MULTIPROCESS_DEFAULTS.items():
        if getattr(args, name, None) is None:
            setattr(args, name, value)
    if args.settle is None and not args.inproc:
        args.settle = SETTLE_DEFAULT
    return args

