#include "cgpip/transport/dds_cluster_server.hpp"

#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/control_service.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/detail/take_each.hpp"
#include "dds_entities.hpp"
#include "qos.hpp"
#include "server_presence.hpp"

namespace cgpip::transport {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTickEvery = std::chrono::milliseconds(200);
// How long a reply waits for the requesting client's reader to be discovered: the reply topic is
// volatile, so a reply written before that would be lost.
// Reader and writer of a client are discovered together, so this is a bound rarely reached.
constexpr auto kReplyMatchWait = std::chrono::seconds(1);
// How often a serving server looks for an older one on its domain.
constexpr auto kWatchServersEvery = std::chrono::milliseconds(250);

bool has_reader_of(dds_entity_t writer, const dds_guid_t& participant) {
  dds_instance_handle_t handles[64];
  const dds_return_t n = dds_get_matched_subscriptions(writer, handles, 64);
  for (dds_return_t i = 0; i < n && i < 64; ++i) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_subscription_data(writer, handles[i]);
    if (!e) continue;
    const bool same = std::memcmp(&e->participant_key, &participant, sizeof participant) == 0;
    dds_builtintopic_free_endpoint(e);
    if (same) return true;
  }
  return false;
}

// A reply may go to a client whose id is all there is to go on: a valid id, not cut short.
std::optional<std::string> reply_address(const char* client) {
  if (!client) return std::nullopt;
  const std::size_t n = strnlen(client, kMaxIdBytes + 1);
  if (n == 0 || n > kMaxIdBytes) return std::nullopt;
  return std::string(client, n);
}

}  // namespace

struct DdsClusterServer::Impl {
  Impl(dds_entity_t participant, Cluster& cluster, std::function<void(const std::string&)> log,
       std::chrono::milliseconds look);
  ~Impl();

  void follow_islands();
  void watch_servers();
  void serve_requests();
  void take_heartbeats();
  void take_controls(dds_entity_t reader, bool queries_only);
  // Runs one step of answering a request; a failure is counted and becomes the reply's error.
  bool attempt(const std::function<void()>& step, const std::string& sender, ControlReply& reply);
  void send(const ControlReply& reply, const std::optional<dds_guid_t>& client);
  void publish_jobs();
  void publish_assignments();
  void publish_job(const Cluster::RunningJob& job);
  void end_job(std::int64_t id);
  void say(const std::string& line) const { log ? log(line) : void(std::cerr << "cgpip: " << line << "\n"); }

  Cluster& cluster;
  const std::uint64_t epoch;  // the store's, in every message that names a job
  std::function<void(const std::string&)> log;
  dds_entity_t job_writer = 0, shard_writer = 0, assignment_writer = 0, reply_writer = 0;
  dds_entity_t island_reader = 0, request_reader = 0, query_reader = 0, island_waitset = 0, request_waitset = 0;
  detail::ServerPresence presence;
  std::unique_ptr<DdsSyncServer> sync;

  // What is published. Jobs are known to the requests thread only, islands to the islands thread only.
  struct Published {
    JobNotice notice;
    dds_instance_handle_t instance = 0;
    std::vector<dds_instance_handle_t> shards;
  };
  std::map<std::int64_t, Published> jobs;
  std::map<std::string, std::int64_t> assignments;
  std::map<dds_instance_handle_t, std::string> island_of;  // heartbeat instance -> island, to name a lost one
  std::optional<std::uint64_t> generation;

  std::atomic<std::uint64_t> controls_served{0}, controls_rejected{0}, heartbeats_rejected{0}, islands_lost{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> down{false};  // stepped down: serves and publishes nothing more
  mutable std::mutex down_mutex;
  std::optional<std::string> down_reason;
  // Two threads, so that a slow request (a large submit or result) or a large job's images never
  // hold up the heartbeats: islands would be taken for dead meanwhile.
  std::thread islands_thread, requests_thread;
};

DdsClusterServer::Impl::Impl(dds_entity_t participant, Cluster& c, std::function<void(const std::string&)> l,
                             std::chrono::milliseconds look)
    : cluster(c), epoch(c.store().epoch()), log(std::move(l)), presence(participant, c.store().file().string(), look) {
  const detail::Qos state = detail::state_qos();
  const detail::Qos heartbeat = detail::heartbeat_qos();
  const detail::Qos requests = detail::request_reply_qos(4);
  const detail::Qos replies = detail::request_reply_qos(4, DDS_SECS(10));
  job_writer = detail::writer(participant, &cgpip_msg_JobInfo_desc, kJobTopic, state.get());
  shard_writer = detail::writer(participant, &cgpip_msg_Shard_desc, kShardTopic, state.get());
  assignment_writer = detail::writer(participant, &cgpip_msg_Assignment_desc, kAssignmentTopic, state.get());
  island_reader = detail::reader(participant, &cgpip_msg_IslandStatus_desc, kIslandTopic, heartbeat.get());
  request_reader = detail::reader(participant, &cgpip_msg_ControlRequest_desc, kControlRequestTopic, requests.get());
  query_reader = detail::reader(participant, &cgpip_msg_ControlRequest_desc, kQueryRequestTopic, requests.get());
  reply_writer = detail::writer(participant, &cgpip_msg_ControlReply_desc, kControlReplyTopic, replies.get());
  island_waitset = detail::data_waitset(participant, {island_reader});
  request_waitset = detail::data_waitset(participant, {request_reader, query_reader});
  // A server that stepped down knows no job: syncs sent to it are refused, and islands sync with the other.
  sync = std::make_unique<DdsSyncServer>(
      participant, [this](std::int64_t job) { return down ? nullptr : cluster.find_coordinator(job); }, epoch);
  islands_thread = std::thread([this] { follow_islands(); });
  requests_thread = std::thread([this] { serve_requests(); });
}

DdsClusterServer::Impl::~Impl() {
  stop = true;
  islands_thread.join();
  requests_thread.join();
  sync.reset();
  // Deleting the writers disposes nothing (state_qos): islands keep their jobs while the server is away.
  for (const dds_entity_t e : {island_waitset, request_waitset, island_reader, request_reader, query_reader,
                               reply_writer, job_writer, shard_writer, assignment_writer})
    dds_delete(e);
}

void DdsClusterServer::Impl::watch_servers() {
  const std::optional<std::string> older = presence.older_rival();
  if (!older || down) return;
  {
    std::lock_guard lock(down_mutex);
    down_reason = "an older cgpip server serves this DDS domain (" + *older + "); this one stepped down";
  }
  down = true;
  say(*down_reason);
}

void DdsClusterServer::Impl::follow_islands() {
  auto last_tick = Clock::now() - kTickEvery;
  auto last_watch = Clock::now();
  while (!stop) {
    if (Clock::now() - last_watch >= kWatchServersEvery) {
      last_watch = Clock::now();
      try {
        watch_servers();
      } catch (const std::exception& e) {
        say(std::string("server: ") + e.what());
      }
    }
    if (down) {
      dds_waitset_wait(island_waitset, nullptr, 0, DDS_MSECS(200));
      continue;
    }
    try {
      take_heartbeats();
      if (Clock::now() - last_tick >= kTickEvery) {
        last_tick = Clock::now();
        cluster.tick();
      }
      publish_assignments();
    } catch (const std::exception& e) {
      // The store or DDS failed for a moment; the next round tries again.
      say(std::string("server: ") + e.what());
    }
    dds_waitset_wait(island_waitset, nullptr, 0, DDS_MSECS(200));
  }
}

void DdsClusterServer::Impl::serve_requests() {
  while (!stop) {
    if (down) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    try {
      take_controls(request_reader, false);
      take_controls(query_reader, true);
      publish_jobs();
    } catch (const std::exception& e) {
      say(std::string("server: ") + e.what());
    }
    dds_waitset_wait(request_waitset, nullptr, 0, DDS_MSECS(200));
  }
}

void DdsClusterServer::Impl::take_heartbeats() {
  detail::take_each<cgpip_msg_IslandStatus, 16>(
      island_reader, [&](const cgpip_msg_IslandStatus& m, const dds_sample_info_t& info) {
        if (info.valid_data) {
          try {
            IslandHeartbeat h = from_message(m);
            if (m.epoch != epoch) h.job = 0;  // a job of another database: what it reports means nothing here
            island_of[info.instance_handle] = h.island;
            cluster.report(h);
          } catch (const std::exception& e) {
            ++heartbeats_rejected;
            say("rejected a heartbeat from '" + claimed_id(m.island) + "': " + e.what());
          }
        }
        // No writer any more: the island's process ended, or missed its liveliness lease (killed).
        if (info.instance_state != DDS_IST_ALIVE) {
          const auto it = island_of.find(info.instance_handle);
          if (it != island_of.end()) {
            cluster.island_lost(it->second);
            island_of.erase(it);
          }
        }
      });
}

bool DdsClusterServer::Impl::attempt(const std::function<void()>& step, const std::string& sender,
                                     ControlReply& reply) {
  try {
    step();
    return true;
  } catch (const MessageError& e) {
    ++controls_rejected;
    say("rejected a control request from '" + sender + "': " + e.what());
    reply.ok = false;
    reply.error = std::string("rejected: ") + e.what();
  } catch (const std::exception& e) {
    // A valid request the cluster refuses (unknown job, job not running, ...).
    ++controls_served;
    reply.ok = false;
    reply.error = e.what();
  }
  return false;
}

// On the query topic only status and result are served: DDS Security's permissions may let a read-only
// user publish there, and nowhere else.
void DdsClusterServer::Impl::take_controls(dds_entity_t reader, bool queries_only) {
  for (;;) {
    bool received = false;
    std::optional<ControlRequest> request;
    std::optional<std::string> address;
    std::string sender;  // for logs, also once the sample is returned
    std::optional<dds_guid_t> client;
    ControlReply reply;
    detail::take_each<cgpip_msg_ControlRequest, 1>(
        reader, [&](const cgpip_msg_ControlRequest& m, const dds_sample_info_t& info) {
          if (!info.valid_data) return true;
          received = true;
          address = reply_address(m.client);
          sender = claimed_id(m.client);
          client = detail::participant_of_writer(reader, info.publication_handle);
          reply.client = address.value_or("");
          reply.seq = m.seq;
          attempt(
              [&] {
                request = from_message(m);
                if (queries_only && !is_query(request->command)) {
                  const std::string command(to_string(request->command));
                  request.reset();
                  throw MessageError(command + " is not a query: it is served on " + kControlRequestTopic + " only");
                }
              },
              sender, reply);
          // Served once the sample is returned, so that a submit's images are not held twice meanwhile.
          return false;
        });
    if (!received) return;
    if (request && attempt([&] { serve_control(cluster, *request, reply, [this](const std::string& l) { say(l); }); },
                           sender, reply))
      ++controls_served;
    if (address) send(reply, client);
  }
}

void DdsClusterServer::Impl::send(const ControlReply& reply, const std::optional<dds_guid_t>& client) {
  if (client) {
    const auto end = Clock::now() + kReplyMatchWait;
    while (!has_reader_of(reply_writer, *client) && Clock::now() < end && !stop)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  WireText text;
  cgpip_msg_ControlReply out;
  to_message(reply, text, out);
  const dds_return_t rc = dds_write(reply_writer, &out);
  if (rc != DDS_RETCODE_OK) say("cannot send the reply to '" + reply.client + "': " + dds_strretcode(rc));
}

void DdsClusterServer::Impl::publish_jobs() {
  const std::uint64_t now = cluster.generation();
  if (generation == now) return;
  std::set<std::int64_t> running;
  for (const Cluster::RunningJob& job : cluster.running_jobs()) {
    running.insert(job.id);
    if (!jobs.count(job.id)) publish_job(job);
  }
  for (auto it = jobs.begin(); it != jobs.end();) {
    const std::int64_t id = it->first;
    ++it;
    if (!running.count(id)) end_job(id);
  }
  generation = now;  // only now: a round that failed half-way is done again
}

// Compared every round rather than on a new generation: an island that joins idle, or leaves while
// idle, changes no job's islands, yet must hear of its assignment, or be forgotten.
void DdsClusterServer::Impl::publish_assignments() {
  const std::map<std::string, std::int64_t> current = cluster.assignments();
  for (const auto& [island, job] : current) {
    const auto it = assignments.find(island);
    if (it != assignments.end() && it->second == job) continue;
    WireText text;
    cgpip_msg_Assignment out;
    to_message(AssignmentNotice{island, job, epoch}, text, out);
    dds_write(assignment_writer, &out);
    assignments[island] = job;
  }
  for (auto it = assignments.begin(); it != assignments.end();) {
    if (current.count(it->first)) {
      ++it;
      continue;
    }
    // Gone (lost, or silent for too long): told to idle, then forgotten so late joiners never hear of it.
    WireText text;
    cgpip_msg_Assignment out;
    to_message(AssignmentNotice{it->first, 0, epoch}, text, out);
    dds_write(assignment_writer, &out);
    dds_dispose(assignment_writer, &out);
    dds_unregister_instance(assignment_writer, &out);
    ++islands_lost;
    it = assignments.erase(it);
  }
}

void DdsClusterServer::Impl::publish_job(const Cluster::RunningJob& job) {
  // Once per job: the images come from the store through the cluster, which guards it.
  const JobResult result = cluster.result(job.id, false);
  std::vector<EncodedShard> shards = cluster.shards(job.id);
  // Islands get the training images only; validation stays with the server.
  std::erase_if(shards, [](const EncodedShard& e) { return e.validation; });
  for (std::size_t i = 0; i < shards.size(); ++i) shards[i].index = static_cast<std::int64_t>(i);
  Published p;
  p.notice = {job.id, job.name, true, job.settings, result.dataset.kind, static_cast<std::uint32_t>(shards.size()),
              epoch};
  for (const EncodedShard& s : shards) {
    WireText text;
    cgpip_msg_Shard out;
    to_message(job.id, p.notice.training_shards, s, text, out, epoch);
    dds_instance_handle_t ih = 0;
    dds_register_instance(shard_writer, &ih, &out);
    const dds_return_t rc = dds_write(shard_writer, &out);
    if (rc != DDS_RETCODE_OK)
      say("job " + std::to_string(job.id) + ": cannot publish image " + s.name + ": " + dds_strretcode(rc));
    p.shards.push_back(ih);
  }
  WireText text;
  cgpip_msg_JobInfo out;
  to_message(p.notice, text, out);
  dds_register_instance(job_writer, &p.instance, &out);
  dds_write(job_writer, &out);
  jobs[job.id] = std::move(p);
}

void DdsClusterServer::Impl::end_job(std::int64_t id) {
  Published& p = jobs.at(id);
  p.notice.running = false;
  WireText text;
  cgpip_msg_JobInfo out;
  to_message(p.notice, text, out);
  dds_write(job_writer, &out);
  // Disposed and unregistered, the writer frees the job's images, and late joiners never get them.
  for (const dds_instance_handle_t ih : p.shards) {
    dds_dispose_ih(shard_writer, ih);
    dds_unregister_instance_ih(shard_writer, ih);
  }
  dds_dispose_ih(job_writer, p.instance);
  dds_unregister_instance_ih(job_writer, p.instance);
  jobs.erase(id);
}

DdsClusterServer::DdsClusterServer(dds_entity_t participant, Cluster& cluster,
                                   std::function<void(const std::string&)> log, std::chrono::milliseconds look)
    : impl_(std::make_unique<Impl>(participant, cluster, std::move(log), look)) {}

std::optional<std::string> DdsClusterServer::stepped_down() const {
  std::lock_guard lock(impl_->down_mutex);
  return impl_->down_reason;
}

DdsClusterServer::~DdsClusterServer() = default;

ServerCounters DdsClusterServer::counters() const {
  ServerCounters c;
  c.syncs_served = impl_->sync->served();
  c.syncs_rejected = impl_->sync->rejected();
  c.controls_served = impl_->controls_served;
  c.controls_rejected = impl_->controls_rejected;
  c.heartbeats_rejected = impl_->heartbeats_rejected;
  c.islands_lost = impl_->islands_lost;
  return c;
}

}  // namespace cgpip::transport
