<?xml version="1.0" encoding="UTF-8" ?>
<!--
  flexmdo participant profile for several workstations: discovery through a
  Fast DDS Discovery Server (no multicast). Set FLEXMDO_DISCOVERY_SERVER to
  the server's IPv4:port (e.g. 10.0.0.5:11811) on every host; flexmdo makes
  the participant a CLIENT of that server (a monitor a SUPER_CLIENT).
  Run the server with deploy/discovery-server. Builtin transports are off:
  UDPv4 on the host's interfaces (also between processes of one host).
  flexmdo_network_shm adds SHM between processes of one host: faster for MB
  samples, but not robust to a killed process in Fast DDS 2.9 (see
  loopback.xml and docs/dds-layer.md).
  docs/deployment.md has the walk-through.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flexmdo_net_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>flexmdo_net_udp</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers, as loopback.xml (docs/dds-layer.md, "Socket buffers") -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <!-- UDP only (the default for several workstations). -->
    <participant profile_name="flexmdo_network">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_net_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- UDP only: what two processes on different hosts use between them.
         The multi-workstation tests use it so that SHM (shared by network
         namespaces of one machine) cannot stand in for the network. -->
    <participant profile_name="flexmdo_network_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_net_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- SHM between processes of one host + UDP: opt-in (above). -->
    <participant profile_name="flexmdo_network_shm">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_net_shm</transport_id>
          <transport_id>flexmdo_net_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

  </profiles>
</dds>
