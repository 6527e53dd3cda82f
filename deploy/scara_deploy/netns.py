"""Making and removing the network namespaces of a hosts file (deploy/scara_deploy/hosts.py builds the
commands; this runs them). Used by deploy/netns and by deploy/launch --hosts.

Nothing is created in the machine's own network namespace: the bridge lives in the file's switch
namespace and each veth pair is made there with its host end moved straight into the host's
namespace. Removing the namespaces removes every link with them.
"""
import os
import subprocess

from . import hosts as hosts_file
class NetnsError(Exception):
    """`refused`: bad input or a state that must be fixed first (no root, an unknown host,
    namespaces that exist already): exit 2; otherwise an `ip` command failed: exit 1."""

    def __init__(self, message, refused=False):
        super().__init__(message)
        self.refused = refused


def existing():
    """The names of the namespaces that exist now (/run/netns)."""
    try:
        return set(os.listdir("/run/netns"))
    except FileNotFoundError:
        return set()


def require_root(what):
    if os.geteuid() != 0:
        raise NetnsError(f"{what}: network namespaces need root (CAP_SYS_ADMIN and CAP_NET_ADMIN); run as root",
                         refused=True)


def _run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise NetnsError(f"`{' '.join(command)}` failed ({result.returncode}): {result.stderr.strip()}")


def up(hosts):
    """Makes every namespace of `hosts`. Refuses when one of them exists already (its links and
    addresses may not be the file's); on a failure midway removes what it made. Returns the
    names made."""
    require_root(f"deploy/netns up {hosts.path}")
    taken = sorted(set(hosts.namespace_names()) & existing())
    if taken:
        raise NetnsError(f"{hosts.path}: namespace(s) {', '.join(taken)} exist already; remove them first: "
                         f"deploy/netns down {hosts.path}", refused=True)
    try:
        for command in hosts_file.netns_up(hosts):
            _run(command)
    except NetnsError:
        down(hosts)
        raise
    return hosts.namespace_names()


def down(hosts):
    """Removes whichever namespaces of `hosts` exist (none is not an error). Returns the names
    removed; raises NetnsError naming those that could not be."""
    require_root(f"deploy/netns down {hosts.path}")
    present = existing()
    removed, failed = [], []
    for command in hosts_file.netns_down(hosts):
        name = command[-1]
        if name not in present:
            continue
        try:
            _run(command)
            removed.append(name)
        except NetnsError as error:
            failed.append(str(error))
    if failed:
        raise NetnsError("; ".join(failed))
    return removed


def link(hosts, host_name, state):
    """Sets host `host_name`'s one link up or down (a cable pulled, a switch port lost)."""
    if host_name not in hosts.hosts:
        raise NetnsError(f"{hosts.path}: no host '{host_name}' (hosts: {', '.join(hosts.hosts)})", refused=True)
    _run(hosts_file.link_command(hosts, host_name, state))
