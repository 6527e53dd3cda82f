# netns-3.yaml with a fourth host for the standbys: losing the active controller's host (its link
# down) leaves a standby on another host to take over. docs/multi-host.md.
namespaces: true
switch: scara4-switch
prefix_length: 24
hosts:
  plant-host:   {address: 198.18.1.1, namespace: scara4-plant}
  control-host: {address: 198.18.1.2, namespace: scara4-control}
  standby-host: {address: 198.18.1.3, namespace: scara4-standby}
  ops-host:     {address: 198.18.1.4, namespace: scara4-ops}
roles:
  plant: plant-host
  controller: control-host
  standby: standby-host
  trajgen: ops-host
  monitor: ops-host
