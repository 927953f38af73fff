#pragma once
// What the server does with one control request that passed the message checks (cluster_messages.hpp): submit,
// status, cancel and result, against the Cluster. Kept apart from the DDS reader so that the fuzz harness
// drives the very code the server runs. A request the cluster refuses (unknown job, a job not running, a
// dataset that does not fit) throws ClusterError or MessageError; the caller turns that into the reply's error.

#include <functional>
#include <string>

#include "cgpip/server/cluster.hpp"
#include "cgpip/transport/cluster_messages.hpp"

namespace cgpip::transport {

// Fills `reply`'s body (and, for a result, its shards); `say` gets one line for a submit or cancel.
void serve_control(Cluster& cluster, const ControlRequest& request, ControlReply& reply,
                   const std::function<void(const std::string&)>& say);

}  // namespace cgpip::transport
