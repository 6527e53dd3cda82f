<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration of the SCARA loop's Cyclone processes (scara_cyclone_controller,
  scara_cyclone_observer), loaded through CYCLONEDDS_URI; those executables refuse to start
  without it. docs/interop.md explains each choice.

  Loopback only: every packet stays on 127.0.0.1. One interface (127.0.0.1), no multicast at all
  (discovery and data are unicast), and discovery goes to the well-known unicast ports of
  127.0.0.1 for participant indices 0..MaxAutoParticipantIndex: the Fast DDS participants of the
  loop (initial peers 127.0.0.1, no multicast locator) sit on those same ports, so each side finds
  the other. ParticipantIndex=auto gives every Cyclone process its own index (its own ports).
  Cyclone cannot use Fast DDS's data sharing: the two vendors exchange data over UDP on 127.0.0.1,
  the one transport of the Fast DDS profile.
  Domain id "any": the id comes from deploy/dds/topics.yaml or the node's domain option.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
