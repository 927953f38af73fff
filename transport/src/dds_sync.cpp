#include "cgpip/transport/dds_sync.hpp"

#include <cstring>
#include <iostream>
#include <stdexcept>

#include "cgpip/transport/messages.hpp"

namespace cgpip::transport {

namespace {

dds_entity_t checked(dds_entity_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("DDS: cannot create the ") + what + ": " + dds_strretcode(e));
  return e;
}

// A waitset that wakes when `reader` has data, so a reply or request is handled as soon as it arrives.
dds_entity_t data_waitset(dds_entity_t participant, dds_entity_t reader) {
  const dds_entity_t ws = checked(dds_create_waitset(participant), "waitset");
  const dds_entity_t cond = checked(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition");
  if (dds_waitset_attach(ws, cond, reader) < 0) throw std::runtime_error("DDS: cannot attach the read condition");
  return ws;
}

dds_qos_t* reliable_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 4);
  return q;
}

// Reliable, and a few samples deep per island: a sync has at most one message in flight per island.
SyncEndpoint make_endpoint(dds_entity_t participant, bool server) {
  const dds_entity_t requests =
      checked(dds_create_topic(participant, &cgpip_msg_SyncRequest_desc, kSyncRequestTopic, nullptr, nullptr), "request topic");
  const dds_entity_t replies =
      checked(dds_create_topic(participant, &cgpip_msg_SyncReply_desc, kSyncReplyTopic, nullptr, nullptr), "reply topic");
  dds_qos_t* qos = reliable_qos();
  SyncEndpoint e;
  e.reader = checked(dds_create_reader(participant, server ? requests : replies, qos, nullptr), "reader");
  e.writer = checked(dds_create_writer(participant, server ? replies : requests, qos, nullptr), "writer");
  dds_delete_qos(qos);
  e.waitset = data_waitset(participant, e.reader);
  return e;
}

void delete_endpoint(const SyncEndpoint& e) {
  dds_delete(e.waitset);
  dds_delete(e.reader);
  dds_delete(e.writer);
}

}  // namespace

DdsSyncClient::DdsSyncClient(dds_entity_t participant, std::int64_t job, std::chrono::milliseconds timeout)
    : job_(job), timeout_(timeout), dds_(make_endpoint(participant, false)) {}

DdsSyncClient::~DdsSyncClient() { delete_endpoint(dds_); }

bool DdsSyncClient::wait_for_server(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  dds_publication_matched_status_t status{};
  do {
    dds_get_publication_matched_status(dds_.writer, &status);
    if (status.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < end);
  return false;
}

SyncReply DdsSyncClient::sync(const SyncRequest& request) {
  std::lock_guard lock(mutex_);
  const std::uint64_t seq = ++seq_;
  MessageText text;
  cgpip_msg_SyncRequest message;
  to_message(request, job_, seq, text, message);
  if (dds_write(dds_.writer, &message) != DDS_RETCODE_OK) {
    ++timeouts_;
    return {};
  }
  const auto end = std::chrono::steady_clock::now() + timeout_;
  while (std::chrono::steady_clock::now() < end) {
    void* samples[4] = {};
    dds_sample_info_t infos[4];
    const dds_return_t n = dds_take(dds_.reader, samples, infos, 4, 4);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const cgpip_msg_SyncReply*>(samples[i]);
      try {
        ReceivedReply r = from_message(m);
        if (r.job == job_ && r.island == request.island && r.seq == seq) {
          dds_return_loan(dds_.reader, samples, n);
          return std::move(r.reply);
        }
      } catch (const MessageError& e) {
        ++rejected_;
        std::cerr << "cgpip: rejected a sync reply: " << e.what() << "\n";
      }
    }
    if (n > 0) dds_return_loan(dds_.reader, samples, n);
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(end - std::chrono::steady_clock::now());
    if (n <= 0 && left.count() > 0) dds_waitset_wait(dds_.waitset, nullptr, 0, left.count());
  }
  ++timeouts_;
  return {};
}

DdsSyncServer::DdsSyncServer(dds_entity_t participant, std::function<Coordinator*(std::int64_t)> coordinator_of)
    : coordinator_of_(std::move(coordinator_of)), dds_(make_endpoint(participant, true)) {
  thread_ = std::thread([this] { serve(); });
}

DdsSyncServer::~DdsSyncServer() {
  stop_ = true;
  thread_.join();
  delete_endpoint(dds_);
}

void DdsSyncServer::serve() {
  while (!stop_) {
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(dds_.reader, samples, infos, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const cgpip_msg_SyncRequest*>(samples[i]);
      try {
        const ReceivedRequest r = from_message(m);
        Coordinator* job = coordinator_of_(r.job);
        if (!job) throw MessageError("unknown job " + std::to_string(r.job));
        const SyncReply reply = job->sync(r.request);
        MessageText text;
        cgpip_msg_SyncReply out;
        to_message(reply, r.job, r.request.island, r.seq, text, out);
        dds_write(dds_.writer, &out);
        ++served_;
      } catch (const MessageError& e) {
        ++rejected_;
        // The sender's id as it claims it, cut to the longest a valid id can be.
        const std::string sender = m.island ? std::string(m.island, strnlen(m.island, kMaxIdBytes)) : "?";
        std::cerr << "cgpip: rejected a sync request from '" << sender << "': " << e.what() << "\n";
      }
    }
    if (n > 0) dds_return_loan(dds_.reader, samples, n);
    // Wakes on data, and every 50 ms to notice a stop.
    if (n <= 0) dds_waitset_wait(dds_.waitset, nullptr, 0, DDS_MSECS(50));
  }
}

}  // namespace cgpip::transport
