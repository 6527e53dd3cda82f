# Real hosts on a LAN (namespaces: false): each runs its roles with deploy/node (docs/multi-host.md).
# Replace the addresses with your hosts'; discovery is unicast to every address listed here.
namespaces: false
hosts:
  cell-plant: {address: 192.168.10.11}
  cell-ctrl:  {address: 192.168.10.12}
  cell-ops:   {address: 192.168.10.13}
roles:
  plant: cell-plant
  controller: cell-ctrl
  standby: cell-ctrl
  trajgen: cell-ops
  monitor: cell-ops
