#pragma once
// `cgpip server` on the network: puts a Cluster behind Cyclone DDS. It publishes the running jobs, their
// training shards and the islands' assignments (transient-local, so an island that joins late gets
// them), follows the islands' heartbeats and their writers' liveliness (an island process killed with
// SIGKILL is noticed within about a second), answers the sync, and serves the control requests of
// `cgpip submit/status/cancel/results`. Every received message is validated; a bad one is counted and
// logged with its sender, and changes nothing.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "cgpip/server/cluster.hpp"

namespace cgpip::transport {

struct ServerCounters {
  std::uint64_t syncs_served = 0;
  std::uint64_t syncs_rejected = 0;  // malformed sync requests and requests for jobs not running
  std::uint64_t controls_served = 0;
  std::uint64_t controls_rejected = 0;  // malformed control requests (bad version, sizes, settings, images)
  std::uint64_t heartbeats_rejected = 0;
  std::uint64_t islands_lost = 0;  // by liveliness or silence
};

class DdsClusterServer {
 public:
  // Starts serving at once on its own threads; `cluster` must outlive this object.
  DdsClusterServer(dds_entity_t participant, Cluster& cluster, std::function<void(const std::string&)> log = {});
  ~DdsClusterServer();
  DdsClusterServer(const DdsClusterServer&) = delete;
  DdsClusterServer& operator=(const DdsClusterServer&) = delete;

  ServerCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgpip::transport
