#pragma once
// The thesis' sync over Cyclone DDS. DdsSyncClient is a Coordinator for islands in another process: it
// publishes each SyncRequest and waits for the server's matching reply, through the one DdsSyncChannel of its
// process. DdsSyncServer takes requests, validates them, hands them to the job's coordinator and publishes the
// replies. The island code is the same as with a local coordinator: only this edge knows DDS.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>

#include "cgpip/island/coordinator.hpp"
#include "cgpip/server/peer_limit.hpp"
#include "cgpip/transport/messages.hpp"

namespace cgpip::transport {

inline constexpr const char* kSyncRequestTopic = "cgpip_sync_request";
inline constexpr const char* kSyncReplyTopic = "cgpip_sync_reply";

// One side of the sync: a reader of one topic, a writer of the other, and a waitset that wakes on data.
struct SyncEndpoint {
  dds_entity_t reader = 0, writer = 0, waitset = 0;
};

// The sync's DDS entities of one process: one writer of requests and one reader of replies, shared by all the
// sync clients (islands and jobs) of the process. Every reply to any island of the cluster reaches every reply
// reader, so with a reader per client a process of n islands read each reply n times, and its cost grew with
// n times the cluster's sync rate. Here one thread takes each reply once, skips those for other processes on
// their plain fields (`reply_address`), and hands the rest to the client waiting for it.
class DdsSyncChannel {
 public:
  explicit DdsSyncChannel(dds_entity_t participant);
  ~DdsSyncChannel();
  DdsSyncChannel(const DdsSyncChannel&) = delete;
  DdsSyncChannel& operator=(const DdsSyncChannel&) = delete;

  // Whether a server's request reader and reply writer are both matched.
  bool matched() const;
  // Blocks until matched(), or the timeout passes; returns matched().
  bool wait_for_server(std::chrono::milliseconds timeout) const;
  // Writes `request` for `job` of database `epoch` and waits for its reply until `deadline`; nullopt: none came.
  std::optional<SyncReply> round_trip(const SyncRequest& request, std::int64_t job, std::uint64_t epoch,
                                      std::chrono::steady_clock::time_point deadline);

  std::uint64_t replies_taken() const { return taken_; }  // every island's, each once
  std::uint64_t rejected_replies() const { return rejected_; }

 private:
  using Key = ReplyAddress;
  void read();

  SyncEndpoint dds_;
  dds_entity_t wake_ = 0;  // a guard condition in the waitset: the destructor's way to stop read()
  std::mutex mutex_;
  std::condition_variable answered_;
  std::map<Key, std::optional<SyncReply>*> waiting_;  // the round trips in flight, each with its own slot
  std::atomic<std::uint64_t> seq_{0}, taken_{0}, rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class DdsSyncClient : public Coordinator {
 public:
  // Islands that use this client sync with job `job` through `channel`. A sync that gets no reply within
  // `timeout` (a dead or restarting server) returns "go on": the island keeps evolving and offers its best
  // again at its next sync, which then waits at most kAwayTimeout; with no server discovered at all, a sync
  // returns at once. `epoch`: of the server's database the job belongs to; replies of another epoch are not
  // this job's.
  DdsSyncClient(std::shared_ptr<DdsSyncChannel> channel, std::int64_t job, std::chrono::milliseconds timeout,
                std::uint64_t epoch = 0);
  // A client with a channel of its own, for a process with a single island.
  DdsSyncClient(dds_entity_t participant, std::int64_t job, std::chrono::milliseconds timeout, std::uint64_t epoch = 0);

  SyncReply sync(const SyncRequest& request) override;

  std::uint64_t timeouts() const { return timeouts_; }
  std::uint64_t rejected_replies() const { return channel_->rejected_replies(); }
  // Blocks until a server's reader is matched, or the timeout passes; returns whether one is.
  bool wait_for_server(std::chrono::milliseconds timeout) const { return channel_->wait_for_server(timeout); }

 private:
  std::shared_ptr<DdsSyncChannel> channel_;
  std::int64_t job_;
  std::chrono::milliseconds timeout_;
  std::uint64_t epoch_;
  std::mutex mutex_;   // one round trip at a time per client: an island syncs in turn
  bool away_ = false;  // the last sync got no answer
  static constexpr std::chrono::milliseconds kAwayTimeout{500};
  std::atomic<std::uint64_t> timeouts_{0};
};

// One thread takes and checks requests; `workers` threads (0: one per hardware thread) hand them to their jobs'
// coordinators and reply, so that claims of many islands are verified at once (job_coordinator.hpp). Each island
// has at most one sync in flight, so an island's syncs are still served in its order. At most kMaxQueued checked
// requests wait for a worker; beyond that the reader waits, and DDS keeps or drops what arrives meanwhile.
// Each sender (the DDS participant that wrote the request, not the island id it claims) is held to `peers`
// (peer_limit.hpp): a bounded number of island ids and requests, and a pause after false claims.
class DdsSyncServer {
 public:
  // `coordinator_of(job)` gives the job's coordinator, or null for an unknown job; it is called from the
  // workers. `epoch`: of the server's database; a request of another epoch names a job of another database, and
  // is refused.
  DdsSyncServer(dds_entity_t participant, std::function<Coordinator*(std::int64_t job)> coordinator_of,
                std::uint64_t epoch = 0, std::size_t workers = 0, PeerRule peers = {});
  static constexpr std::size_t kMaxQueued = 1024;
  ~DdsSyncServer();

  std::uint64_t served() const { return served_; }
  // Malformed or forged requests, and requests for unknown jobs: counted, logged, never applied.
  std::uint64_t rejected() const { return rejected_; }
  // Of those, requests refused for their sender (peer_limit.hpp) without reaching a coordinator.
  std::uint64_t refused_senders() const { return peers_.refused(); }

 private:
  struct Queued {
    ReceivedRequest request;
    std::string peer;
  };
  void serve();
  void work();
  void reject(const std::string& sender, const std::exception& e);
  std::string peer_of(dds_instance_handle_t writer);

  std::function<Coordinator*(std::int64_t)> coordinator_of_;
  std::uint64_t epoch_;
  SyncEndpoint dds_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> served_{0}, rejected_{0};
  std::mutex queue_mutex_;
  std::condition_variable queued_, taken_;
  std::deque<Queued> queue_;
  PeerLimit peers_;
  std::map<dds_instance_handle_t, std::string> peer_of_writer_;  // the reader thread's only
  static constexpr std::uint64_t kLogBurst = 20;
  static constexpr std::chrono::seconds kLogWindow{10};
  std::mutex log_mutex_;
  std::chrono::steady_clock::time_point log_window_start_{};
  std::uint64_t log_lines_ = 0, log_suppressed_ = 0;
  std::thread thread_;
  std::vector<std::thread> workers_;
};

}  // namespace cgpip::transport
