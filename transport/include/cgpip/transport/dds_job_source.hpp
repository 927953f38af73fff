#pragma once
// `cgpip island` on the network: a JobSource fed by a remote server over Cyclone DDS. It reads the
// published jobs, assignments and training shards (decoding each job's images once per process, for all
// its islands), publishes the islands' heartbeats, and syncs through DdsSyncClient. While the server is
// away the islands keep their job and evolve on; when it is back they resync.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <dds/dds.h>

#include "cgpip/island/job_source.hpp"

namespace cgpip::transport {

struct JobSourceCounters {
  std::uint64_t messages_rejected = 0;  // malformed jobs, shards or assignments: logged and dropped
  std::uint64_t sync_timeouts = 0;
  std::uint64_t jobs_decoded = 0;     // each time a job's images were decoded for islands assigned to it here
  std::uint64_t epochs_followed = 0;  // servers' databases followed: more than 1 after a server of another took over
  std::uint64_t images_expired = 0;   // jobs whose images came without a job notice, dropped after shard_expiry
};

class DdsJobSource : public JobSource {
 public:
  // `sync_timeout`: how long a sync waits for the server before the island goes on without it. `shard_expiry`:
  // how long images of a job whose notice never came (a server that died mid-publish, or a forger) are kept.
  DdsJobSource(dds_entity_t participant, std::chrono::milliseconds sync_timeout = std::chrono::seconds(2),
               std::function<void(const std::string&)> log = {},
               std::chrono::seconds shard_expiry = std::chrono::seconds(60));
  ~DdsJobSource() override;

  void report(const IslandHeartbeat& heartbeat) override;
  std::optional<JobBrief> assigned(const std::string& island) override;
  bool still_assigned(const std::string& island, std::int64_t job) override;
  Coordinator& coordinator(const std::string& island, std::int64_t job) override;

  JobSourceCounters counters() const;
  // Whether a server's job announcements reach this process now (a matched writer of the jobs topic).
  bool server_matched() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgpip::transport
