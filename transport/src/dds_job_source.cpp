#include "cgpip/transport/dds_job_source.hpp"

#include "cgpip/island/search_samples.hpp"

#include <atomic>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/detail/take_each.hpp"
#include "dds_entities.hpp"
#include "message_checks.hpp"
#include "qos.hpp"

namespace cgpip::transport {

namespace {

using Clock = std::chrono::steady_clock;
// The images of the running jobs as they came (PNG), kept until each job ends so that a job can be decoded
// again when an island here is assigned to it again.
constexpr std::size_t kMaxHeldShardBytes = std::size_t{1} << 30;
// Decoded images of the jobs this process's islands are assigned to, all together.
constexpr std::uint64_t kMaxProcessPixels = 4 * kMaxJobPixels;

}  // namespace

struct DdsJobSource::Impl {
  Impl(dds_entity_t participant, std::chrono::milliseconds sync_timeout, std::function<void(const std::string&)> log,
       std::chrono::seconds shard_expiry);
  ~Impl();

  void run();
  void take_jobs();
  void take_shards();
  void take_assignments();
  void complete(std::int64_t job);
  void end(std::int64_t job);
  void expire();
  bool assigned_here(std::int64_t job);
  // Whether a message of `epoch` is of the server's database this process follows. The first epoch seen is
  // followed; another one means a server on another database took over (job ids start again at 1 there),
  // so everything known of the old one is dropped and the new one is followed.
  void follow(std::uint64_t epoch);
  void reject(const std::string& what, const char* sender, const MessageError& e) {
    ++rejected;
    say("rejected " + what + " from '" + claimed_id(sender) + "': " + e.what());
  }
  void say(const std::string& line) const { log ? log(line) : void(std::cerr << "cgpip: " << line << "\n"); }

  dds_entity_t participant;
  std::chrono::milliseconds sync_timeout;
  std::function<void(const std::string&)> log;
  dds_entity_t job_reader = 0, shard_reader = 0, assignment_reader = 0, heartbeat_writer = 0, waitset = 0;

  // A job as it arrives, known to the reader thread only: its notice and its images until all are here.
  struct Arriving {
    std::optional<JobNotice> notice;
    std::map<std::uint32_t, EncodedShard> shards;
    std::size_t bytes = 0;  // of `shards`
    Clock::time_point first_seen = Clock::now();
    bool done = false;  // ended or broken: further shards are ignored
  };
  std::map<std::int64_t, Arriving> arriving;
  std::size_t held_bytes = 0;                     // of all arriving shards
  std::optional<std::uint64_t> epoch;             // of the server's database followed
  std::map<std::int64_t, std::uint64_t> decoded;  // pixels of each job in `ready`; the reader thread's copy
  void drop_shards(Arriving& a) {
    held_bytes -= a.bytes;
    a.bytes = 0;
    a.shards.clear();
  }

  // What the islands read, under `mutex`: kept small so that still_assigned, called by every island
  // every generation, costs a lookup.
  std::mutex mutex;
  std::map<std::string, std::int64_t> assignments;
  std::map<std::int64_t, JobBrief> ready;  // running jobs whose images are decoded
  std::set<std::int64_t> ended;

  std::mutex clients_mutex;
  std::shared_ptr<DdsSyncChannel> channel;  // the process's one reply reader, for all its islands
  // Per island, job and epoch; never dropped while this process runs, since islands hold on to them. Each is
  // a few counters: the DDS entities are the channel's.
  std::map<std::tuple<std::string, std::int64_t, std::uint64_t>, std::unique_ptr<DdsSyncClient>> clients;

  std::chrono::seconds shard_expiry;
  std::atomic<std::uint64_t> rejected{0}, jobs_decoded{0}, epochs_followed{0}, images_expired{0};
  std::atomic<std::uint64_t> current_epoch{0};  // `epoch`, for the islands' threads
  std::atomic<bool> stop{false};
  std::thread thread;
};

DdsJobSource::Impl::Impl(dds_entity_t p, std::chrono::milliseconds timeout, std::function<void(const std::string&)> l,
                         std::chrono::seconds expiry)
    : participant(p), sync_timeout(timeout), log(std::move(l)), shard_expiry(expiry) {
  const detail::Qos state = detail::state_qos();
  const detail::Qos heartbeat = detail::heartbeat_qos();
  job_reader = detail::reader(p, &cgpip_msg_JobInfo_desc, kJobTopic, state.get());
  shard_reader = detail::reader(p, &cgpip_msg_Shard_desc, kShardTopic, state.get());
  assignment_reader = detail::reader(p, &cgpip_msg_Assignment_desc, kAssignmentTopic, state.get());
  heartbeat_writer = detail::writer(p, &cgpip_msg_IslandStatus_desc, kIslandTopic, heartbeat.get());
  waitset = detail::data_waitset(p, {job_reader, shard_reader, assignment_reader});
  thread = std::thread([this] { run(); });
}

DdsJobSource::Impl::~Impl() {
  stop = true;
  thread.join();
  clients.clear();
  channel.reset();
  for (const dds_entity_t e : {waitset, job_reader, shard_reader, assignment_reader, heartbeat_writer}) dds_delete(e);
}

void DdsJobSource::Impl::run() {
  while (!stop) {
    // The islands of this process depend on this thread: whatever a message makes it throw (a decoder's
    // exception, memory for an image) is counted and logged, and the thread goes on with the next.
    for (void (Impl::*step)() : {&Impl::take_jobs, &Impl::take_shards, &Impl::take_assignments, &Impl::expire}) {
      try {
        (this->*step)();
      } catch (const std::exception& e) {
        ++rejected;
        say(std::string("dropped a message: ") + e.what());
      }
    }
    // Wakes on data, and every 100 ms to notice a stop.
    dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(100));
  }
}

void DdsJobSource::Impl::expire() {
  const auto now = Clock::now();
  for (auto it = arriving.begin(); it != arriving.end();) {
    Arriving& a = it->second;
    if (!a.notice && !a.done && now - a.first_seen > shard_expiry) {
      say("job " + std::to_string(it->first) + ": images without a job for " + std::to_string(shard_expiry.count()) +
          " s, dropped");
      ++images_expired;
      drop_shards(a);
      it = arriving.erase(it);
    } else {
      ++it;
    }
  }
}

void DdsJobSource::Impl::follow(std::uint64_t e) {
  if (epoch == e) return;
  if (epoch) {
    say("a server of another database took over (epoch " + std::to_string(e) + ", was " + std::to_string(*epoch) +
        "): dropping its " + std::to_string(arriving.size()) + " jobs");
    for (auto& [id, a] : arriving) drop_shards(a);
    arriving.clear();
    decoded.clear();
    std::lock_guard lock(mutex);
    assignments.clear();
    ready.clear();
    ended.clear();
  }
  epoch = e;
  current_epoch = e;
  ++epochs_followed;
}

bool DdsJobSource::Impl::assigned_here(std::int64_t job) {
  std::lock_guard lock(mutex);
  for (const auto& [island, assigned] : assignments)
    if (assigned == job) return true;
  return false;
}

void DdsJobSource::Impl::take_jobs() {
  detail::take_each<cgpip_msg_JobInfo, 8>(job_reader, [&](const cgpip_msg_JobInfo& m, const dds_sample_info_t& info) {
    if (info.valid_data) {
      try {
        JobNotice notice = from_message(m);
        follow(notice.epoch);
        const std::int64_t id = notice.job;
        if (!notice.running) {
          end(id);
        } else if (!arriving[id].notice) {
          arriving[id].notice = std::move(notice);
          complete(id);
        }
      } catch (const MessageError& e) {
        reject("a job", m.name, e);
      }
    } else if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED && m.job > 0 && epoch == m.epoch) {
      end(m.job);  // the key (epoch and job) is all a disposal carries
    }
    // NOT_ALIVE_NO_WRITERS: the server is away; its jobs go on until a server says otherwise.
  });
}

void DdsJobSource::Impl::take_shards() {
  detail::take_each<cgpip_msg_Shard, 4>(shard_reader, [&](const cgpip_msg_Shard& m, const dds_sample_info_t& info) {
    if (!info.valid_data) return;  // a disposal: the job's end comes with its notice
    try {
      ShardNotice s = from_message(m);
      follow(s.epoch);
      Arriving& a = arriving[s.job];
      if (a.done) return;
      if (a.notice && s.count != a.notice->training_shards)
        throw MessageError("count: " + std::to_string(s.count) + ", the job has " +
                           std::to_string(a.notice->training_shards));
      const auto index = static_cast<std::uint32_t>(s.shard.index);
      const std::size_t bytes = s.shard.image_png.size() + s.shard.target_png.size() + s.shard.planes.size();
      const auto old = a.shards.find(index);
      const std::size_t replaced =
          old == a.shards.end()
              ? 0
              : old->second.image_png.size() + old->second.target_png.size() + old->second.planes.size();
      if (held_bytes - replaced + bytes > kMaxHeldShardBytes)
        throw MessageError("this process already holds " + std::to_string(held_bytes) +
                           " bytes of images not yet decoded, the most it keeps");
      held_bytes = held_bytes - replaced + bytes;
      a.bytes = a.bytes - replaced + bytes;
      a.shards[index] = std::move(s.shard);
      complete(s.job);
    } catch (const MessageError& e) {
      reject("an image", m.data.name, e);
    }
  });
}

void DdsJobSource::Impl::take_assignments() {
  std::set<std::int64_t> jobs;
  detail::take_each<cgpip_msg_Assignment, 16>(
      assignment_reader, [&](const cgpip_msg_Assignment& m, const dds_sample_info_t& info) {
        try {
          if (info.valid_data) {
            const AssignmentNotice a = from_message(m);
            follow(a.epoch);
            std::lock_guard lock(mutex);
            assignments[a.island] = a.job;
            if (a.job) jobs.insert(a.job);
          } else if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED && epoch == m.epoch) {
            // The server forgot the island: idle. Without a writer (server away) the island keeps its job.
            const std::string island = detail::id_of(m.island, "island");
            std::lock_guard lock(mutex);
            assignments.erase(island);
          }
        } catch (const MessageError& e) {
          reject("an assignment", m.island, e);
        }
      });
  // A job is decoded once an island here is assigned to it, not before, and its decoded images are let go
  // when no island here is assigned to it any more (islands still on it keep them until they leave): an
  // island process holds the decoded images of its own jobs only.
  for (auto it = decoded.begin(); it != decoded.end();) {
    if (assigned_here(it->first)) {
      ++it;
      continue;
    }
    std::lock_guard lock(mutex);
    ready.erase(it->first);
    it = decoded.erase(it);
  }
  for (const std::int64_t job : jobs) complete(job);
}

// Decodes a job's images once all of them are here and an island of this process is assigned to it, once
// for every island of this process.
void DdsJobSource::Impl::complete(std::int64_t id) {
  const auto found = arriving.find(id);
  if (found == arriving.end()) return;
  Arriving& a = found->second;
  if (a.done || !a.notice || a.shards.size() < a.notice->training_shards || decoded.count(id) || !assigned_here(id))
    return;
  const JobNotice& notice = *a.notice;
  // A broken job is never assigned here; its islands stay idle rather than evolve on wrong images.
  const auto broken = [&](const std::exception& e) {
    ++rejected;
    say("job " + std::to_string(id) + ": " + e.what());
    a.done = true;
    drop_shards(a);
  };
  std::uint64_t pixels = 0;
  try {
    // From the PNG headers, before a pixel is decoded.
    for (const auto& [index, shard] : a.shards) pixels += shard_pixels(shard, "images[" + std::to_string(index) + "]");
    check_job_pixels(pixels, "images");
  } catch (const std::exception& e) {
    return broken(e);
  }
  std::uint64_t held = 0;
  for (const auto& [job, n] : decoded) held += n;
  if (held + pixels > kMaxProcessPixels) {
    // Not broken: it is decoded once islands here leave another job and are assigned to it again.
    ++rejected;
    say("job " + std::to_string(id) + ": not decoded, its " + std::to_string(pixels) + " pixels and the " +
        std::to_string(held) + " this process holds already are more than it keeps (" +
        std::to_string(kMaxProcessPixels) + ")");
    return;
  }
  auto training = std::make_shared<std::vector<Sample>>();
  try {
    for (const auto& [index, shard] : a.shards) {
      if (index >= notice.training_shards)
        throw MessageError("index " + std::to_string(index) + " is beyond the job's images");
      training->push_back(decode_shard(shard, notice.kind, "images[" + std::to_string(index) + "]"));
    }
  } catch (const std::exception& e) {
    return broken(e);
  }
  JobBrief brief;
  brief.id = id;
  brief.fitness = notice.settings.fitness;
  brief.graph_length = notice.settings.graph_length;
  brief.sync_interval = notice.settings.sync_interval;
  brief.seed = notice.settings.seed;
  brief.search = notice.settings.search;
  // The server makes the same set from the same images to check claims on (cluster.cpp).
  brief.training = std::make_shared<const std::vector<Sample>>(
      search_samples(*training, notice.settings.search, notice.settings.seed).evolution);
  std::lock_guard lock(mutex);
  if (!ended.count(id)) {
    ready[id] = std::move(brief);
    decoded[id] = pixels;
    ++jobs_decoded;
  }
}

// Islands still on the job keep its images through their JobBrief until they leave it.
void DdsJobSource::Impl::end(std::int64_t id) {
  Arriving& a = arriving[id];
  a.done = true;
  a.notice.reset();
  drop_shards(a);
  std::lock_guard lock(mutex);
  ended.insert(id);
  ready.erase(id);
  decoded.erase(id);
}

DdsJobSource::DdsJobSource(dds_entity_t participant, std::chrono::milliseconds sync_timeout,
                           std::function<void(const std::string&)> log, std::chrono::seconds shard_expiry)
    : impl_(std::make_unique<Impl>(participant, sync_timeout, std::move(log), shard_expiry)) {}

DdsJobSource::~DdsJobSource() = default;

void DdsJobSource::report(const IslandHeartbeat& heartbeat) {
  WireText text;
  cgpip_msg_IslandStatus out;
  to_message(heartbeat, text, out, impl_->current_epoch);
  dds_write(impl_->heartbeat_writer, &out);
}

std::optional<JobBrief> DdsJobSource::assigned(const std::string& island) {
  std::lock_guard lock(impl_->mutex);
  const auto a = impl_->assignments.find(island);
  if (a == impl_->assignments.end() || a->second == 0) return std::nullopt;
  const auto job = impl_->ready.find(a->second);
  if (job == impl_->ready.end()) return std::nullopt;
  return job->second;
}

bool DdsJobSource::still_assigned(const std::string& island, std::int64_t job) {
  std::lock_guard lock(impl_->mutex);
  const auto a = impl_->assignments.find(island);
  return a != impl_->assignments.end() && a->second == job && !impl_->ended.count(job);
}

Coordinator& DdsJobSource::coordinator(const std::string& island, std::int64_t job) {
  std::lock_guard lock(impl_->clients_mutex);
  const std::uint64_t epoch = impl_->current_epoch;
  auto& client = impl_->clients[{island, job, epoch}];
  if (!client) {
    if (!impl_->channel) impl_->channel = std::make_shared<DdsSyncChannel>(impl_->participant);
    client = std::make_unique<DdsSyncClient>(impl_->channel, job, impl_->sync_timeout, epoch);
    // A new client is not yet matched with the server, and its first sync (which gives a late island
    // the job's best) would be skipped; discovery on a live network takes milliseconds.
    client->wait_for_server(std::chrono::seconds(1));
  }
  return *client;
}

bool DdsJobSource::server_matched() const {
  dds_subscription_matched_status_t status{};
  return dds_get_subscription_matched_status(impl_->job_reader, &status) == DDS_RETCODE_OK && status.current_count > 0;
}

JobSourceCounters DdsJobSource::counters() const {
  JobSourceCounters c;
  c.messages_rejected = impl_->rejected;
  c.jobs_decoded = impl_->jobs_decoded;
  c.epochs_followed = impl_->epochs_followed;
  c.images_expired = impl_->images_expired;
  std::lock_guard lock(impl_->clients_mutex);
  for (const auto& [key, client] : impl_->clients) c.sync_timeouts += client->timeouts();
  return c;
}

}  // namespace cgpip::transport
