<?xml version="1.0" encoding="UTF-8" ?>
<!--
  flexmdo participant profiles for one host: all DDS traffic stays on this
  machine. Builtin transports are off; UDPv4 restricted to 127.0.0.1;
  discovery by unicast to 127.0.0.1. maxInitialPeersRange 120: every
  participant id of a domain on this host (flexmdo picks them at random,
  see common/dds/src/participant.cpp).

  flexmdo_loopback (UDP only) is the default for local runs and every test.
  Socket buffers of 4 MiB (the kernel caps them at net.core.rmem_max /
  wmem_max): with the kernel's default of 208 KiB a sample of a few
  hundred KB (a stiffened SectionDesign, a LoadSet) lost fragments and
  waited for the writer's next heartbeat (50 ms) to have them sent again
  (docs/dds-layer.md, "Socket buffers").
  flexmdo_loopback_shm adds Fast DDS's shared-memory transport (faster for
  MB samples) but is not robust to a killed process in Fast DDS 2.9: after
  a SIGKILL, other processes on the host, even on other domains, can stop
  hearing each other for good (docs/dds-layer.md, "Why UDP by default").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flexmdo_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>flexmdo_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>120</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!-- UDP on 127.0.0.1 only (the default). -->
    <participant profile_name="flexmdo_loopback">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- UDP on 127.0.0.1 only, by a name that says so (= flexmdo_loopback). -->
    <participant profile_name="flexmdo_loopback_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- SHM + UDP on 127.0.0.1: opt-in, not robust to killed processes (above). -->
    <participant profile_name="flexmdo_loopback_shm">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>flexmdo_shm</transport_id>
          <transport_id>flexmdo_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

  </profiles>
</dds>
