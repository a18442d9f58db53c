<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 configuration for a real site: the fleet's own network, multicast discovery
  on one named interface. NOT for tests, the demo or benchmarks on a shared machine: those use
  loopback.xml (or the per-namespace configs that deploy/netns/ generates).

  Placeholders to fill in per site (or set the environment variables, which Cyclone expands):
    TAGFLEET_DDS_INTERFACE   network interface of the fleet network, e.g. wlan0, eth1, enp3s0
  and, in the Domain element below, the site's DDS domain id (0..230) instead of "any" if
  several fleets share one network: every node of a fleet uses the same id.
  Use it with:
    CYCLONEDDS_URI=file:///opt/tagfleet/deploy/cyclonedds/lan.xml
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- One interface: the fleet network. multicast="true" overrides Cyclone's guess for
             Wi-Fi interfaces, which it otherwise treats as unable to multicast. -->
        <NetworkInterface name="${TAGFLEET_DDS_INTERFACE:-eth0}" multicast="true"/>
      </Interfaces>
      <!-- Multicast for participant discovery and for data to several readers. On a Wi-Fi
           network whose access points handle multicast badly, use "spdp" (discovery only)
           and data goes unicast. -->
      <AllowMulticast>true</AllowMulticast>
      <!-- Keep discovery on the site network; raise if the fleet spans routed subnets. -->
      <MulticastTimeToLive>1</MulticastTimeToLive>
      <!-- Large trajectory samples fragment; 64 kB datagrams keep the fragment count low on a
           wired network. Lower to 8 kB (and FragmentSize 1344 B) on lossy Wi-Fi. -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <!-- A robot whose link drops is declared gone after the lease; its agent's outbox holds
           everything unacknowledged meanwhile and resends it when the link is back. -->
      <LeaseDuration>10 s</LeaseDuration>
      <!-- Announce often enough that a robot coming back into coverage is rediscovered within
           a few seconds. -->
      <SPDPInterval>2 s</SPDPInterval>
      <!-- Optional unicast peers, e.g. the mapper host, for subnets where multicast does not
           reach every robot:
      <Peers><Peer address="mapper.site.example"/></Peers>
      -->
    </Discovery>
  </Domain>
</CycloneDDS>
