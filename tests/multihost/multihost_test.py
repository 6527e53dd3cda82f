"""The deployment across hosts (docs/multi-host.md), label multihost: every host is a network
namespace made from a hosts file, linked to a bridge in a namespace of its own, with an address
from 198.18.0.0/15 that exists only inside them. Root only (CI runs as root).

Each test has its own DDS domain (100..107) and its own namespaces and subnet: a copy of a shipped
hosts file with the namespace names prefixed mh<domain>- and the addresses moved to 198.18.<domain>.x
(the first test runs the shipped deploy/hosts/netns-3.yaml itself). Whatever the outcome, each
test removes its namespaces (a cleanup registered before they are made, and the launcher's own
finally); the ctest fixture MultiHost.Cleanup removes them after a test that was killed.
Processes are stopped by their process group only.

Run one: python3 tests/multihost/multihost_test.py MultiHost.test_...   (SCARA_BUILD_DIR=<build>)
"""
import ipaddress
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "deploy"))

from scara_deploy import hosts as hosts_file  # noqa: E402
from scara_deploy import netns  # noqa: E402

BUILD = os.path.abspath(os.environ.get("SCARA_BUILD_DIR", os.path.join(REPO, "build")))
LAUNCH = os.path.join(REPO, "deploy", "launch")
NODE = os.path.join(REPO, "deploy", "node")
SHIPPED = os.path.join(REPO, "deploy", "hosts")
DOMAINS = range(100, 108)
INET = re.compile(r'sa_family=AF_INET, sin_port=htons\((\d+)\), sin_addr=inet_addr\("([0-9.]+)"\)')


def derived_hosts(source, domain, folder, roles=None):
    """A copy of the shipped hosts file `source` for one test: namespaces mh<domain>-*, subnet
    198.18.<domain>.0/24, optionally other roles. Returns its path."""
    return hosts_file.relocated_copy(os.path.join(SHIPPED, source), os.path.join(folder, f"hosts-{domain}.yaml"),
                                     f"mh{domain}-", domain, roles=roles)


def remove_namespaces(path):
    """deploy/netns down, as the clean-up of a test: never raises (the test's own failure, if any,
    is what it reports); what could not be removed is printed."""
    try:
        netns.down(hosts_file.load(path))
    except (netns.NetnsError, hosts_file.HostsError) as error:
        print(f"multihost cleanup: {error}", file=sys.stderr)


def read_json(path):
    with open(path, encoding="utf-8") as handle:
        return json.load(handle)


def read(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            return handle.read()
    except OSError:
        return ""


class Group:
    """A child in its own process group, stopped by that group only."""

    def __init__(self, command, log, env=None):
        self.log_path = log
        self.log = open(log, "w", encoding="utf-8")
        self.popen = subprocess.Popen(command, cwd=REPO, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, start_new_session=True)

    def wait(self, timeout):
        try:
            return self.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self):
        if self.popen.poll() is None:
            for sig, grace in ((signal.SIGTERM, 10), (signal.SIGKILL, 10)):
                try:
                    os.killpg(self.popen.pid, sig)
                except ProcessLookupError:
                    break
                if self.wait(grace) is not None:
                    break
        self.log.close()
        return self.popen.returncode


class MultiHost(unittest.TestCase):
    def setUp(self):
        self.assertEqual(os.geteuid(), 0, "the multihost tests make network namespaces: run them as root (CI does)")
        for node in ("plant", "controller", "trajgen", "monitor"):
            path = os.path.join(BUILD, "components", "nodes", node, "scara_" + node)
            self.assertTrue(os.access(path, os.X_OK), f"{path} not built (SCARA_BUILD_DIR)")
        folder = tempfile.TemporaryDirectory(prefix="scara-multihost-")
        self.addCleanup(folder.cleanup)
        self.dir = folder.name
        self.env = dict(os.environ, SCARA_BUILD_DIR=BUILD)

    def hosts(self, source, domain, roles=None):
        """The test's hosts file; its namespaces are removed after the test whatever happens (and any
        left by an earlier, killed run of it first)."""
        path = (os.path.join(SHIPPED, source) if source == "netns-3.yaml" and domain == 100
                else derived_hosts(source, domain, self.dir, roles))
        remove_namespaces(path)
        self.addCleanup(remove_namespaces, path)
        return path

    def launch(self, name, domain, hosts, *options, clock="lockstep", duration="2"):
        out = os.path.join(self.dir, name)
        command = [sys.executable, LAUNCH, "--clock", clock, "--duration", duration, "--domain", str(domain),
                   "--hosts", hosts, "--out", out, "--status-interval", "0", *options]
        group = Group(command, os.path.join(self.dir, name + ".log"), self.env)
        self.addCleanup(group.stop)
        return group, out

    def inproc_trace(self, duration="2", *options):
        out = os.path.join(self.dir, f"inproc-{duration}")
        if not os.path.isfile(os.path.join(out, "trace.csv")):
            result = subprocess.run([sys.executable, LAUNCH, "--inproc", "--duration", duration, "--out", out,
                                     *options], capture_output=True, text=True, timeout=120, env=self.env)
            self.assertEqual(result.returncode, 0, result.stderr)
        return read(os.path.join(out, "trace.csv"))

    def finished(self, group, out, expect=0, timeout=240):
        code = group.wait(timeout)
        log = read(group.log_path)
        self.assertIsNotNone(code, f"the launcher did not end within {timeout} s\n{log}")
        self.assertEqual(code, expect, log)
        return read_json(os.path.join(out, "report.json")), log

    def wait_for_periods(self, out, periods, group, timeout=60):
        """The plant's live period count once it is at least `periods` (its status file)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                live = read_json(os.path.join(out, "live_plant.json"))
                if live.get("periods", 0) >= periods:
                    return live["periods"]
            except (OSError, ValueError):
                pass
            self.assertIsNone(group.popen.poll(), f"the run ended before period {periods}\n{read(group.log_path)}")
            time.sleep(0.02)
        self.fail(f"the plant did not reach period {periods} within {timeout} s\n{read(group.log_path)}")

    def assert_namespaces_gone(self, path):
        left = set(hosts_file.load(path).namespace_names()) & netns.existing()
        self.assertFalse(left, f"namespaces left after the run: {left}")

    # --- acceptance ----------------------------------------------------------------------------------
    def test_lockstep_across_three_namespaces_equals_inproc(self):
        """deploy/launch --clock lockstep --hosts deploy/hosts/netns-3.yaml: plant, controller, and
        trajgen with the monitor in three namespaces; the launcher makes them, and removes them."""
        path = self.hosts("netns-3.yaml", 100)
        group, out = self.launch("lockstep", 100, path)
        report, log = self.finished(group, out)
        self.assertIn("--hosts: made namespaces", log)
        self.assertIn("plant on plant-host (198.18.0.1), controller on control-host (198.18.0.2)", log)
        self.assertTrue(report["complete"], log)
        self.assertEqual(report["periods"], 2000)
        self.assertEqual(read(os.path.join(out, "trace.csv")), self.inproc_trace(),
                         "lockstep across namespaces is not the in-process run to the last bit")
        self.assert_namespaces_gone(path)

    def test_realtime_ten_seconds_across_namespaces_reports_misses_and_latency(self):
        path = self.hosts("netns-3.yaml", 101)
        group, out = self.launch("realtime", 101, path, clock="realtime", duration="10")
        report, log = self.finished(group, out)
        self.assertTrue(report["complete"], log)
        self.assertEqual(report["periods"], 10000)
        latency = report["loop_latency_us"]
        for key in ("p50", "p99", "max"):
            self.assertTrue(math.isfinite(latency[key]) and latency[key] > 0, latency)
        causes = report["deadline_miss_causes"]
        self.assertEqual(causes["host"] + causes["loop"], report["deadline_misses"], report["deadline_miss_causes"])
        self.assertRegex(log, r"deadline misses \d+.*loop latency p50 [0-9.]+ us, p99 [0-9.]+ us")
        print(f"[ realtime across namespaces ] misses {report['deadline_misses']} {causes}, latency {latency}")

    def test_active_controllers_link_down_fails_over_to_the_standby_on_another_host(self):
        path = self.hosts("netns-4.yaml", 102)
        group, out = self.launch("failover", 102, path, "--standby", "fadsc", clock="realtime", duration="6")
        at = self.wait_for_periods(out, 1000, group)  # past standby_eligible_after (200)
        netns.link(hosts_file.load(path), "control-host", "down")
        report, log = self.finished(group, out)
        self.assertTrue(report["complete"], log)
        self.assertFalse(report["command_loss"]["safe_stop"], report["command_loss"])
        arbitration = report["arbitration"]
        takeovers = [e for e in arbitration["failovers"] if e["from"] == 1 and e["to"] == 2
                     and e["last_from_period"] >= at - 1000]
        self.assertEqual(len(takeovers), 1, json.dumps(arbitration, indent=1))
        takeover = takeovers[0]
        # loop.failover_after_periods (5) unanswered periods run, then the promotion. Periods a host
        # stall made the release schedule skip are not run (nor counted), so they may lie between.
        skipped = report["release_slips"]["slipped_periods"]
        self.assertLessEqual(takeover["period"] - takeover["last_from_period"], 5 + 1 + skipped, (takeover, skipped))
        self.assertEqual(arbitration["active_controller_final"], 2)
        self.assertGreater(arbitration["served_by_standby"], 0)
        print(f"[ link down ] cut at period >= {at}; takeover {takeover}")

    def test_without_a_standby_the_link_down_stops_the_arm_by_the_command_loss_policy(self):
        path = self.hosts("netns-3.yaml", 103)
        group, out = self.launch("command-loss", 103, path, clock="realtime", duration="5")
        at = self.wait_for_periods(out, 1000, group)
        netns.link(hosts_file.load(path), "control-host", "down")
        report, log = self.finished(group, out, expect=3)  # a safe stop (docs/exit-codes.md)
        loss = report["command_loss"]
        self.assertTrue(loss["safe_stop"], loss)
        self.assertGreaterEqual(loss["safe_stop_period"], at, loss)
        # At least H held and R ramped periods before the latch (a late command earlier in the run
        # is held too, so these are lower bounds, as in tests/fault/command_loss_realtime_test.cpp).
        self.assertGreaterEqual(loss["held_periods"], loss["hold_periods"], loss)
        self.assertGreaterEqual(loss["ramped_periods"], loss["ramp_periods"], loss)
        self.assertIn("SAFE STOP", log)

    def test_the_monitors_partition_loses_samples_the_loop_carries_on(self):
        """The monitor on a host of its own; its link down for 1 s, then up: the loop never waits for
        it (realtime), and the monitor counts what it lost and where."""
        path = self.hosts("netns-4.yaml", 104, roles={"standby": "control-host", "monitor": "standby-host"})
        group, out = self.launch("partition", 104, path, clock="realtime", duration="6")
        self.wait_for_periods(out, 1500, group)
        hosts = hosts_file.load(path)
        netns.link(hosts, "standby-host", "down")
        time.sleep(1.0)
        netns.link(hosts, "standby-host", "up")
        # The monitor exits 1 for a record with holes (docs/exit-codes.md), so the launch does too.
        report, log = self.finished(group, out, expect=1)
        self.assertRegex(log, r"scara_monitor \(pid \d+\) failed \(exit status 1\): scara_monitor: 6000 periods, "
                              r"[1-9]\d* lost samples")
        self.assertNotRegex(log, r"scara_(plant|controller|trajgen)[^\n]* failed", "only the monitor may fail here")
        self.assertEqual(report["periods"], 6000, log)
        self.assertFalse(report["command_loss"]["safe_stop"], log)
        self.assertIsNotNone(report["plant_final_report"], "the monitor did not get the plant's final report")
        lost = report["lost_samples_detail"]
        self.assertGreater(report["lost_samples"], 0, "a 1 s partition of the monitor lost nothing")
        self.assertGreater(lost["state"], 0, lost)
        self.assertGreaterEqual(lost["first_missing_state"], 1000, lost)
        self.assertFalse(report["complete"], "a monitor that lost states must not call its record complete")
        print(f"[ monitor partition ] lost {lost}")

    def test_the_cyclone_controller_in_its_own_namespace_drives_the_plant(self):
        path = self.hosts("netns-3.yaml", 105)
        group, out = self.launch("cyclone", 105, path, "--controller-vendor", "cyclone")
        report, log = self.finished(group, out)
        self.assertIn("scara_cyclone_controller", read(os.path.join(out, "pids.json")) + log
                      + read(os.path.join(out, "controller.log")))
        self.assertTrue(report["complete"], log)
        self.assertEqual(read(os.path.join(out, "trace.csv")), self.inproc_trace(),
                         "the Cyclone controller across namespaces is not the in-process run to the last bit")

    def test_secure_across_namespaces(self):
        path = self.hosts("netns-3.yaml", 106)
        group, out = self.launch("secure", 106, path, "--secure", "--security-dir", os.path.join(self.dir, "sec"))
        report, log = self.finished(group, out)
        self.assertTrue(report["complete"], log)
        profile = read(os.path.join(out, "hosts", "plant@plant-host-secure.xml"))
        self.assertIn("198.18.106.1", profile)
        self.assertIn("builtin.PKI-DH", profile)
        self.assertNotIn("127.0.0.1", profile)
        self.assertEqual(read(os.path.join(out, "trace.csv")), self.inproc_trace(),
                         "the secure loop across namespaces is not the in-process run to the last bit")

    def test_packets_go_only_between_the_namespaces_addresses(self):
        """Each role by deploy/node, in its namespace, under strace: every socket send goes to an
        address of the hosts file (198.18.107.x), none to 127.0.0.1, the machine's own addresses or
        IPv6; each process sends to another host. The run is the in-process run to the last bit."""
        path = self.hosts("netns-3.yaml", 107)
        hosts = hosts_file.load(path)
        netns.up(hosts)
        subnet = ipaddress.ip_network("198.18.107.0/24")
        options = ["--hosts", path, "--clock", "lockstep", "--duration", "1", "--domain", "107"]
        groups = {}
        for role in ("monitor", "trajgen", "controller", "plant"):
            trace = os.path.join(self.dir, role + ".strace")
            command = ["ip", "netns", "exec", hosts.host_of(role).namespace, "/usr/bin/strace", "-f", "-qq", "-e",
                       "trace=sendto,sendmsg,sendmmsg,connect", "-o", trace, sys.executable, NODE, role, *options,
                       "--out", os.path.join(self.dir, "node-" + role)]
            groups[role] = Group(command, os.path.join(self.dir, role + ".log"), self.env)
            self.addCleanup(groups[role].stop)
        for role in ("plant", "monitor"):
            self.assertEqual(groups[role].wait(180), 0, f"{role}:\n{read(groups[role].log_path)}")
        for role in ("controller", "trajgen"):
            groups[role].stop()
        own = {h.address for h in hosts.hosts.values()}
        for role in groups:
            text = read(os.path.join(self.dir, role + ".strace"))
            self.assertNotIn("AF_INET6", text, f"{role} sent over IPv6")
            destinations = {match.group(2) for match in INET.finditer(text)}
            foreign = {a for a in destinations if ipaddress.ip_address(a) not in subnet}
            self.assertFalse(foreign, f"{role} sent to addresses outside the namespaces: {foreign}")
            mine = hosts.host_of(role).address
            self.assertTrue(destinations - {mine}, f"{role} sent nothing to another host: {destinations}")
            self.assertLessEqual(destinations, own, destinations)
        self.assertIn(f"peers {', '.join(sorted(own))}", read(groups["plant"].log_path))
        self.assertEqual(read(os.path.join(self.dir, "node-monitor", "trace.csv")), self.inproc_trace("1"))


def cleanup_all():
    """MultiHost.Cleanup (a ctest FIXTURES_CLEANUP): removes the namespaces of every test's hosts
    file, in case a test was killed before its own clean-up ran."""
    with tempfile.TemporaryDirectory() as folder:
        remove_namespaces(os.path.join(SHIPPED, "netns-3.yaml"))
        for domain in DOMAINS:
            for source in ("netns-3.yaml", "netns-4.yaml"):
                remove_namespaces(derived_hosts(source, domain, folder))
    left = sorted(n for n in netns.existing() if re.match(r"mh1\d\d-", n))
    if left:
        print(f"multihost cleanup: still there: {left}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--cleanup"]:
        sys.exit(cleanup_all())
    unittest.main()
