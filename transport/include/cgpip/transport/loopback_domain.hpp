#pragma once
// A DDS domain confined to this machine: the loopback interface, no multicast, peers on 127.0.0.1. Tests,
// benchmarks and single-machine runs use it so that nothing is sent to the network.

#include <dds/dds.h>

namespace cgpip::transport {

inline constexpr const char* kLoopbackDomainConfig =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

// The domain entity (delete it to close the domain), or a negative DDS return code.
inline dds_entity_t create_loopback_domain(dds_domainid_t id) { return dds_create_domain(id, kLoopbackDomainConfig); }

}  // namespace cgpip::transport
