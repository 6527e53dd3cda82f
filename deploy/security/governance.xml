<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS Security governance of the SCARA deployment (template: deploy/security/setup fills in the
  domain range and S/MIME-signs it with the deployment CA; docs/security.md).

  - allow_unauthenticated_participants false + enable_join_access_control true: a participant
    joins only with a certificate of the deployment CA AND a signed permissions grant for the domain.
  - discovery and liveliness protection ENCRYPT: an outsider neither learns the endpoints nor can
    forge or replay the secure discovery / liveliness messages.
  - rtps_protection NONE: the per-topic protection below already authenticates every data and
    metadata submessage; protecting whole RTPS messages as well would sign everything twice.
  - every topic: read and write access control (only granted identities may create or match a
    reader / writer on it), metadata SIGN (every submessage - DATA, HEARTBEAT, ACKNACK - carries a
    receiver-specific GMAC: a forged or altered torque command is dropped before it reaches the
    plant's reader), data ENCRYPT (AES-GCM on the payload: confidentiality of state and torques).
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
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
