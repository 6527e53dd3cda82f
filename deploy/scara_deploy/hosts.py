"""A hosts file (deploy/hosts/*.yaml; docs/multi-host.md): which host each role of the deployment
runs on, and each host's address. Read by deploy/launch --hosts, deploy/node and deploy/netns.

  load               the file, every rule checked; HostsError names file, line, key and rule
  fastdds_profile    one host's Fast DDS profiles: deploy/dds/fastdds_profiles.xml with the host's
                     address instead of 127.0.0.1, every host as an initial peer, no data sharing
  cyclone_config     one host's Cyclone DDS configuration, the same way from deploy/dds/cyclonedds.xml
  netns_up/down      the `ip` commands that make (remove) the namespaces of a `namespaces: true` file
  role_prefix        the argv prefix that runs a role's process on its host (ip netns exec NS)

Everything here is pure (text in, text or argv out) except load, which reads the file.

Why unicast initial peers and not the Discovery Server: docs/multi-host.md, "Discovery".
"""
import ipaddress
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

from . import yaml_files
from .launch_commands import ROLE_NODE

ROLES = tuple(ROLE_NODE)
# RFC 2544's network-benchmarking range: never routed, so namespace addresses from it cannot clash
# with anything the machine's own interfaces reach.
BENCHMARK_RANGE = ipaddress.ip_network("198.18.0.0/15")
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,30}")
HOST_LINK = "eth0"     # each namespace's one link (its end of the veth pair)
BRIDGE = "br0"         # the switch namespace's bridge


class HostsError(Exception):
    pass


@dataclass
class Host:
    name: str
    address: str
    namespace: str = None  # the network namespace that is this host (namespaces: true), else None
    index: int = 0         # position in the file: the switch's port name sw<index>


@dataclass
class Hosts:
    path: str
    namespaces: bool
    switch: str             # the namespace with the bridge (namespaces: true), else None
    prefix_length: int
    hosts: dict             # name -> Host, in file order
    roles: dict = field(default_factory=dict)  # role -> host name

    def host_of(self, role):
        return self.hosts[self.roles[role]]

    def addresses(self):
        return [h.address for h in self.hosts.values()]

    def namespace_names(self):
        return [h.namespace for h in self.hosts.values()] + [self.switch] if self.namespaces else []


def load(path):
    """The hosts file at `path`, checked. Raises HostsError naming file, line, key and rule."""
    try:
        document = yaml_files.load_file(path)
    except yaml_files.YamlFileError as error:
        raise HostsError(str(error)) from None
    where = lambda node, key=None: yaml_files.where(path, node, key)  # noqa: E731
    if not isinstance(document, dict):
        raise HostsError(f"{path}: must be a mapping (namespaces, hosts, roles)")
    known = {"namespaces", "switch", "prefix_length", "hosts", "roles"}
    for key in document:
        if key not in known:
            raise HostsError(f"{where(document, key)}: '{key}': unknown key (expected {', '.join(sorted(known))})")
    namespaces = document.get("namespaces", False)
    if type(namespaces) is not bool:
        raise HostsError(f"{where(document, 'namespaces')}: 'namespaces': must be true or false, got {namespaces!r}")
    prefix_length = document.get("prefix_length", 24)
    if type(prefix_length) is not int or not 8 <= prefix_length <= 30:
        raise HostsError(f"{where(document, 'prefix_length')}: 'prefix_length': must be an integer in 8..30, "
                         f"got {prefix_length!r}")
    switch = document.get("switch")
    if namespaces:
        if not isinstance(switch, str) or not NAME.fullmatch(switch):
            raise HostsError(f"{where(document, 'switch')}: 'switch': a namespaces file names the namespace of its "
                             f"bridge (letters, digits, '_.-', at most 31), got {switch!r}")
    elif switch is not None:
        raise HostsError(f"{where(document, 'switch')}: 'switch': only with namespaces: true")
    entries = document.get("hosts")
    if not isinstance(entries, dict) or not entries:
        raise HostsError(f"{where(document, 'hosts')}: 'hosts': must be a non-empty mapping of host name to "
                         f"{{address, namespace}}")
    hosts, subnet = {}, None
    for index, (name, entry) in enumerate(entries.items()):
        here = where(entries, name)
        if not isinstance(name, str) or not NAME.fullmatch(name):
            raise HostsError(f"{here}: hosts: '{name}': a host name is letters, digits and '_.-' (at most 31)")
        if not isinstance(entry, dict):
            raise HostsError(f"{here}: 'hosts.{name}': must be a mapping {{address: ..., namespace: ...}}")
        for key in entry:
            if key not in ("address", "namespace"):
                raise HostsError(f"{where(entry, key)}: 'hosts.{name}.{key}': unknown key (expected address, namespace)")
        text = entry.get("address")
        try:
            address = ipaddress.IPv4Address(text)
        except (ipaddress.AddressValueError, ValueError):
            raise HostsError(f"{where(entry, 'address')}: 'hosts.{name}.address': must be an IPv4 address, "
                             f"got {text!r}") from None
        if address.is_loopback or address.is_multicast or address.is_unspecified:
            raise HostsError(f"{where(entry, 'address')}: 'hosts.{name}.address': {address} is not a host's unicast "
                             f"address (loopback, multicast and 0.0.0.0 are refused)")
        namespace = entry.get("namespace")
        if namespaces:
            if address not in BENCHMARK_RANGE:
                raise HostsError(f"{where(entry, 'address')}: 'hosts.{name}.address': a namespace's address must be in "
                                 f"{BENCHMARK_RANGE} (it must exist only inside the namespaces), got {address}")
            if not isinstance(namespace, str) or not NAME.fullmatch(namespace):
                raise HostsError(f"{where(entry, 'namespace') if 'namespace' in entry else here}: "
                                 f"'hosts.{name}.namespace': required with namespaces: true (letters, digits, '_.-', "
                                 f"at most 31), got {namespace!r}")
            net = ipaddress.ip_network(f"{address}/{prefix_length}", strict=False)
            if subnet is None:
                subnet = net
            elif net != subnet:
                raise HostsError(f"{where(entry, 'address')}: 'hosts.{name}.address': {address} is not in {subnet}, "
                                 f"the subnet of the first host (one bridge, one subnet)")
        elif namespace is not None:
            raise HostsError(f"{where(entry, 'namespace')}: 'hosts.{name}.namespace': only with namespaces: true")
        for other in hosts.values():
            if other.address == str(address):
                raise HostsError(f"{where(entry, 'address')}: 'hosts.{name}.address': {address} is also host "
                                 f"'{other.name}''s")
            if namespaces and other.namespace == namespace:
                raise HostsError(f"{where(entry, 'namespace')}: 'hosts.{name}.namespace': '{namespace}' is also host "
                                 f"'{other.name}''s")
        if namespaces and namespace == switch:
            raise HostsError(f"{where(entry, 'namespace')}: 'hosts.{name}.namespace': '{namespace}' is the switch's")
        hosts[name] = Host(name, str(address), namespace, index)
    roles = document.get("roles")
    if not isinstance(roles, dict):
        raise HostsError(f"{where(document, 'roles')}: 'roles': must be a mapping of role "
                         f"({', '.join(ROLES)}) to host name")
    result = {}
    for role, host in roles.items():
        if role not in ROLES:
            raise HostsError(f"{where(roles, role)}: 'roles.{role}': unknown role (expected {', '.join(ROLES)})")
        if host not in hosts:
            raise HostsError(f"{where(roles, role)}: 'roles.{role}': '{host}' is not a host of 'hosts' "
                             f"({', '.join(hosts)})")
        result[role] = host
    for role in ROLES:
        if role == "standby":
            continue
        if role not in result:
            raise HostsError(f"{where(roles)}: 'roles.{role}': missing (every role but standby needs a host)")
    result.setdefault("standby", result["controller"])  # standbys beside the active controller unless told
    return Hosts(path, namespaces, switch if namespaces else None, prefix_length, hosts, result)


def relocated_copy(source, destination, prefix, octet, first=1, roles=None, one_host=False):
    """Writes namespaces hosts file `source` to `destination` with namespaces and addresses of its
    own, for a test or a bench that must not meet another's: namespaces prefix + host name, the
    switch prefix + "switch", addresses 198.18.<octet>.<first>, .<first + 1>, ... in file order.
    `roles` overrides some roles; `one_host` keeps the first host only, with every role on it.
    Returns `destination`."""
    import yaml
    with open(source, encoding="utf-8") as handle:
        document = yaml.safe_load(handle)
    if one_host:
        name = next(iter(document["hosts"]))
        document["hosts"] = {name: document["hosts"][name]}
        document["roles"] = {role: name for role in document["roles"]}
    document["switch"] = prefix + "switch"
    for index, (name, entry) in enumerate(document["hosts"].items()):
        entry["namespace"] = prefix + name
        entry["address"] = f"198.18.{octet}.{first + index}"
    document["roles"].update(roles or {})
    with open(destination, "w", encoding="utf-8") as handle:
        yaml.safe_dump(document, handle, sort_keys=False)
    return destination


# --- DDS configuration of one host --------------------------------------------------------------
FASTDDS_NS = "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"


def _q(tag):
    return f"{{{FASTDDS_NS}}}{tag}"


def _emptied(element):
    """`element` without its children (the base's loopback entries), to be refilled."""
    for child in list(element):
        element.remove(child)
    return element


def _generated(root, hosts, host_name, base, changes):
    """The rewritten document as text, headed by a comment saying what made it from which base."""
    host = hosts.hosts[host_name]
    root.insert(0, ET.Comment(f" Generated by deploy/scara_deploy/hosts.py for host '{host_name}' ({host.address}) of "
                              f"{hosts.path}: {base} (where each setting is explained) with {changes}. Do not "
                              f"edit; docs/multi-host.md. "))
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8" ?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _udpv4_locator(address):
    locator = ET.Element(_q("locator"))
    ET.SubElement(ET.SubElement(locator, _q("udpv4")), _q("address")).text = address
    return locator


def fastdds_profile(base_text, hosts, host_name):
    """The Fast DDS profiles of host `host_name`: `base_text` (deploy/dds/fastdds_profiles.xml)
    with three changes, every QoS otherwise the same:
      - the one UDPv4 transport is whitelisted to the host's address instead of 127.0.0.1, and
        discovery is received there (metatraffic unicast);
      - the initial peers are every host's address (the well-known ports of participant ids
        0..maxInitialPeersRange-1 on each): unicast discovery, no multicast;
      - data sharing is OFF on every endpoint: it is shared memory, which only works on one host;
        between namespaces of one machine it would carry the loop past the network under test.
    Raises HostsError when the base does not have the shape this rewrite expects."""
    host = hosts.hosts[host_name]
    ET.register_namespace("", FASTDDS_NS)
    root = ET.fromstring(base_text)  # without the base's comments: they describe the loopback profile
    whitelists = root.findall(f".//{_q('transport_descriptor')}/{_q('interfaceWhiteList')}")
    participants = root.findall(f".//{_q('participant')}")
    if len(whitelists) != 1 or len(participants) != 1:
        raise HostsError("fastdds_profiles.xml: expected one transport descriptor with an interfaceWhiteList and one "
                         "participant profile")
    ET.SubElement(_emptied(whitelists[0]), _q("address")).text = host.address
    builtin = participants[0].find(f"{_q('rtps')}/{_q('builtin')}")
    metatraffic = builtin.find(_q("metatrafficUnicastLocatorList"))
    peers = builtin.find(_q("initialPeersList"))
    if metatraffic is None or peers is None:
        raise HostsError("fastdds_profiles.xml: the participant has no metatrafficUnicastLocatorList or "
                         "initialPeersList to rewrite")
    for element, addresses in ((metatraffic, [host.address]), (peers, hosts.addresses())):
        _emptied(element).extend(_udpv4_locator(address) for address in addresses)
    name = participants[0].find(f"{_q('rtps')}/{_q('name')}")
    if name is not None:
        name.text = f"{name.text}@{host_name}"
    for endpoint in root.findall(f".//{_q('data_writer')}") + root.findall(f".//{_q('data_reader')}"):
        qos = endpoint.find(_q("qos"))
        if qos is None:
            qos = ET.SubElement(endpoint, _q("qos"))
        sharing = qos.find(_q("data_sharing"))
        if sharing is None:
            sharing = ET.SubElement(qos, _q("data_sharing"))
        ET.SubElement(_emptied(sharing), _q("kind")).text = "OFF"
    return _generated(root, hosts, host_name, "deploy/dds/fastdds_profiles.xml",
                      "this host's address as the one interface, every host of the file as an initial peer, "
                      "data sharing off")


CYCLONE_NS = "https://cdds.io/config"


def cyclone_config(base_text, hosts, host_name):
    """The Cyclone DDS configuration of host `host_name`: `base_text` (deploy/dds/cyclonedds.xml)
    with the host's address as the one interface and every host's address as a discovery peer."""
    host = hosts.hosts[host_name]
    ET.register_namespace("", CYCLONE_NS)
    root = ET.fromstring(base_text)  # without the base's comments: they describe the loopback configuration
    q = lambda tag: f"{{{CYCLONE_NS}}}{tag}"  # noqa: E731
    interfaces = root.findall(f".//{q('Interfaces')}")
    peers = root.findall(f".//{q('Peers')}")
    if len(interfaces) != 1 or len(peers) != 1:
        raise HostsError("cyclonedds.xml: expected one <Interfaces> and one <Peers> to rewrite")
    ET.SubElement(_emptied(interfaces[0]), q("NetworkInterface"), {"address": host.address})
    peer_list = _emptied(peers[0])
    for address in hosts.addresses():
        ET.SubElement(peer_list, q("Peer"), {"address": address})
    return _generated(root, hosts, host_name, "deploy/dds/cyclonedds.xml",
                      "this host's address as the one interface and every host of the file as a peer")


# --- network namespaces ---------------------------------------------------------------------------
def switch_port(host):
    return f"sw{host.index}"


def netns_up(hosts):
    """The `ip` commands that make the namespaces of `hosts` (namespaces: true), in order: the
    switch namespace with its bridge, then per host a namespace, a veth pair made inside the switch
    namespace with its other end moved straight into the host's (nothing is ever created in the
    machine's own namespace), the address, the links up, and the host's loopback up (two roles on
    one host talk over the host's own address, through lo)."""
    if not hosts.namespaces:
        raise HostsError(f"{hosts.path}: namespaces: false (real hosts); nothing to make")
    sw = hosts.switch
    commands = [["ip", "netns", "add", sw],
                ["ip", "-n", sw, "link", "add", BRIDGE, "type", "bridge"],
                ["ip", "-n", sw, "link", "set", BRIDGE, "up"]]
    for host in hosts.hosts.values():
        ns, port = host.namespace, switch_port(host)
        commands += [["ip", "netns", "add", ns],
                     ["ip", "-n", sw, "link", "add", port, "type", "veth", "peer", "name", HOST_LINK, "netns", ns],
                     ["ip", "-n", sw, "link", "set", port, "master", BRIDGE, "up"],
                     ["ip", "-n", ns, "addr", "add", f"{host.address}/{hosts.prefix_length}", "dev", HOST_LINK],
                     ["ip", "-n", ns, "link", "set", HOST_LINK, "up"],
                     ["ip", "-n", ns, "link", "set", "lo", "up"]]
    return commands


def netns_down(hosts):
    """The commands that remove every namespace of `hosts`; deleting a namespace deletes its links
    (and a veth pair with either end), so this is all there is to remove."""
    if not hosts.namespaces:
        raise HostsError(f"{hosts.path}: namespaces: false (real hosts); nothing to remove")
    return [["ip", "netns", "delete", ns] for ns in hosts.namespace_names()]


def link_command(hosts, host_name, state):
    """`ip link set` on a host's one link (namespaces: true): state 'down' cuts the host off."""
    if state not in ("up", "down"):
        raise HostsError(f"link state must be up or down, got {state!r}")
    return ["ip", "-n", hosts.hosts[host_name].namespace, "link", "set", HOST_LINK, state]


def role_prefix(hosts, role):
    """The argv prefix that runs `role`'s process on its host: `ip netns exec NS` (which execs in
    place: the pid and the process group are the node's) for namespaces, nothing for real hosts
    (deploy/node runs there)."""
    if hosts is None or not hosts.namespaces:
        return []
    return ["ip", "netns", "exec", hosts.host_of(role).namespace]
