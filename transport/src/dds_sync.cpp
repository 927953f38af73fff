#include "cgpip/transport/dds_sync.hpp"

#include <algorithm>
#include <cstring>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cgpip/transport/detail/take_each.hpp"
#include "cgpip/transport/messages.hpp"
#include "dds_entities.hpp"
#include "qos.hpp"

namespace cgpip::transport {

namespace {

using detail::checked;

// Reliable, and a few samples deep per island: a sync has at most one message in flight per island.
SyncEndpoint make_endpoint(dds_entity_t participant, bool server) {
  const dds_entity_t requests = detail::topic(participant, &cgpip_msg_SyncRequest_desc, kSyncRequestTopic);
  const dds_entity_t replies = detail::topic(participant, &cgpip_msg_SyncReply_desc, kSyncReplyTopic);
  const detail::Qos qos = detail::request_reply_qos();
  SyncEndpoint e;
  e.reader = checked(dds_create_reader(participant, server ? requests : replies, qos.get(), nullptr), "reader");
  e.writer = checked(dds_create_writer(participant, server ? replies : requests, qos.get(), nullptr), "writer");
  e.waitset = detail::data_waitset(participant, {e.reader});
  return e;
}

SyncReply unanswered() {
  SyncReply r;
  r.answered = false;
  return r;
}

void delete_endpoint(const SyncEndpoint& e) {
  dds_delete(e.waitset);
  dds_delete(e.reader);
  dds_delete(e.writer);
}

}  // namespace

DdsSyncChannel::DdsSyncChannel(dds_entity_t participant) : dds_(make_endpoint(participant, false)) {
  wake_ = checked(dds_create_guardcondition(participant), "guard condition");
  if (dds_waitset_attach(dds_.waitset, wake_, wake_) < 0) {
    dds_delete(wake_);
    delete_endpoint(dds_);
    throw std::runtime_error("DDS: cannot attach the sync channel's guard condition");
  }
  thread_ = std::thread([this] { read(); });
}

DdsSyncChannel::~DdsSyncChannel() {
  stop_ = true;
  dds_set_guardcondition(wake_, true);
  thread_.join();
  dds_delete(wake_);
  delete_endpoint(dds_);
}

bool DdsSyncChannel::matched() const { return detail::matched_both_ways(dds_.writer, dds_.reader); }

// Both directions, as far as this side can see: a reply sent before the server has found this reader
// would be lost.
bool DdsSyncChannel::wait_for_server(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!matched()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::optional<SyncReply> DdsSyncChannel::round_trip(const SyncRequest& request, std::int64_t job, std::uint64_t epoch,
                                                    std::chrono::steady_clock::time_point deadline) {
  const std::uint64_t seq = ++seq_;
  const Key key{epoch, job, request.island, seq};
  std::optional<SyncReply> slot;
  // Waiting before writing: the reply may come back before dds_write returns.
  std::unique_lock lock(mutex_);
  waiting_.emplace(key, &slot);
  struct Forget {
    std::unique_lock<std::mutex>& lock;
    std::map<Key, std::optional<SyncReply>*>& waiting;
    const Key& key;
    ~Forget() {  // on every way out, under the lock, before `slot` goes
      if (!lock.owns_lock()) lock.lock();
      waiting.erase(key);
    }
  } forget{lock, waiting_, key};
  lock.unlock();
  MessageText text;
  cgpip_msg_SyncRequest message;
  to_message(request, job, seq, text, message, epoch);
  const dds_return_t written = dds_write(dds_.writer, &message);
  lock.lock();
  if (written != DDS_RETCODE_OK) return std::nullopt;
  answered_.wait_until(lock, deadline, [&] { return slot.has_value(); });
  return slot;
}

void DdsSyncChannel::read() {
  while (!stop_) {
    try {
      const std::size_t taken = detail::take_each<cgpip_msg_SyncReply, 8>(
          dds_.reader, [&](const cgpip_msg_SyncReply& m, const dds_sample_info_t& info) {
            if (!info.valid_data) return;
            ++taken_;
            std::lock_guard lock(mutex_);
            // Most replies are for islands of other processes: a look-up on the plain fields, no parsing.
            const auto it = waiting_.find(reply_address(m));
            if (it == waiting_.end()) return;
            try {
              *it->second = from_message(m).reply;
              answered_.notify_all();
            } catch (const MessageError& e) {
              ++rejected_;
              std::cerr << "cgpip: rejected a sync reply: " << e.what() << "\n";
            }
          });
      if (taken == 0) dds_waitset_wait(dds_.waitset, nullptr, 0, DDS_SECS(1));
    } catch (const std::exception& e) {
      // A reply that cannot be handled is lost, not the reader: its island times out and syncs again.
      ++rejected_;
      std::cerr << "cgpip: sync reply reader: " << e.what() << "\n";
    }
  }
}

DdsSyncClient::DdsSyncClient(std::shared_ptr<DdsSyncChannel> channel, std::int64_t job,
                             std::chrono::milliseconds timeout, std::uint64_t epoch)
    : channel_(std::move(channel)), job_(job), timeout_(timeout), epoch_(epoch) {
  if (!channel_) throw std::invalid_argument("DdsSyncClient: no channel");
}

DdsSyncClient::DdsSyncClient(dds_entity_t participant, std::int64_t job, std::chrono::milliseconds timeout,
                             std::uint64_t epoch)
    : DdsSyncClient(std::make_shared<DdsSyncChannel>(participant), job, timeout, epoch) {}

SyncReply DdsSyncClient::sync(const SyncRequest& request) {
  std::lock_guard lock(mutex_);
  // With no server in sight, or after a sync that got no answer, the island should evolve rather than
  // wait: no wait at all, or a short one until the server answers again.
  if (!channel_->matched()) {
    away_ = true;
    ++timeouts_;
    return unanswered();
  }
  const auto deadline = std::chrono::steady_clock::now() + (away_ ? std::min(timeout_, kAwayTimeout) : timeout_);
  std::optional<SyncReply> answer = channel_->round_trip(request, job_, epoch_, deadline);
  away_ = !answer;
  if (!answer) {
    ++timeouts_;
    return unanswered();
  }
  return std::move(*answer);
}

DdsSyncServer::DdsSyncServer(dds_entity_t participant, std::function<Coordinator*(std::int64_t)> coordinator_of,
                             std::uint64_t epoch, std::size_t workers, PeerRule peers)
    : coordinator_of_(std::move(coordinator_of)), epoch_(epoch), dds_(make_endpoint(participant, true)), peers_(peers) {
  if (workers == 0) workers = std::max(1u, std::thread::hardware_concurrency());
  for (std::size_t k = 0; k < workers; ++k) workers_.emplace_back([this] { work(); });
  thread_ = std::thread([this] { serve(); });
}

DdsSyncServer::~DdsSyncServer() {
  {
    std::lock_guard lock(queue_mutex_);
    stop_ = true;
  }
  queued_.notify_all();
  taken_.notify_all();
  thread_.join();
  for (std::thread& t : workers_) t.join();
  delete_endpoint(dds_);
}

// Logged at most kLogBurst times per kLogWindow: a flood of bad requests must not become a flood of lines.
void DdsSyncServer::reject(const std::string& sender, const std::exception& e) {
  ++rejected_;
  std::lock_guard lock(log_mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - log_window_start_ >= kLogWindow) {
    if (log_suppressed_ > 0)
      std::cerr << "cgpip: " << log_suppressed_ << " more sync requests were rejected and not shown\n";
    log_window_start_ = now;
    log_lines_ = log_suppressed_ = 0;
  }
  if (log_lines_ >= kLogBurst) {
    ++log_suppressed_;
    return;
  }
  ++log_lines_;
  std::cerr << "cgpip: rejected a sync request from '" << sender << "': " << e.what() << "\n";
}

// The sender's participant GUID in hex, looked up once per writer. The map is bounded: writers come and go
// with island processes, and a flood of short-lived writers must not grow it.
std::string DdsSyncServer::peer_of(dds_instance_handle_t writer) {
  const auto it = peer_of_writer_.find(writer);
  if (it != peer_of_writer_.end()) return it->second;
  std::string key;
  if (const std::optional<dds_guid_t> guid = detail::participant_of_writer(dds_.reader, writer)) {
    static constexpr char kHex[] = "0123456789abcdef";
    for (const std::uint8_t b : guid->v) key += {kHex[b >> 4], kHex[b & 15]};
  } else {
    key = "writer-" + std::to_string(writer);  // already gone: its samples still count against it
  }
  if (peer_of_writer_.size() >= 4096) peer_of_writer_.clear();
  peer_of_writer_.emplace(writer, key);
  return key;
}

void DdsSyncServer::serve() {
  while (!stop_) {
    const std::size_t taken = detail::take_each<cgpip_msg_SyncRequest, 8>(
        dds_.reader, [&](const cgpip_msg_SyncRequest& m, const dds_sample_info_t& info) {
          if (!info.valid_data) return;
          try {
            ReceivedRequest r = from_message(m);
            if (r.epoch != epoch_)
              throw MessageError("job " + std::to_string(r.job) + " of another server's database (epoch " +
                                 std::to_string(r.epoch) + ", this server's is " + std::to_string(epoch_) + ")");
            std::string peer = peer_of(info.publication_handle);
            if (const auto why = peers_.refuse(peer, r.request.island, std::chrono::steady_clock::now()))
              throw MessageError("its sender (participant " + peer + ") " + *why);
            std::unique_lock lock(queue_mutex_);
            taken_.wait(lock, [&] { return stop_ || queue_.size() < kMaxQueued; });
            if (stop_) return;
            queue_.push_back({std::move(r), std::move(peer)});
            lock.unlock();
            queued_.notify_one();
          } catch (const std::exception& e) {
            // The sender's id as it claims it, cut to the longest a valid id can be.
            reject(m.island ? std::string(m.island, strnlen(m.island, kMaxIdBytes)) : "?", e);
          }
        });
    // Wakes on data, and every 50 ms to notice a stop.
    if (taken == 0) dds_waitset_wait(dds_.waitset, nullptr, 0, DDS_MSECS(50));
  }
}

void DdsSyncServer::work() {
  for (;;) {
    Queued q;
    {
      std::unique_lock lock(queue_mutex_);
      queued_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      q = std::move(queue_.front());
      queue_.pop_front();
    }
    taken_.notify_one();
    const ReceivedRequest& r = q.request;
    try {
      Coordinator* job = coordinator_of_(r.job);
      if (!job) throw MessageError("unknown job " + std::to_string(r.job));
      const SyncReply reply = job->sync(r.request);
      if (reply.refused_claim) peers_.strike(q.peer, std::chrono::steady_clock::now());
      MessageText text;
      cgpip_msg_SyncReply out;
      to_message(reply, r.job, r.request.island, r.seq, text, out, epoch_);
      dds_write(dds_.writer, &out);
      ++served_;
    } catch (const std::exception& e) {
      // Not only a malformed message: a well-formed one can still fail the job's checks, or the store can fail to
      // record a best (a full disk). Either way this worker goes on; the island got no reply, so it goes on with
      // its own best, and nothing was stored.
      reject(r.request.island, e);
    }
  }
}

}  // namespace cgpip::transport
