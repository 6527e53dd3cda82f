"""deploy/scara_deploy/hosts.py: the hosts file's rules, the host profiles made from the loopback ones, and
the namespace commands (pure: no namespace is made here; tests/multihost makes them)."""
import os
import textwrap
import unittest
import xml.etree.ElementTree as ET

import launcher_env
from scara_deploy import hosts

FASTDDS = os.path.join(launcher_env.REPO, "deploy", "dds", "fastdds_profiles.xml")
CYCLONE = os.path.join(launcher_env.REPO, "deploy", "dds", "cyclonedds.xml")
SHIPPED = os.path.join(launcher_env.REPO, "deploy", "hosts")
NS = {"f": hosts.FASTDDS_NS}

GOOD = """\
namespaces: true
switch: t-switch
hosts:
  a: {address: 198.18.7.1, namespace: t-a}
  b: {address: 198.18.7.2, namespace: t-b}
roles:
  plant: a
  controller: b
  trajgen: a
  monitor: a
"""


def canonical(element):
    """The element as text without layout whitespace and comments (the host profile is re-indented)."""
    copy = ET.fromstring(ET.tostring(element))
    for node in copy.iter():
        node.text = node.text.strip() if node.text else None
        node.tail = None
    return ET.tostring(copy, encoding="unicode")


def read(path):
    with open(path, encoding="utf-8") as handle:
        return handle.read()


class HostsFileRules(unittest.TestCase):
    def load(self, text):
        path = os.path.join(launcher_env.scratch(self), "hosts.yaml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(textwrap.dedent(text))
        return hosts.load(path)

    def refused(self, text, *fragments):
        with self.assertRaises(hosts.HostsError) as caught:
            self.load(text)
        for fragment in fragments:
            self.assertIn(fragment, str(caught.exception))
        return str(caught.exception)

    def test_the_shipped_files_load(self):
        for name in sorted(os.listdir(SHIPPED)):
            with self.subTest(name=name):
                loaded = hosts.load(os.path.join(SHIPPED, name))
                self.assertEqual(set(loaded.roles), set(hosts.ROLES))

    def test_a_good_file_and_the_standby_defaults_to_the_controllers_host(self):
        loaded = self.load(GOOD)
        self.assertEqual(loaded.roles["standby"], "b")
        self.assertEqual(loaded.addresses(), ["198.18.7.1", "198.18.7.2"])
        self.assertEqual(loaded.namespace_names(), ["t-a", "t-b", "t-switch"])

    def test_a_namespace_address_outside_the_benchmarking_range_is_refused_with_its_line(self):
        message = self.refused(GOOD.replace("198.18.7.2", "10.0.0.2"), "'hosts.b.address'", "198.18.0.0/15")
        self.assertRegex(message, r"hosts\.yaml:\d+: ")

    def test_other_rules(self):
        self.refused(GOOD.replace("198.18.7.2", "198.18.7.1"), "also host 'a'")
        self.refused(GOOD.replace("t-b}", "t-a}"), "'t-a' is also host 'a'")
        self.refused(GOOD.replace("198.18.7.2", "198.18.9.2"), "not in 198.18.7.0/24")
        self.refused(GOOD.replace("198.18.7.2", "banana"), "must be an IPv4 address")
        self.refused(GOOD.replace("  monitor: a\n", ""), "'roles.monitor': missing")
        self.refused(GOOD.replace("monitor: a", "monitor: c"), "'c' is not a host")
        self.refused(GOOD.replace("monitor: a", "watcher: a"), "'roles.watcher': unknown role")
        self.refused(GOOD.replace("switch: t-switch\n", ""), "'switch'")
        self.refused(GOOD.replace(", namespace: t-b", ""), "'hosts.b.namespace': required")
        self.refused("namespaces: false\nhosts:\n  a: {address: 127.0.0.1}\nroles: {}\n", "loopback")
        self.refused(GOOD + "extra: 1\n", "'extra': unknown key")

    def test_real_hosts_take_any_unicast_address_and_no_namespace(self):
        loaded = hosts.load(os.path.join(SHIPPED, "lan-example.yaml"))
        self.assertFalse(loaded.namespaces)
        self.assertEqual(hosts.role_prefix(loaded, "plant"), [])
        with self.assertRaises(hosts.HostsError):
            hosts.netns_up(loaded)


class HostProfiles(unittest.TestCase):
    def setUp(self):
        self.hosts = hosts.load(os.path.join(SHIPPED, "netns-3.yaml"))
        self.text = hosts.fastdds_profile(read(FASTDDS), self.hosts, "control-host")
        self.root = ET.fromstring(self.text)
        self.base = ET.fromstring(read(FASTDDS))

    def test_the_host_address_replaces_loopback_everywhere(self):
        self.assertNotIn("127.0.0.1", self.text)
        whitelist = [a.text for a in self.root.findall(".//f:interfaceWhiteList/f:address", NS)]
        self.assertEqual(whitelist, ["198.18.0.2"])
        metatraffic = [a.text for a in self.root.findall(".//f:metatrafficUnicastLocatorList//f:address", NS)]
        self.assertEqual(metatraffic, ["198.18.0.2"])
        peers = [a.text for a in self.root.findall(".//f:initialPeersList//f:address", NS)]
        self.assertEqual(peers, ["198.18.0.1", "198.18.0.2", "198.18.0.3"])
        self.assertIsNone(self.root.find(".//f:metatrafficMulticastLocatorList", NS))
        self.assertEqual(self.root.find(".//f:useBuiltinTransports", NS).text, "false")

    def test_data_sharing_is_off_on_every_endpoint_and_every_other_qos_is_the_bases(self):
        endpoints = self.root.findall(".//f:data_writer", NS) + self.root.findall(".//f:data_reader", NS)
        base = self.base.findall(".//f:data_writer", NS) + self.base.findall(".//f:data_reader", NS)
        self.assertEqual(len(endpoints), len(base))
        for ours, theirs in zip(endpoints, base):
            self.assertEqual(ours.get("profile_name"), theirs.get("profile_name"))
            self.assertEqual(ours.find("f:qos/f:data_sharing/f:kind", NS).text, "OFF", ours.get("profile_name"))
            for element in (ours, theirs):
                qos = element.find("f:qos", NS)
                sharing = qos.find("f:data_sharing", NS) if qos is not None else None
                if sharing is not None:
                    qos.remove(sharing)
            self.assertEqual(canonical(ours), canonical(theirs), ours.get("profile_name"))

    def test_cyclone_config_has_the_host_interface_and_every_peer(self):
        text = hosts.cyclone_config(read(CYCLONE), self.hosts, "plant-host")
        self.assertNotIn("127.0.0.1", text)
        root = ET.fromstring(text)
        q = "{" + hosts.CYCLONE_NS + "}"
        self.assertEqual([e.get("address") for e in root.iter(q + "NetworkInterface")], ["198.18.0.1"])
        self.assertEqual([e.get("address") for e in root.iter(q + "Peer")], ["198.18.0.1", "198.18.0.2", "198.18.0.3"])
        self.assertEqual(root.find(f".//{q}AllowMulticast").text, "false")


class NamespaceCommands(unittest.TestCase):
    def test_nothing_is_made_in_the_machines_own_namespace(self):
        loaded = hosts.load(os.path.join(SHIPPED, "netns-3.yaml"))
        commands = hosts.netns_up(loaded)
        for command in commands:
            self.assertEqual(command[0], "ip")
            # Either a namespace is added, or the command runs inside one (-n NS).
            self.assertTrue(command[1:3] == ["netns", "add"] or command[1] == "-n", command)
            if "veth" in command:
                self.assertEqual(command[-2], "netns", command)  # the host end goes straight into the host
        self.assertEqual(hosts.netns_down(loaded)[-1], ["ip", "netns", "delete", "scara-switch"])
        self.assertEqual(hosts.role_prefix(loaded, "monitor"), ["ip", "netns", "exec", "scara-ops"])
        self.assertEqual(hosts.link_command(loaded, "control-host", "down"),
                         ["ip", "-n", "scara-control", "link", "set", "eth0", "down"])


if __name__ == "__main__":
    unittest.main()


class OwnedSecurityMaterial(unittest.TestCase):
    """deploy/launch --secure without --security-dir: access-only material on one host, encrypt
    across hosts, each in its own folder (docs/security.md, "Which protection, and why")."""

    def test_the_protection_follows_the_deployment(self):
        from scara_deploy import multiprocess_launch
        self.assertEqual(multiprocess_launch.OWNED_PROTECTION, {False: "access-only", True: "encrypt"})
        self.assertEqual(multiprocess_launch.owned_security_dir("/b", False), "/b/security")
        self.assertEqual(multiprocess_launch.owned_security_dir("/b", True), "/b/security-hosts")

    def test_the_protection_is_read_from_the_governance_setup_wrote(self):
        from scara_deploy import multiprocess_launch
        folder = launcher_env.scratch(self)
        self.assertIsNone(multiprocess_launch.protection_of(folder))
        template = read(os.path.join(launcher_env.REPO, "deploy", "security", "governance.xml"))
        path = os.path.join(folder, "governance.xml")
        for comment, expected in (("", "encrypt"),
                                  ("<!-- access-only variant (deploy/security/setup --protection access-only) -->\n",
                                   "access-only"),
                                  ("<!-- full variant (deploy/security/setup --protection full) -->\n", "full")):
            with open(path, "w", encoding="utf-8") as handle:
                handle.write(template.replace("<dds ", comment + "<dds ", 1))
            self.assertEqual(multiprocess_launch.protection_of(folder), expected)


class RelocatedCopies(unittest.TestCase):
    """The copies tests and benches make of a shipped file, so that their namespaces never meet."""

    def test_a_copy_has_its_own_namespaces_and_subnet_and_loads(self):
        folder = launcher_env.scratch(self)
        path = hosts.relocated_copy(os.path.join(SHIPPED, "netns-4.yaml"), os.path.join(folder, "h.yaml"), "t9-", 9,
                                    roles={"monitor": "standby-host"})
        loaded = hosts.load(path)
        self.assertEqual(loaded.namespace_names(),
                         ["t9-plant-host", "t9-control-host", "t9-standby-host", "t9-ops-host", "t9-switch"])
        self.assertEqual(loaded.addresses(), ["198.18.9.1", "198.18.9.2", "198.18.9.3", "198.18.9.4"])
        self.assertEqual(loaded.roles["monitor"], "standby-host")
        self.assertEqual(loaded.roles["trajgen"], "ops-host")

    def test_one_host_keeps_the_first_with_every_role(self):
        folder = launcher_env.scratch(self)
        loaded = hosts.load(hosts.relocated_copy(os.path.join(SHIPPED, "netns-3.yaml"), os.path.join(folder, "h.yaml"),
                                                 "t1-", 9, first=101, one_host=True))
        self.assertEqual(list(loaded.hosts), ["plant-host"])
        self.assertEqual(loaded.addresses(), ["198.18.9.101"])
        self.assertEqual(set(loaded.roles.values()), {"plant-host"})
