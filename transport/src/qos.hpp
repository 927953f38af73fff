#pragma once
// The QoS of every topic, in one place, so the two sides of a topic always agree.

#include <cstdint>
#include <memory>

#include <dds/dds.h>

namespace cgpip::transport::detail {

using Qos = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

// Reliable, volatile, a few samples deep per instance: request/reply topics have at most one message in
// flight per key. A write may wait this long for acknowledgements of an earlier, large message.
inline Qos request_reply_qos(std::int32_t depth = 4, dds_duration_t max_blocking = DDS_SECS(1)) {
  Qos q(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, max_blocking);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

// The server's published state (jobs, shards, assignments): the latest value of each instance, kept for
// readers that join late. Deleting the writer (a server that shuts down) disposes nothing, so islands
// keep their work until a server says otherwise; the server disposes instances itself.
inline Qos state_qos() {
  Qos q(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_writer_data_lifecycle(q.get(), false);
  return q;
}

// How long an island process may be silent on the wire before the server takes its islands for lost.
inline constexpr dds_duration_t kIslandLease = DDS_MSECS(1000);

// Heartbeats: only the latest counts, and the writer's liveliness tells the server when the process died.
inline Qos heartbeat_qos() {
  Qos q(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, kIslandLease);
  return q;
}

}  // namespace cgpip::transport::detail
