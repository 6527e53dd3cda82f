"""The multi-process deployment over Fast DDS (docs/dds.md, docs/deployment.md), called by
deploy/launch without --inproc, once the options are parsed (deploy/scara_deploy/launch_options.py) and
scara_inproc --check has accepted the scenario and every override.

Starts scara_monitor, scara_trajgen, one or more scara_controller processes and scara_plant, each
in its own process group with its own log file in --out, with FASTRTPS_DEFAULT_PROFILES_FILE set to
the loopback-only profiles of deploy/dds/. The nodes wait for each other (the plant starts period 0
only once every controller, trajgen and the monitor are matched), the plant runs for --duration
simulated seconds and publishes its final figures, the monitor writes report.json and trace.csv and
exits, and the controllers and trajgen are then stopped with SIGTERM by their own process group.
Nothing is ever stopped by name.

The parts, each testable without DDS (tests/launcher):
  launch_commands  the argv of every process, from the options (pure)
  supervision      starting the processes, the supervision loop, status lines
  swap_machine     hot swaps: requests and the plant's live status in, actions out (pure)
  teardown         stop order, exit codes, report.json merge, the launcher's exit status
  results          the final summary: the tracking table as --inproc prints it, DDS figures, files

Exit status (docs/exit-codes.md): 0 when every process ended well; 2 when an input is refused
before any process starts; 3 when the plant stopped the loop safely and nothing else failed; 1
otherwise (a controller that died counts, even if a standby took over; an interrupted run too).
"""
import functools
import glob
import importlib.machinery
import os
import re
import signal
import subprocess
import sys
import time
import types

from . import dds_config
from . import exit_codes
from . import hosts as hosts_file
from . import launch_commands
from . import netns
from . import placement
from . import run_summary
from . import shm_segments
from . import supervision
from . import teardown
from .json_files import read_json


def failed_before_start(message):
    print(f"deploy/launch: {message}", file=sys.stderr, flush=True)
    sys.exit(exit_codes.FAILED)


def security_material(profile):
    """The identity, CA, governance and permissions files a secure profile names."""
    with open(profile, encoding="utf-8") as handle:
        text = handle.read()
    keys = {"ca": "PKI-DH.identity_ca", "cert": "PKI-DH.identity_certificate", "key": "PKI-DH.private_key",
            "permissions_ca": "Access-Permissions.permissions_ca", "governance": "Access-Permissions.governance",
            "permissions": "Access-Permissions.permissions"}
    paths = {}
    for name, prop in keys.items():
        match = re.search(re.escape(prop) + r"</name><value>file://([^<]+)</value>", text)
        if match is None:
            exit_codes.refuse("deploy/launch", f"--secure: {profile} has no {prop} property to keep; rerun "
                                               f"deploy/security/setup --force")
        paths[name] = match.group(1)
    return paths


@functools.lru_cache(maxsize=None)
def security_setup(repo):
    """deploy/security/setup as a module (its secure_profile writes a secure profiles file)."""
    loader = importlib.machinery.SourceFileLoader("scara_security_setup", os.path.join(repo, "deploy", "security", "setup"))
    setup = types.ModuleType(loader.name)
    setup.__file__ = loader.path
    loader.exec_module(setup)
    return setup


def secure_copy(profile, base, out_path, repo):
    """`profile`'s security properties (identity, CA, governance, permissions) on the QoS of `base`,
    written to `out_path`."""
    paths = security_material(profile)
    security_setup(repo).secure_profile(out_path, paths["ca"], paths["cert"], paths["key"], paths["governance"],
                                        paths["permissions"], paths["permissions_ca"], base=base)


def refresh_secure_profile(profile, base, repo):
    """A secure profile is a copy of fastdds_profiles.xml plus the security properties, made by
    deploy/security/setup: after a QoS change in the base it would silently keep the old QoS.
    Rewrites it from the current base with the same identity, CA, governance and permissions."""
    secure_copy(profile, base, profile, repo)
    print(f"deploy/launch: --secure: {profile} was older than {base}; rewritten from it (same identity)",
          file=sys.stderr, flush=True)


# The protection of the launcher's own security material (docs/security.md, "Which protection"):
# on one host the wire is the loopback interface and the material is access-only (authentication,
# access control, protected discovery: data sharing keeps the loop in shared memory); across hosts
# (--hosts) the wire is a network and every payload is encrypted and authenticated.
OWNED_PROTECTION = {False: "access-only", True: "encrypt"}


def owned_security_dir(build_dir, across_hosts):
    return os.path.join(build_dir, "security-hosts" if across_hosts else "security")


def protection_of(security_dir):
    """The protection deploy/security/setup wrote into `security_dir`'s governance (its variant
    comment; none is encrypt), or None when there is no governance."""
    try:
        with open(os.path.join(security_dir, "governance.xml"), encoding="utf-8") as handle:
            text = handle.read()
    except OSError:
        return None
    match = re.search(r"<!-- ([a-z-]+) variant \(deploy/security/setup", text)
    return match.group(1) if match else "encrypt"


def secure_environments(env, security_dir, repo, owned, protection=None):
    """--secure: each node's environment names its own secure profiles file (deploy/security/setup).
    `owned`: the launcher's default folder (<build>/security, or <build>/security-hosts with
    --hosts), which it may make anew, with `protection`; a folder the user named (--security-dir)
    is never replaced: it may hold choices (--protection, --domains, --days) a plain
    `setup --force` would drop."""
    security_dir = os.path.abspath(security_dir)
    setup = os.path.join(repo, "deploy", "security", "setup")
    ca = os.path.join(security_dir, "ca", "ca.pem")
    topics = os.path.join(repo, "deploy", "dds", "topics.yaml")
    template = os.path.join(repo, "deploy", "security", "governance.xml")
    chosen = ["--protection", protection] if owned and protection else []
    if not os.path.isfile(ca):
        print(f"deploy/launch: --secure: no security material in {security_dir}; creating it with {setup}"
              + (f" --protection {protection}" if chosen else ""), file=sys.stderr)
        if subprocess.run([sys.executable, setup, *chosen, security_dir]).returncode != 0:
            failed_before_start(f"--secure: {setup} {security_dir} failed")
    elif owned and protection and (current := protection_of(security_dir)) != protection:
        print(f"deploy/launch: --secure: {security_dir} has {current} protection, this run's material is "
              f"{protection}; creating it anew", file=sys.stderr)
        if subprocess.run([sys.executable, setup, "--force", *chosen, security_dir]).returncode != 0:
            failed_before_start(f"--secure: {setup} --force {security_dir} failed")
    elif os.path.getmtime(ca) < max(os.path.getmtime(p) for p in (setup, topics, template)):
        # The signed permissions name the topics and the signed governance comes from the template:
        # material older than the grants, the topic list or the governance would refuse a topic
        # added since (e.g. scara/loop_decision) or keep old rules. Made anew, never patched.
        if not owned:
            exit_codes.refuse("deploy/launch", f"--security-dir {security_dir}: its material is older than {setup}, "
                                               f"{topics} or {template} (the signed grants and governance would not "
                                               f"match them); rerun deploy/security/setup --force [your options] "
                                               f"{security_dir}")
        print(f"deploy/launch: --secure: {security_dir} predates {setup}, {topics} or {template}; creating it anew",
              file=sys.stderr)
        if subprocess.run([sys.executable, setup, "--force", *chosen, security_dir]).returncode != 0:
            failed_before_start(f"--secure: {setup} --force {security_dir} failed")
    result = {}
    base = os.path.join(repo, "deploy", "dds", "fastdds_profiles.xml")
    for node in launch_commands.NODES + ("dashboard",):  # the dashboard's feed has an identity of its own
        profile = os.path.join(security_dir, "profiles", node + ".xml")
        if not os.path.isfile(profile):
            exit_codes.refuse("deploy/launch", f"--secure: {profile} missing (rerun deploy/security/setup --force "
                                               f"{security_dir})")
        if os.path.getmtime(profile) < os.path.getmtime(base):
            refresh_secure_profile(profile, base, repo)
        result[node] = dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=profile)
    return result


def load_hosts(path):
    """--hosts FILE, checked before anything starts. Refuses (exit 2) a bad file, a namespaces file
    without root, and half of a file's namespaces present (someone else's run, or the remains of
    one: deploy/netns down FILE)."""
    refuse = lambda message: exit_codes.refuse("deploy/launch", message)  # noqa: E731
    try:
        hosts = hosts_file.load(os.path.abspath(path))
    except hosts_file.HostsError as error:
        refuse(f"--hosts: {error}")
    if hosts.namespaces:
        if os.geteuid() != 0:
            refuse(f"--hosts {path}: its hosts are network namespaces, which need root; run as root")
        wanted = set(hosts.namespace_names())
        present = wanted & netns.existing()
        if present and present != wanted:
            refuse(f"--hosts {path}: namespace(s) {', '.join(sorted(present))} exist but "
                   f"{', '.join(sorted(wanted - present))} do not; remove them first: deploy/netns down {path}")
    return hosts


def make_namespaces(hosts):
    """The namespaces of a namespaces file, made when none of them exists; returns those made (the
    launcher removes them at the end), none when they were there already or the hosts are real."""
    if hosts is None or not hosts.namespaces or set(hosts.namespace_names()) & netns.existing():
        return []
    try:
        made = netns.up(hosts)
    except netns.NetnsError as error:
        failed_before_start(f"--hosts: {error}")
    print(f"deploy/launch: --hosts: made namespaces {', '.join(made)} (removed at the end)", flush=True)
    return made


def host_environments(env, hosts, out, repo, secure_profiles=None):
    """--hosts: the environment of each role: its host's Fast DDS profiles and Cyclone
    configuration (deploy/scara_deploy/hosts.py), written to <out>/hosts/; with --secure, the role's node's
    secure profile rebased on its host's profiles. `secure_profiles`: node -> its secure profiles file."""
    folder = os.path.join(out, "hosts")
    os.makedirs(folder, exist_ok=True)
    dds = os.path.join(repo, "deploy", "dds")
    with open(os.path.join(dds, "fastdds_profiles.xml"), encoding="utf-8") as handle:
        fastdds_base = handle.read()
    with open(os.path.join(dds, "cyclonedds.xml"), encoding="utf-8") as handle:
        cyclone_base = handle.read()
    written, result = {}, {}
    for role in hosts_file.ROLES:
        host = hosts.host_of(role)
        if host.name not in written:
            profile = os.path.join(folder, f"{host.name}-fastdds.xml")
            cyclone = os.path.join(folder, f"{host.name}-cyclonedds.xml")
            try:
                fastdds_text = hosts_file.fastdds_profile(fastdds_base, hosts, host.name)
                cyclone_text = hosts_file.cyclone_config(cyclone_base, hosts, host.name)
            except hosts_file.HostsError as error:
                failed_before_start(f"--hosts: {error}")
            for path, text in ((profile, fastdds_text), (cyclone, cyclone_text)):
                with open(path, "w", encoding="utf-8") as handle:
                    handle.write(text)
            written[host.name] = (profile, cyclone)
        profile, cyclone = written[host.name]
        node = launch_commands.ROLE_NODE[role]
        if secure_profiles is not None:
            secure = os.path.join(folder, f"{node}@{host.name}-secure.xml")
            secure_copy(secure_profiles[node], profile, secure, repo)
            profile = secure
        result[role] = dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=profile, CYCLONEDDS_URI="file://" + cyclone)
    return result


def prepare_out(out):
    """The output folder must take files before any process starts (read-only, full, not a folder):
    refuse with the folder and the errno text rather than a traceback or a run without outputs.
    Removes the stale swap requests and live status files of an earlier run. Returns None or the
    refusal's text."""
    requests_dir = os.path.join(out, "swap-requests")
    probe = os.path.join(out, f".write-probe-{os.getpid()}")
    try:
        os.makedirs(requests_dir, exist_ok=True)
        with open(probe, "w", encoding="utf-8") as handle:
            handle.write("probe\n" * 512)
            handle.flush()
            os.fsync(handle.fileno())
        os.remove(probe)
        for stale in glob.glob(os.path.join(requests_dir, "*")) + glob.glob(os.path.join(out, "live_*.json")):
            os.remove(stale)
    except OSError as error:
        try:
            os.remove(probe)
        except OSError:
            pass
        return f"--out {out}: cannot write there ({error.strerror}: {error.filename or out}); no process started"
    return None


def resolve_deployment(args, repo, scenario_path, hosts=None):
    """Everything the run needs besides the options, each input checked: --dds-config, the domain,
    the ids for the controllers, the node binaries, --out. Refuses (exit 2) naming the input.
    `hosts`: the checked --hosts file (load_hosts), or None."""
    refuse = lambda message: exit_codes.refuse("deploy/launch", message)  # noqa: E731
    build_dir = os.path.abspath(args.build_dir)
    out = os.path.abspath(args.out or launch_commands.default_out(args, repo))
    topics = (os.path.abspath(args.dds_config) if args.dds_config
              else os.path.join(repo, "deploy", "dds", "topics.yaml"))
    if not os.path.isfile(topics):
        refuse(f"--dds-config: no such file {topics}")
    try:
        config = dds_config.load(topics)
    except dds_config.DdsConfigError as error:
        refuse(f"--dds-config: {error}")
    ids = config["accepted_controller_ids"]
    try:
        scripted = launch_commands.scripted_swaps(args, ids)
    except launch_commands.PlanError as error:
        refuse(f"{error} in {topics}")
    for node in launch_commands.NODES:
        path = launch_commands.node_binary(build_dir, node)
        if not os.access(path, os.X_OK):
            refuse(f"{path} not found or not executable; build first: cmake -S . -B build && cmake --build build -j2")
    if args.controller_vendor == "cyclone":
        path = launch_commands.cyclone_controller_binary(build_dir)
        if not os.access(path, os.X_OK):
            refuse(f"--controller-vendor cyclone: {path} not found or not executable (built with Cyclone DDS, "
                   f"docs/interop.md)")
    placement_file = (None if args.placement == "none"
                      else os.path.abspath(args.placement or os.path.join(repo, "deploy", "placement.yaml")))
    roles = placement.resolve(placement_file, args.clock)
    why = prepare_out(out)
    if why is not None:
        refuse(why)
    if roles is not None:
        print(f"deploy/launch: placement ({os.path.relpath(placement_file, repo)}, {args.clock}): "
              f"{placement.describe(roles)}", flush=True)
    return launch_commands.Deployment(
        build_dir=build_dir, scenario=scenario_path, topics=topics,
        domain=args.domain if args.domain is not None else config["domain_id"], ids=ids, out=out,
        plant_status=os.path.join(out, "live_plant.json"), roles=roles, scripted=scripted, hosts=hosts)


def main(args, repo, kinds, checked, scenario_path):
    """One multi-process run. `checked`: what scara_inproc --check resolved (duration_s, ...);
    `scenario_path`: the scenario file it checked, which every node loads."""
    hosts = load_hosts(args.hosts) if args.hosts else None
    deployment = resolve_deployment(args, repo, scenario_path, hosts)
    # This launcher writes launch.json at its teardown; the monitor waits for it (deploy/node has none).
    deployment.launch_record = os.path.join(deployment.out, teardown.LAUNCH_RECORD)
    made = make_namespaces(hosts)
    try:
        return run(args, repo, checked, deployment, kinds)
    finally:
        if made:
            try:
                netns.down(deployment.hosts)
                print(f"deploy/launch: --hosts: removed namespaces {', '.join(made)}", flush=True)
            except netns.NetnsError as error:
                print(f"deploy/launch: --hosts: {error}", file=sys.stderr, flush=True)


def remove_left_segments(before, prog="deploy/launch"):
    """The data-sharing segments created during the run that no live process maps any more: the
    run's processes that died left them (a clean exit removes its own)."""
    left = [name for name in shm_segments.present() if name not in before]
    removed, _, _ = shm_segments.clean(candidates=left)
    if removed:
        print(f"{prog}: removed {len(removed)} data-sharing segment(s) its processes left in "
              f"{shm_segments.SHM}", flush=True)


def start_dashboard(args, repo, deployment, sup, env):
    """--dashboard: deploy/dashboard on the run folder, started before the nodes so that its feed is
    matched when period 0 runs. Placed on the monitor's CPUs at SCHED_OTHER (below every FIFO role of
    the loop: it can never take a CPU from the loop or the monitor), in its own process group, and
    tied to this launcher's life. Refuses (exit 2) when it cannot listen on the port."""
    sup.write_pids()  # the scenario, topics and domain it attaches with
    cpus = deployment.roles["monitor"][0] if deployment.roles is not None else None

    def place():
        placement.die_with_parent()
        if cpus is not None:
            os.sched_setaffinity(0, cpus)

    log_path = os.path.join(deployment.out, "dashboard.log")
    info_path = os.path.join(deployment.out, "dashboard.json")
    # A child of the run like the nodes (its own process group, stopped by it), not one of its nodes.
    proc = supervision.Proc("dashboard", [sys.executable, os.path.join(repo, "deploy", "dashboard"), "--run",
                                          deployment.out, "--port", str(args.dashboard)],
                            log_path, repo, dict(env, SCARA_BUILD_DIR=deployment.build_dir), preexec=place)
    deadline = time.monotonic() + 30.0
    try:
        while time.monotonic() < deadline:
            info = read_json(info_path)
            if info is not None and info.get("pid") == proc.pid:
                print(f"deploy/launch: dashboard at {info['url']} (pid {proc.pid}, log {log_path})", flush=True)
                return proc, dict(info, log=log_path)
            if proc.poll() is not None:
                break
            time.sleep(0.05)
    except KeyboardInterrupt:  # SIGINT/SIGTERM before any node started: stop it, start nothing
        proc.stop()
        print("deploy/launch: interrupted while the dashboard started; nothing else was started", file=sys.stderr,
              flush=True)
        sys.exit(exit_codes.FAILED)
    proc.stop()
    why = run_summary.last_error_line(log_path) or f"no {info_path} within 30 s"
    exit_codes.refuse("deploy/launch", f"--dashboard {args.dashboard}: the dashboard did not start: {why}")


def dashboard_environment(env, node_env, sup):
    """--secure --dashboard: the feed's participant has its own identity and read-only grant
    (deploy/security/setup "dashboard"); pids.json names its profile for deploy/dashboard."""
    profile = node_env["dashboard"]["FASTRTPS_DEFAULT_PROFILES_FILE"]
    sup.dashboard_profiles = profile
    return dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=profile)


def keep_dashboard_up(proc, info, stop):
    """After the run: the page shows the whole run until SIGINT/SIGTERM (or the dashboard ends).
    `stop`: the signals recorded since the teardown began (the recorder appends to it); one that
    came during the teardown ends the linger at once."""
    if proc.poll() is not None:
        # Not a process of the loop: its end never changes the run's status, but it is said.
        print(f"deploy/launch: the dashboard (pid {proc.pid}) ended during the run: "
              f"{supervision.describe_exit(proc.code)}; see {info['log']}", file=sys.stderr, flush=True)
        proc.stop()  # closes its log
        return
    if not stop:
        print(f"deploy/launch: the dashboard stays up at {info['url']} with the whole run; Ctrl-C stops it",
              flush=True)
    try:
        while not stop and proc.poll() is None:
            time.sleep(0.1)
    finally:
        proc.stop()  # SIGTERM to its process group (the server and its feed), SIGKILL after 5 s
    print(f"deploy/launch: dashboard stopped ({'signal ' + str(stop[-1]) if stop else 'it ended'})", flush=True)


def run(args, repo, checked, deployment, kinds):
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = os.path.join(repo, "deploy", "dds", "fastdds_profiles.xml")
    env["CYCLONEDDS_URI"] = "file://" + os.path.join(repo, "deploy", "dds", "cyclonedds.xml")
    node_env = {node: env for node in launch_commands.NODES}
    if args.secure:
        across = deployment.hosts is not None
        node_env = secure_environments(env, args.security_dir or owned_security_dir(deployment.build_dir, across),
                                       repo, owned=args.security_dir is None, protection=OWNED_PROTECTION[across])
    role_env = launch_commands.per_role(node_env)
    if deployment.hosts is not None:
        role_env = host_environments(env, deployment.hosts, deployment.out, repo,
                                     {n: e["FASTRTPS_DEFAULT_PROFILES_FILE"] for n, e in node_env.items()}
                                     if args.secure else None)
        print(f"deploy/launch: --hosts {deployment.hosts.path}: " + ", ".join(
            f"{role} on {deployment.hosts.host_of(role).name} ({deployment.hosts.host_of(role).address})"
            for role in hosts_file.ROLES), flush=True)
    commands = launch_commands.NodeCommands(args, deployment)
    plan = launch_commands.start_plan(args, deployment)
    sup = supervision.Supervisor(args, deployment, commands, role_env, repo, kinds)
    duration = checked["duration_s"]
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    late_signals = []
    segments_before = set(shm_segments.present())  # what the run's processes create is new
    dashboard = None
    if args.dashboard is not None:
        # Its own environment: the secure profile of its own identity under --secure (read-only).
        dash_env = env if not args.secure else dashboard_environment(env, node_env, sup)
        dashboard = start_dashboard(args, repo, deployment, sup, dash_env)
    try:
        for spec in plan:
            sup.start(spec)
        standbys = launch_commands.initial_controllers(args)[1:]
        print(f"deploy/launch: domain {deployment.domain}, clock {args.clock}, {duration} s; "
              f"active controller id {deployment.ids[0]} ({args.controller})"
              + (f", standby {', '.join(f'id {deployment.ids[i + 1]} ({k})' for i, k in enumerate(standbys))}"
                 if standbys else "")
              + f"; pids in {deployment.out}/pids.json", flush=True)
        sup.supervise(time.monotonic() + launch_commands.wall_budget_s(duration, args.discovery_timeout))
    except KeyboardInterrupt:
        print(f"deploy/launch: interrupted (signal {interrupted[-1] if interrupted else 'SIGINT'}), stopping "
              f"every process", file=sys.stderr, flush=True)
    finally:
        # No second signal may cut the clean-up short; one that comes meanwhile is kept for the
        # dashboard's linger (a Ctrl-C during the teardown means: do not keep the page up).
        for s in previous:
            signal.signal(s, lambda signum, _frame: late_signals.append(signum))
        teardown.stop_all_but_monitor(sup.procs, sup.codes)
        sup.execute(sup.swaps.finish())
        sup.write_pids()
        live = read_json(deployment.plant_status) or {}
        swaps_done = teardown.scripted_outcomes(deployment.scripted, live) + sup.swaps.done
        teardown.write_launch_record(deployment.out, teardown.launch_record(
            live, sup.controller_records(), swaps_done, sup.failures, interrupted))
        teardown.stop_monitor(sup.procs, sup.codes, sup.plant_lost)
        report = teardown.report_or_stand_in(deployment.out, commands.monitor_stand_in(), role_env.get("monitor"), repo)
        remove_left_segments(segments_before)
        if dashboard is None:  # with one, the recorder stays until its linger has ended
            for s, handler in previous.items():
                signal.signal(s, handler)

    for line in run_summary.multiprocess_summary(report, deployment.out, deployment.domain):
        print(line, flush=True)
    for name, code in sup.codes.items():
        if code == 0:
            continue
        proc = sup.procs[name]
        why = run_summary.last_error_line(proc.log_path)
        # A plant or monitor still running when the run ended counts as failed even if it then
        # exited 0 on our SIGTERM (teardown.code_after_stop): say that, not a made-up signal.
        fate = (supervision.describe_exit(code) if code == proc.code
                else f"still running when the run ended; stopped by the launcher ({supervision.describe_exit(proc.code)})")
        print(f"deploy/launch: {proc.label()} failed ({fate})"
              + (f": {why}" if why else "") + f"; see {proc.log_path}", file=sys.stderr, flush=True)
    status = teardown.exit_status(sup.codes, sup.failures, interrupted)
    if dashboard is not None:
        if interrupted:
            dashboard[0].stop()
            print(f"deploy/launch: dashboard stopped (signal {interrupted[-1]})", flush=True)
        else:
            keep_dashboard_up(*dashboard, late_signals)
        remove_left_segments(segments_before)
        for s, handler in previous.items():
            signal.signal(s, handler)
    return status
