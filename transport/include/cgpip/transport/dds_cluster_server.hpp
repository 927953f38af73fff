#pragma once
// `cgpip server` on the network: puts a Cluster behind Cyclone DDS. It publishes the running jobs, their
// training shards and the islands' assignments (transient-local, so an island that joins late gets
// them), follows the islands' heartbeats and their writers' liveliness (an island process killed with
// SIGKILL is noticed within about a second), answers the sync, and serves the control requests of
// `cgpip submit/status/cancel/results`. Every received message is validated; a bad one is counted and
// logged with its sender, and changes nothing.
//
// One server per domain (server_presence.hpp): it refuses to start beside a live server, and when it later
// finds one that started before it (both started together, or a partition healed), it steps down: it stops
// answering syncs and requests and stops publishing, says so in its log, and stepped_down() tells why, so
// that `cgpip server` exits. Its islands then follow the older server.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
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
  // `look_for_servers`: how long to look for another server before serving; discovery on a network takes well
  // under the default.
  DdsClusterServer(dds_entity_t participant, Cluster& cluster, std::function<void(const std::string&)> log = {},
                   std::chrono::milliseconds look_for_servers = std::chrono::milliseconds(1000));
  ~DdsClusterServer();
  DdsClusterServer(const DdsClusterServer&) = delete;
  DdsClusterServer& operator=(const DdsClusterServer&) = delete;

  ServerCounters counters() const;
  // Why this server stopped serving, once it found an older server on the domain.
  std::optional<std::string> stepped_down() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgpip::transport
