# Three hosts for a demo or a test on one machine: network namespaces made by `deploy/netns up`
# (deploy/launch --hosts makes them itself when they are missing, and removes what it made).
# Addresses are from 198.18.0.0/15, the range reserved for network benchmarking (RFC 2544): they
# exist only inside these namespaces, which are joined by a bridge in a namespace of their own, so
# no packet of the loop ever reaches the machine's own interfaces. docs/multi-host.md.
namespaces: true
switch: scara-switch          # the namespace of the bridge every host's link is plugged into
prefix_length: 24
hosts:
  plant-host:   {address: 198.18.0.1, namespace: scara-plant}
  control-host: {address: 198.18.0.2, namespace: scara-control}
  ops-host:     {address: 198.18.0.3, namespace: scara-ops}
roles:
  plant: plant-host
  controller: control-host    # the active controller (id 1)
  standby: control-host       # standbys and swapped-in controllers
  trajgen: ops-host
  monitor: ops-host           # the run folder is written on this host
