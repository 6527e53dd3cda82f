<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS Security governance of the SCARA deployment (template: deploy/security/setup fills in the
  domain range and S/MIME-signs it with the deployment CA; docs/security.md).

  - allow_unauthenticated_participants false + enable_join_access_control true: a participant
    joins only with a certificate of the deployment CA AND a signed permissions grant for the domain.
  - discovery and liveliness protection ENCRYPT: an outsider neither learns the endpoints nor can
    forge or replay the secure discovery / liveliness messages.
  - rtps_protection NONE: the per-topic protection below already covers what matters; protecting
    whole RTPS messages as well would add a second transform to every packet.
  - every topic: read and write access control (only granted identities may create or match a
    reader / writer on it) and data ENCRYPT: AES-GCM with the writer's key on every payload, which
    both hides state and torques and authenticates them - a forged or altered command payload
    fails its tag and is dropped before it reaches the plant's reader.
  - metadata NONE (issue 13): HEARTBEAT, ACKNACK and GAP travel without receiver-specific MACs.
    With SIGN (deploy/security/setup, protection full) every DATA, HEARTBEAT and ACKNACK got one
    MAC per reader, and on this 2-core machine that overloaded the loop's CPU: 9 s realtime runs
    lost thousands of monitor samples in 2 of 4 runs, against none in 8 with NONE
    (docs/security.md "Why the payload and not the submessage"). What NONE gives up: a local
    process able to write to the loopback ports or to data-sharing segments can forge reliability traffic (a GAP that
    makes the monitor skip samples, ACKNACKs that cause repair traffic) or replay a recorded DATA
    submessage; without a key it cannot make the plant apply a torque no controller computed (a
    replayed command carries an old period and is rejected as stale). The payload key is the
    writer's and every matched reader holds it: the monitor, an authorised reader of commands,
    could forge one; SIGN's receiver-specific MACs would stop that too (docs/security.md).
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
