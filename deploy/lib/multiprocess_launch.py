"""The multi-process deployment over Fast DDS (docs/dds.md), called by deploy/launch without --inproc.

Starts scara_monitor, scara_trajgen, scara_controller and scara_plant, each in its own process
group with its own log file in --out, with FASTRTPS_DEFAULT_PROFILES_FILE set to the loopback-only
profiles of deploy/dds/. The nodes wait for each other (the plant starts period 0 only once the
controller, trajgen and monitor are matched), the plant runs for --duration simulated seconds and
publishes its final figures, the monitor writes report.json and trace.csv and exits, and the
controller and trajgen are then stopped with SIGTERM by their own process group. Nothing is ever
stopped by name. Exit status: 0 when every process ended well, 1 otherwise.

Options beyond deploy/launch's common ones (given after them, they arrive here in `rest`):
  --clock lockstep|realtime     (default lockstep)
  --domain N                    DDS domain id (default: domain_id of deploy/dds/topics.yaml)
  --deadline-fraction F         realtime: a command must arrive within F of the period (plant)
  --expect-command-writers N    the plant waits for N command writers (tests add a rogue)
  --rt-priority P, --cpu C      optional SCHED_FIFO priority / CPU of the plant's loop
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time

NODES = ["monitor", "trajgen", "controller", "plant"]  # start order; the plant (the clock) last


def parse_rest(rest):
    parser = argparse.ArgumentParser(prog="deploy/launch (multi-process)")
    parser.add_argument("--clock", default="lockstep", choices=["lockstep", "realtime"])
    parser.add_argument("--domain", type=int, default=None)
    parser.add_argument("--deadline-fraction", type=float, default=None)
    parser.add_argument("--expect-command-writers", type=int, default=None)
    parser.add_argument("--rt-priority", type=int, default=None)
    parser.add_argument("--cpu", type=int, default=None)
    parser.add_argument("--discovery-timeout", type=float, default=20.0)
    options = parser.parse_args(rest)
    if options.domain is not None and not 0 <= options.domain <= 232:
        parser.error(f"--domain: must be in 0..232, got {options.domain}")
    return options


def default_domain(topics_yaml):
    with open(topics_yaml, encoding="utf-8") as handle:
        for line in handle:
            match = re.match(r"^domain_id:\s*(\d+)", line)
            if match:
                return int(match.group(1))
    sys.exit(f"deploy/launch: {topics_yaml}: no domain_id")


def resolve_scenario(name, repo):
    if "/" in name or name.endswith(".yaml"):
        path = os.path.abspath(name)
    else:
        path = os.path.join(repo, "deploy", "scenarios", name + ".yaml")
    if not os.path.isfile(path):
        sys.exit(f"deploy/launch: --scenario: no scenario file {path}")
    return path


def binary(build_dir, node):
    path = os.path.join(build_dir, "components", node, "node", "scara_" + node)
    if not os.access(path, os.X_OK):
        sys.exit(f"deploy/launch: {path} not found or not executable; build first: "
                 f"cmake -S . -B build && cmake --build build -j2")
    return path


def stop_group(process, sig):
    try:
        os.killpg(process.pid, sig)  # its own group: start_new_session=True made pgid == pid
    except ProcessLookupError:
        pass


def wait(process, timeout):
    try:
        return process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        return None


def main(args, rest, repo):
    options = parse_rest(rest)
    build_dir = os.path.abspath(args.build_dir)
    out = os.path.abspath(args.out or os.path.join(repo, "runs", f"dds-{options.clock}-{args.controller}-{args.trajectory}"))
    os.makedirs(out, exist_ok=True)
    topics = os.path.join(repo, "deploy", "dds", "topics.yaml")
    profiles = os.path.join(repo, "deploy", "dds", "fastdds_profiles.xml")
    domain = options.domain if options.domain is not None else default_domain(topics)
    scenario = resolve_scenario(args.scenario, repo)

    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
    common = ["--scenario", scenario, "--dds-config", topics, "--domain", str(domain)]
    discovery = ["--discovery-timeout", repr(options.discovery_timeout)]
    commands = {
        "monitor": [binary(build_dir, "monitor"), *common, "--out", out, "--controller", args.controller,
                    "--trajectory", str(args.trajectory), "--clock", options.clock,
                    "--disturbance", args.disturbance],
        "trajgen": [binary(build_dir, "trajgen"), *common, *discovery, "--trajectory", str(args.trajectory)],
        "controller": [binary(build_dir, "controller"), *common, *discovery, "--kind", args.controller,
                       "--disturbance", args.disturbance],
        "plant": [binary(build_dir, "plant"), *common, *discovery, "--clock", options.clock,
                  "--disturbance", args.disturbance],
    }
    for node in NODES:
        for override in getattr(args, "set", None) or []:
            commands[node] += ["--set", override]  # every node loads the same scenario
    if args.duration is not None:
        commands["plant"] += ["--duration", repr(args.duration)]
    if options.deadline_fraction is not None:
        commands["plant"] += ["--deadline-fraction", repr(options.deadline_fraction)]
    if options.expect_command_writers is not None:
        commands["plant"] += ["--expect-command-writers", str(options.expect_command_writers)]
    if options.rt_priority is not None:
        commands["plant"] += ["--rt-priority", str(options.rt_priority)]
    if options.cpu is not None:
        commands["plant"] += ["--cpu", str(options.cpu)]

    processes = {}
    logs = {}
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    codes = {}
    try:
        for node in NODES:
            logs[node] = open(os.path.join(out, node + ".log"), "w", encoding="utf-8")
            processes[node] = subprocess.Popen(commands[node], cwd=repo, env=env, stdout=logs[node],
                                               stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                               start_new_session=True)
        with open(os.path.join(out, "pids.json"), "w", encoding="utf-8") as handle:
            json.dump({node: p.pid for node, p in processes.items()}, handle)

        duration = args.duration if args.duration is not None else 10.0
        codes["plant"] = wait(processes["plant"], options.discovery_timeout + 3.0 * duration + 30.0)
        if codes["plant"] is None:
            print("deploy/launch: scara_plant did not finish in time; stopping it", file=sys.stderr)
        # The monitor ends by itself after the plant's final figures (or its own straggler timeout).
        codes["monitor"] = wait(processes["monitor"], 15.0 if codes["plant"] is not None else 0.1)
    except KeyboardInterrupt:
        print(f"deploy/launch: interrupted (signal {interrupted[-1] if interrupted else 'SIGINT'}), stopping",
              file=sys.stderr)
    finally:
        # Stop whatever still runs, each by its own process group: SIGTERM, then SIGKILL.
        for node in reversed(NODES):
            process = processes.get(node)
            if process is not None and process.poll() is None:
                stop_group(process, signal.SIGTERM)
        for node in reversed(NODES):
            process = processes.get(node)
            if process is None:
                continue
            code = wait(process, 5.0)
            if code is None:
                stop_group(process, signal.SIGKILL)
                code = process.wait()
                print(f"deploy/launch: scara_{node} ignored SIGTERM; killed", file=sys.stderr)
            if codes.get(node) is None:
                # A node stopped by us: exiting 0 on SIGTERM is its clean shutdown, and only
                # controller/trajgen are expected to need it.
                codes[node] = code if node in ("controller", "trajgen") else (code if code != 0 else -1)
        for handle in logs.values():
            handle.close()
        for s, handler in previous.items():
            signal.signal(s, handler)

    failed = {node: code for node, code in codes.items() if code != 0}
    report_path = os.path.join(out, "report.json")
    if os.path.isfile(report_path):
        with open(report_path, encoding="utf-8") as handle:
            report = json.load(handle)
        latency = report.get("loop_latency_us", {})
        print(f"dds {options.clock} domain {domain}: {report.get('periods')} periods, "
              f"{report.get('deadline_misses')} deadline misses, {report.get('lost_samples')} lost samples, "
              f"latency p50 {latency.get('p50')} us p99 {latency.get('p99')} us max {latency.get('max')} us")
        print(f"  wrote {out}/report.json, {out}/trace.csv and one log per process")
    if failed or interrupted:
        for node, code in failed.items():
            print(f"deploy/launch: scara_{node} failed (exit {code}); see {out}/{node}.log", file=sys.stderr)
        return 1
    return 0
