#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "cgpip/transport/dds_job_source.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "dds_cluster_fixture.hpp"

using namespace cgpip;
using namespace cgpip::test;
using namespace cgpip::transport;

namespace {

// Writes raw messages of one topic, as anyone on the domain could.
class Forger {
 public:
  Forger(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* topic, bool with_lease = false) {
    const dds_entity_t t = dds_create_topic(participant, type, topic, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    // The server's heartbeat reader asks for a short lease; a writer offering none would not match.
    if (with_lease) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(1000));
    writer_ = dds_create_writer(participant, t, q, nullptr);
    dds_delete_qos(q);
  }
  bool matched() const {
    return eventually([&] {
      dds_publication_matched_status_t s{};
      dds_get_publication_matched_status(writer_, &s);
      return s.current_count > 0;
    });
  }
  template <typename Message>
  void send(const Message& m) const {
    REQUIRE(dds_write(writer_, &m) == DDS_RETCODE_OK);
  }

 private:
  dds_entity_t writer_ = 0;
};

// A writer as a server's: transient-local, so a reader that joins later still gets what it wrote; KEEP_ALL
// keeps every sample of an instance for it, KEEP_LAST 1 only the latest.
dds_entity_t server_writer(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* topic,
                           bool keep_all = true) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, keep_all ? 0 : 1);
  const dds_entity_t w =
      dds_create_writer(participant, dds_create_topic(participant, type, topic, nullptr, nullptr), q, nullptr);
  dds_delete_qos(q);
  return w;
}

}  // namespace

TEST_CASE("the cluster server counts forged messages, answers none wrongly and changes no job") {
  const dds_domainid_t id = 42;
  DdsDomain dds(id);
  ClusterServer server(dds.participant(id));
  const std::int64_t job = server.cluster.submit("real", small_job(0), small_dataset());
  const dds_entity_t forger = dds.participant(id);
  Forger controls(forger, &cgpip_msg_ControlRequest_desc, kControlRequestTopic);
  Forger heartbeats(forger, &cgpip_msg_IslandStatus_desc, kIslandTopic, true);
  Forger syncs(forger, &cgpip_msg_SyncRequest_desc, kSyncRequestTopic);
  // Rejected requests are answered too, so a client learns why.
  const dds_entity_t replies = dds_create_reader(
      forger, dds_create_topic(forger, &cgpip_msg_ControlReply_desc, kControlReplyTopic, nullptr, nullptr), nullptr,
      nullptr);
  REQUIRE(controls.matched());
  REQUIRE(heartbeats.matched());
  REQUIRE(syncs.matched());
  WireText text;

  // Control requests, each from its own client id so none replaces another in the reader.
  ControlRequest submit = submit_request("forged", small_job(), small_dataset(), std::nullopt);
  cgpip_msg_ControlRequest m;
  submit.client = "f-version";
  to_message(submit, text, m);
  m.version = kProtocolVersion + 1;
  controls.send(m);
  submit.client = "f-png";
  submit.shards[1].image_png.resize(60);
  to_message(submit, text, m);
  controls.send(m);
  submit = submit_request("forged", small_job(), small_dataset(), std::nullopt);
  submit.client = "f-settings";
  submit.body["settings"]["sync_interval"] = 0;
  to_message(submit, text, m);
  controls.send(m);
  submit.client = "f-count";
  to_message(submit, text, m);
  std::vector<cgpip_msg_ShardData> many(kMaxShards + 1);
  for (auto& s : many) s.name = text.text("x");
  m.shards._buffer = many.data();
  m.shards._length = m.shards._maximum = static_cast<std::uint32_t>(many.size());
  controls.send(m);

  // Heartbeats.
  cgpip_msg_IslandStatus h;
  to_message(IslandHeartbeat{"f-h1", job, 10, 0.5}, text, h);
  h.version = 0;
  heartbeats.send(h);
  to_message(IslandHeartbeat{"f-h2", job, 10, 0.5}, text, h);
  h.fitness = -std::numeric_limits<double>::infinity();
  heartbeats.send(h);
  to_message(IslandHeartbeat{std::string(kMaxIdBytes + 1, 'h'), job, 10, 0.5}, text, h);
  heartbeats.send(h);

  // Syncs: the version, an oversized genome, genes out of range, a job of another server's database (the same
  // id, another epoch), and a claim better than the truth.
  Rng rng(5);
  SyncRequest honest{"f-s", random_genome(15, 7, rng), 0.0, 10};
  MessageText sync_text;
  cgpip_msg_SyncRequest s;
  auto send_sync = [&](cgpip_msg_SyncRequest msg, std::string island) {
    msg.island = island.data();
    syncs.send(msg);
  };
  to_message(honest, job, 1, sync_text, s, server.store.epoch());
  cgpip_msg_SyncRequest bad = s;
  bad.version = 9;
  send_sync(bad, "f-s1");
  std::string huge(kMaxGenomeBytes + 1, ' ');
  bad = s;
  bad.genome = huge.data();
  send_sync(bad, "f-s2");
  Genome out_of_range = honest.best;
  out_of_range.nodes[2].connections[0] = 999;
  std::string forged_genes = genome_to_json(out_of_range).dump();
  bad = s;
  bad.genome = forged_genes.data();
  send_sync(bad, "f-s3");
  bad = s;
  bad.epoch = server.store.epoch() + 1;
  send_sync(bad, "f-s5");
  send_sync(s, "f-s4");

  CHECK(eventually([&] {
    const ServerCounters c = server.server.counters();
    return c.controls_rejected == 4 && c.heartbeats_rejected == 3 && c.syncs_rejected == 4 && c.syncs_served == 1;
  }));
  const ServerCounters c = server.server.counters();
  int refusals = 0;
  void* samples[8] = {};
  dds_sample_info_t infos[8];
  eventually([&] {
    const dds_return_t n = dds_take(replies, samples, infos, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto& reply = *static_cast<const cgpip_msg_ControlReply*>(samples[i]);
      if (!infos[i].valid_data) continue;
      CHECK_FALSE(reply.ok);
      CHECK_THAT(std::string(reply.error), Catch::StartsWith("rejected: "));
      ++refusals;
    }
    if (n > 0) dds_return_loan(replies, samples, n);
    return refusals == 4;
  });
  CHECK(refusals == 4);
  CHECK(c.controls_rejected == 4);
  CHECK(c.controls_served == 0);
  CHECK(c.heartbeats_rejected == 3);
  CHECK(c.syncs_rejected == 4);
  CHECK(c.syncs_served == 1);

  // Nothing changed: no new job, no best, no island; the false claim was caught by re-evaluation.
  CHECK(server.cluster.status().size() == 1);
  CHECK_FALSE(server.cluster.result(job).best);
  CHECK(server.cluster.snapshot(job)->rejected_claims == 1);
  CHECK(server.cluster.assignments().empty());

  // And the server still serves an honest client.
  DdsControlClient control(dds.participant(id), std::chrono::seconds(5));
  CHECK(control.status(job).at(0).state == JobState::running);
}

// DDS Security's permissions may let a read-only user publish queries and nothing else; the server must then
// not serve a submit or a cancel that arrives on the query topic.
TEST_CASE("the cluster server serves only status and results on the query topic") {
  const dds_domainid_t id = 60;
  DdsDomain dds(id);
  ClusterServer server(dds.participant(id));
  const std::int64_t job = server.cluster.submit("real", small_job(0), small_dataset());
  const dds_entity_t forger = dds.participant(id);
  Forger queries(forger, &cgpip_msg_ControlRequest_desc, kQueryRequestTopic);
  const dds_entity_t replies = dds_create_reader(
      forger, dds_create_topic(forger, &cgpip_msg_ControlReply_desc, kControlReplyTopic, nullptr, nullptr), nullptr,
      nullptr);
  REQUIRE(queries.matched());
  WireText text;
  cgpip_msg_ControlRequest m;
  ControlRequest submit = submit_request("smuggled", small_job(), small_dataset(), std::nullopt);
  submit.client = "q-submit";
  to_message(submit, text, m);
  queries.send(m);
  ControlRequest cancel;
  cancel.client = "q-cancel";
  cancel.command = ControlCommand::cancel;
  cancel.job = job;
  to_message(cancel, text, m);
  queries.send(m);
  ControlRequest status;
  status.client = "q-status";
  status.command = ControlCommand::status;
  to_message(status, text, m);
  queries.send(m);

  std::map<std::string, std::pair<bool, std::string>> answers;  // client -> ok, error
  eventually([&] {
    void* samples[4] = {};
    dds_sample_info_t infos[4];
    const dds_return_t n = dds_take(replies, samples, infos, 4, 4);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto& reply = *static_cast<const cgpip_msg_ControlReply*>(samples[i]);
      if (infos[i].valid_data) answers[reply.client] = {reply.ok, reply.error};
    }
    if (n > 0) dds_return_loan(replies, samples, n);
    return answers.size() == 3;
  });
  REQUIRE(answers.size() == 3);
  CHECK(answers["q-status"].first);
  for (const char* refused : {"q-submit", "q-cancel"}) {
    INFO(refused);
    CHECK_FALSE(answers[refused].first);
    CHECK_THAT(answers[refused].second, Catch::Contains("is not a query"));
  }
  CHECK(server.server.counters().controls_rejected == 2);
  CHECK(server.cluster.status().size() == 1);
  CHECK(server.cluster.status().at(0).state == JobState::running);
}

TEST_CASE("an island process drops forged jobs and images and keeps its islands idle") {
  const dds_domainid_t id = 44;
  DdsDomain dds(id);
  const dds_entity_t forger = dds.participant(id);
  // The forger's writers stand in for a server: transient-local, as the source's readers ask.
  auto writer = [&](const dds_topic_descriptor_t* type, const char* name) {
    return server_writer(forger, type, name, false);
  };
  const dds_entity_t jobs = writer(&cgpip_msg_JobInfo_desc, kJobTopic);
  const dds_entity_t shards = writer(&cgpip_msg_Shard_desc, kShardTopic);
  const dds_entity_t assignments = writer(&cgpip_msg_Assignment_desc, kAssignmentTopic);
  WireText text;

  // Job 1: settings out of range. Job 2: valid, but its only image is not a PNG.
  cgpip_msg_JobInfo j;
  to_message(JobNotice{1, "bad-settings", true, small_job(), TargetKind::mask, 1}, text, j);
  j.settings = text.text("{\"graph_length\": 0}");
  dds_write(jobs, &j);
  to_message(JobNotice{2, "bad-image", true, small_job(), TargetKind::mask, 1}, text, j);
  dds_write(jobs, &j);
  EncodedShard broken = encode_dataset(small_dataset(), false)[0];
  broken.image_png.assign(500, 7);
  cgpip_msg_Shard sm;
  to_message(2, 1, broken, text, sm);
  dds_write(shards, &sm);
  cgpip_msg_Assignment a;
  to_message(AssignmentNotice{"i-0", 2}, text, a);
  dds_write(assignments, &a);
  to_message(AssignmentNotice{"i-1", 1}, text, a);
  dds_write(assignments, &a);

  // Joining late, the source still gets all of it (transient-local).
  DdsJobSource source(dds.participant(id));
  CHECK(eventually([&] { return source.counters().messages_rejected == 2; }));
  CHECK_FALSE(source.assigned("i-0"));
  CHECK_FALSE(source.assigned("i-1"));
}

TEST_CASE("an island process drops images whose job notice never comes, and keeps those of a job it knows") {
  const dds_domainid_t id = 35;
  DdsDomain dds(id);
  const dds_entity_t forger = dds.participant(id);
  const dds_entity_t jobs = server_writer(forger, &cgpip_msg_JobInfo_desc, kJobTopic, false);
  const dds_entity_t shards = server_writer(forger, &cgpip_msg_Shard_desc, kShardTopic, false);
  WireText text;
  const EncodedShard image = encode_dataset(small_dataset(), false)[0];
  cgpip_msg_Shard sm;
  // Job 7's image comes without a notice; job 8's with one.
  to_message(7, 3, image, text, sm);
  dds_write(shards, &sm);
  to_message(8, 3, image, text, sm);
  dds_write(shards, &sm);
  cgpip_msg_JobInfo j;
  to_message(JobNotice{8, "known", true, small_job(), TargetKind::mask, 3}, text, j);
  dds_write(jobs, &j);

  std::vector<std::string> lines;
  std::mutex lines_mutex;
  DdsJobSource source(
      dds.participant(id), std::chrono::seconds(2),
      [&](const std::string& l) {
        std::lock_guard lock(lines_mutex);
        lines.push_back(l);
      },
      std::chrono::seconds(1));
  CHECK(eventually([&] { return source.counters().images_expired == 1; }, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  CHECK(source.counters().images_expired == 1);  // job 8's image is kept: its notice came
  std::lock_guard lock(lines_mutex);
  CHECK(std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
          return l.find("job 7: images without a job for 1 s, dropped") != std::string::npos;
        }) == 1);
}

namespace {

// A PNG header claiming width x height grey pixels, and nothing decodable after it.
std::vector<unsigned char> png_header(std::uint32_t width, std::uint32_t height) {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (const std::uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) png.push_back(static_cast<unsigned char>(v >> shift));
  png.insert(png.end(), {8, 0, 0, 0, 0, 0, 0, 0, 0});
  return png;
}

}  // namespace

TEST_CASE("an island process decodes only the jobs assigned to it, and no job larger than a job may be") {
  const dds_domainid_t id = 51;
  DdsDomain dds(id);
  const dds_entity_t forger = dds.participant(id);
  auto writer = [&](const dds_topic_descriptor_t* type, const char* name) {
    return server_writer(forger, type, name, true);
  };
  const dds_entity_t jobs = writer(&cgpip_msg_JobInfo_desc, kJobTopic);
  const dds_entity_t shards = writer(&cgpip_msg_Shard_desc, kShardTopic);
  const dds_entity_t assignments = writer(&cgpip_msg_Assignment_desc, kAssignmentTopic);
  std::mutex log_mutex;
  std::vector<std::string> lines;
  DdsJobSource source(dds.participant(id), std::chrono::seconds(1), [&](const std::string& line) {
    std::lock_guard lock(log_mutex);
    lines.push_back(line);
  });
  auto said = [&](const std::string& what) {
    std::lock_guard lock(log_mutex);
    for (const std::string& line : lines)
      if (line.find(what) != std::string::npos) return true;
    return false;
  };
  WireText text;
  // Job 3: a valid job, its images all there, but no island of this process is assigned to it.
  cgpip_msg_JobInfo j;
  to_message(JobNotice{3, "someone-elses", true, small_job(), TargetKind::mask, 3}, text, j);
  dds_write(jobs, &j);
  const std::vector<EncodedShard> images = encode_dataset(small_dataset(), false);
  cgpip_msg_Shard sm;
  for (const EncodedShard& e : images) {
    to_message(3, 3, e, text, sm);
    dds_write(shards, &sm);
  }
  // Job 4: three images of 8192x4096, each allowed on its own; together 3 x 2^25 pixels, more than a job.
  to_message(JobNotice{4, "too-large", true, small_job(), TargetKind::mask, 3}, text, j);
  dds_write(jobs, &j);
  for (std::int64_t i = 0; i < 3; ++i) {
    EncodedShard e = images[0];
    e.index = i;
    e.name = "huge" + std::to_string(i);
    e.image_png = png_header(8192, 4096);
    to_message(4, 3, e, text, sm);
    dds_write(shards, &sm);
  }
  cgpip_msg_Assignment a;
  to_message(AssignmentNotice{"i-0", 4}, text, a);
  dds_write(assignments, &a);
  CHECK(eventually([&] { return said("more than a job may hold"); }));
  CHECK_FALSE(source.assigned("i-0"));
  // Before, job 3 was decoded as soon as its images were here, on every island process.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(source.counters().jobs_decoded == 0);

  to_message(AssignmentNotice{"i-1", 3}, text, a);
  dds_write(assignments, &a);
  CHECK(eventually([&] { return source.assigned("i-1").has_value(); }));
  CHECK(source.counters().jobs_decoded == 1);
  CHECK(source.assigned("i-1")->training->size() == 3);
  // Off the job, its decoded images go; back on it, they are decoded again from the images kept as they came.
  to_message(AssignmentNotice{"i-1", 0}, text, a);
  dds_write(assignments, &a);
  CHECK(eventually([&] { return !source.assigned("i-1").has_value(); }));
  to_message(AssignmentNotice{"i-1", 3}, text, a);
  dds_write(assignments, &a);
  CHECK(eventually([&] { return source.assigned("i-1").has_value(); }));
  CHECK(source.counters().jobs_decoded == 2);
}

TEST_CASE("an island process that meets a server of another database drops what it knew and follows the new one") {
  const dds_domainid_t id = 34;
  DdsDomain dds(id);
  const dds_entity_t server = dds.participant(id);
  auto writer = [&](const dds_topic_descriptor_t* type, const char* name) {
    return server_writer(server, type, name, true);
  };
  const dds_entity_t jobs = writer(&cgpip_msg_JobInfo_desc, kJobTopic);
  const dds_entity_t shards = writer(&cgpip_msg_Shard_desc, kShardTopic);
  const dds_entity_t assignments = writer(&cgpip_msg_Assignment_desc, kAssignmentTopic);
  DdsJobSource source(dds.participant(id));
  WireText text;
  // Publishes job 1 of database `epoch` with `n` images, and assigns island i-0 to it.
  auto publish = [&](std::uint64_t epoch, std::uint32_t n) {
    cgpip_msg_JobInfo j;
    to_message(JobNotice{1, "job-" + std::to_string(epoch), true, small_job(), TargetKind::mask, n, epoch}, text, j);
    dds_write(jobs, &j);
    const std::vector<EncodedShard> images = encode_dataset(small_dataset(), false);
    cgpip_msg_Shard sm;
    for (std::uint32_t i = 0; i < n; ++i) {
      to_message(1, n, images[i], text, sm, epoch);
      dds_write(shards, &sm);
    }
    cgpip_msg_Assignment a;
    to_message(AssignmentNotice{"i-0", 1, epoch}, text, a);
    dds_write(assignments, &a);
    return j;
  };
  const cgpip_msg_JobInfo old_job = publish(111, 3);
  CHECK(eventually([&] { return source.assigned("i-0").has_value(); }));
  CHECK(source.assigned("i-0")->training->size() == 3);
  // A server on another database: its job 1 is another job, with 2 images. Before, the island kept the old
  // job 1 and its images, and would have evolved on them for the new server.
  publish(222, 2);
  CHECK(eventually([&] {
    const auto brief = source.assigned("i-0");
    return brief && brief->training->size() == 2;
  }));
  CHECK(source.counters().epochs_followed == 2);
  // The old database's disposal of its job 1 does not end the new job 1: the epoch is part of the key.
  dds_dispose(jobs, &old_job);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(source.still_assigned("i-0", 1));
  CHECK(source.assigned("i-0").has_value());
}

TEST_CASE("the control client refuses a status reply that is malformed, or not of the job it asked for") {
  const dds_domainid_t id = 48;
  DdsDomain dds(id);
  // A forged server: it reads the queries and answers each with the body it is given.
  const dds_entity_t forger = dds.participant(id);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t requests = dds_create_reader(
      forger, dds_create_topic(forger, &cgpip_msg_ControlRequest_desc, kQueryRequestTopic, nullptr, nullptr), q,
      nullptr);
  dds_delete_qos(q);
  Forger replies(forger, &cgpip_msg_ControlReply_desc, kControlReplyTopic);
  DdsControlClient control(dds.participant(id), std::chrono::seconds(5));
  REQUIRE(control.wait_for_server(std::chrono::seconds(5)));
  REQUIRE(replies.matched());

  auto answered = [&](std::optional<std::int64_t> job, const nlohmann::json& body) {
    auto asked = std::async(std::launch::async, [&] { return control.status(job); });
    std::optional<ControlReply> reply;
    REQUIRE(eventually([&] {
      void* samples[1] = {};
      dds_sample_info_t info;
      const dds_return_t n = dds_take(requests, samples, &info, 1, 1);
      if (n <= 0) return false;
      const auto& m = *static_cast<const cgpip_msg_ControlRequest*>(samples[0]);
      if (info.valid_data) reply = ControlReply{m.client, m.seq, true, "", body, {}};
      dds_return_loan(requests, samples, n);
      return reply.has_value();
    }));
    WireText text;
    cgpip_msg_ControlReply out;
    to_message(*reply, text, out);
    replies.send(out);
    return asked.get();
  };
  JobStatus seven;
  seven.id = 7;
  seven.name = "seven";
  JobStatus eight = seven;
  eight.id = 8;

  const std::vector<JobStatus> fine = answered(7, status_body({seven}));
  REQUIRE(fine.size() == 1);
  CHECK(fine[0].name == "seven");
  CHECK_THROWS_WITH(answered(7, status_body({eight})),
                    "the server's reply is malformed: body: not the status of job 7 alone");
  CHECK_THROWS_WITH(answered(7, status_body({seven, eight})),
                    "the server's reply is malformed: body: not the status of job 7 alone");
  CHECK_THROWS_WITH(answered(7, nlohmann::json::array()),
                    "the server's reply is malformed: body: not the status of job 7 alone");
  nlohmann::json broken = status_body({seven});
  broken[0].erase("islands");
  CHECK_THROWS_WITH(answered(7, broken), "the server's reply is malformed: body[0].islands: missing");
  CHECK(answered(std::nullopt, status_body({seven, eight})).size() == 2);  // every job: any number of them
}
