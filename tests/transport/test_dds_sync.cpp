#include <catch2/catch.hpp>

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../island/single_job.hpp"
#include "../island/synthetic.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/loopback_domain.hpp"
#include "cgpip/transport/messages.hpp"
#include "support/wait.hpp"

using namespace cgpip;
using namespace cgpip::test;
using namespace cgpip::transport;

namespace {

struct Domain {
  dds_entity_t domain, server, islands;
  explicit Domain(dds_domainid_t id)
      : domain(create_loopback_domain(id)),
        server(dds_create_participant(id, nullptr, nullptr)),
        islands(dds_create_participant(id, nullptr, nullptr)) {}
  ~Domain() { dds_delete(domain); }
};

}  // namespace

TEST_CASE("islands evolve a job through a DDS server exactly as through a local coordinator") {
  Domain dds(38);
  REQUIRE(dds.server > 0);
  REQUIRE(dds.islands > 0);
  const auto train = synthetic_samples(3, {32, 24}, 6);
  JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{-1.0, 1500, 0});
  DdsSyncServer server(dds.server, [&](std::int64_t id) -> Coordinator* { return id == 5 ? &job : nullptr; });
  DdsSyncClient client(dds.islands, 5, std::chrono::milliseconds(3000));
  REQUIRE(client.wait_for_server(std::chrono::seconds(5)));

  SingleJob a;
  a.islands = 2;
  a.graph_length = 30;
  const IslandPoolReport report = run_single_job(train, FitnessType::mcc, client, a);
  const JobSnapshot s = job.snapshot();
  CHECK(s.stopped);
  CHECK(s.evaluations >= 1500);
  CHECK(report.evaluations() == s.evaluations);
  CHECK(server.served() == s.syncs);
  CHECK(client.timeouts() == 0);
  CHECK(server.rejected() == 0);
  // The best the server keeps is the best of the islands.
  double best_island = 1.0;
  for (const IslandReport& r : report.runs) best_island = std::min(best_island, r.fitness);
  CHECK(s.training.fitness == best_island);
}

TEST_CASE("the DDS server counts forged requests and applies none of them") {
  Domain dds(39);
  const auto train = synthetic_samples(2, {24, 24}, 7);
  JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{-1.0, 0, 0});
  DdsSyncServer server(dds.server, [&](std::int64_t id) -> Coordinator* { return id == 1 ? &job : nullptr; });

  dds_entity_t topic = dds_create_topic(dds.islands, &cgpip_msg_SyncRequest_desc, kSyncRequestTopic, nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t writer = dds_create_writer(dds.islands, topic, qos, nullptr);
  dds_delete_qos(qos);
  dds_publication_matched_status_t matched{};
  eventually(
      [&] {
        dds_get_publication_matched_status(writer, &matched);
        return matched.current_count > 0;
      },
      std::chrono::seconds(5));
  REQUIRE(matched.current_count == 1);

  Rng rng(3);
  SyncRequest honest{"forger", random_genome(20, 7, rng), 0.0, 10};
  MessageText text;
  cgpip_msg_SyncRequest m;
  // Each forgery under its own island key, so none replaces another in the reader's history.
  auto send = [&](cgpip_msg_SyncRequest msg, const std::string& island) {
    std::string id = island;
    msg.island = id.data();
    REQUIRE(dds_write(writer, &msg) == DDS_RETCODE_OK);
  };
  to_message(honest, 1, 1, text, m);
  cgpip_msg_SyncRequest wrong_version = m;
  wrong_version.version = 99;
  send(wrong_version, "f1");
  std::string truncated = text.genome.substr(0, text.genome.size() / 2);
  cgpip_msg_SyncRequest cut = m;
  cut.genome = truncated.data();
  send(cut, "f2");
  cgpip_msg_SyncRequest unknown_job = m;
  unknown_job.job = 42;
  send(unknown_job, "f3");
  // A fitness claim better than the truth reaches the coordinator, which rejects it by re-evaluating.
  send(m, "f4");
  // A well-formed genome that reads 3 planes where the job's images have 7: before, the evaluator threw
  // std::invalid_argument on the server's sync thread, and the process ended in std::terminate.
  MessageText text3;
  cgpip_msg_SyncRequest three_planes;
  to_message(SyncRequest{"forger", random_genome(20, 3, rng), 0.0, 10}, 1, 2, text3, three_planes);
  send(three_planes, "f5");
  // A count of evaluations no island can have run: before, it was added as it came and spent the budget.
  MessageText text4;
  cgpip_msg_SyncRequest all_of_them;
  to_message(SyncRequest{"forger", random_genome(20, 7, rng), 1.0, UINT64_MAX}, 1, 3, text4, all_of_them);
  send(all_of_them, "f6");

  eventually([&] { return server.rejected() + server.served() >= 6; }, std::chrono::seconds(5));
  CHECK(server.rejected() == 3);
  CHECK(server.served() == 3);
  const JobSnapshot s = job.snapshot();
  CHECK(s.rejected_claims == 3);
  CHECK(s.clipped_claims == 1);
  CHECK(s.evaluations < 1'000'000);
  // f6's genome itself is honest, and may be the job's first best; f4's and f5's are not.
  if (s.has_best) {
    CHECK(s.best.input_count == 7);
    CHECK(s.training.fitness > 0.0);
  }
}

// A coordinator that fails as a store does when its disk is full.
class FailingCoordinator : public Coordinator {
 public:
  SyncReply sync(const SyncRequest&) override {
    ++calls;
    if (calls % 2 == 1) throw std::runtime_error("database or disk is full");
    return {};
  }
  std::atomic<int> calls{0};
};

TEST_CASE("the DDS sync server survives any exception a request causes, and goes on serving") {
  Domain dds(50);
  FailingCoordinator job;
  DdsSyncServer server(dds.server, [&](std::int64_t id) -> Coordinator* { return id == 1 ? &job : nullptr; });
  DdsSyncClient client(dds.islands, 1, std::chrono::milliseconds(500));
  REQUIRE(client.wait_for_server(std::chrono::seconds(5)));
  Rng rng(5);
  const SyncRequest request{"island", random_genome(20, 7, rng), 0.5, 10};
  client.sync(request);  // throws on the server: no reply, the client times out
  client.sync(request);  // answered: the thread that threw is still serving
  eventually([&] { return server.served() + server.rejected() >= 2; }, std::chrono::seconds(5));
  CHECK(job.calls == 2);
  CHECK(server.rejected() == 1);
  CHECK(server.served() == 1);
  CHECK(client.timeouts() == 1);
}

// One sender that makes up island ids, or keeps claiming a fitness its genomes do not have, is held to its
// DDS participant's limits (peer_limit.hpp), while an honest island of another participant is still served.
TEST_CASE("the DDS server pauses a sender after false claims, bounds its island ids, and serves others") {
  Domain dds(36);
  const dds_entity_t forger_side = dds_create_participant(36, nullptr, nullptr);
  const auto train = synthetic_samples(2, {24, 24}, 7);
  JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{-1.0, 0, 0});
  PeerRule rule;
  rule.islands_per_peer = 4;
  rule.strikes = 3;
  rule.pause = std::chrono::seconds(60);
  DdsSyncServer server(
      dds.server, [&](std::int64_t id) -> Coordinator* { return id == 1 ? &job : nullptr; }, 0, 2, rule);
  DdsSyncClient forger(forger_side, 1, std::chrono::milliseconds(600));
  DdsSyncClient honest(dds.islands, 1, std::chrono::milliseconds(3000));
  REQUIRE(forger.wait_for_server(std::chrono::seconds(5)));
  REQUIRE(honest.wait_for_server(std::chrono::seconds(5)));

  // Island ids: four are served, the fifth of the same sender is not.
  Rng rng(11);
  const Genome g = random_genome(15, 7, rng);
  for (int k = 0; k < 4; ++k)
    CHECK(forger.sync({std::string("made-up-").append(std::to_string(k)), g, 1.0, 1}).answered);
  CHECK_FALSE(forger.sync({"made-up-4", g, 1.0, 1}).answered);
  CHECK(server.refused_senders() == 1);

  // False claims (fitness 0, which no random genome has): each costs a verification until the third, then the
  // sender is paused and nothing more of it reaches the coordinator.
  for (int k = 0; k < 3; ++k) {
    const SyncReply r = forger.sync({"made-up-0", g, 0.0, 1});
    CHECK(r.answered);
  }
  CHECK(job.snapshot().rejected_claims == 3);
  for (int k = 0; k < 3; ++k) CHECK_FALSE(forger.sync({"made-up-0", g, 0.0, 1}).answered);
  CHECK(job.snapshot().rejected_claims == 3);
  CHECK(server.refused_senders() == 4);

  // The honest island, on its own participant, is served throughout.
  const SyncReply r = honest.sync({"honest-0", g, 1.0, 5});
  CHECK(r.answered);
  CHECK(job.snapshot().rejected_claims == 3);
  dds_delete(forger_side);
}

namespace {

// Answers each request with its own claim as the better fitness, so an island can tell its reply from others'.
class EchoCoordinator : public Coordinator {
 public:
  SyncReply sync(const SyncRequest& request) override {
    SyncReply reply;
    reply.better = request.best;
    reply.better_fitness = request.fitness;
    ++served;
    return reply;
  }
  std::atomic<int> served{0};
};

}  // namespace

TEST_CASE("the islands of one process share one reply reader: it takes each reply once, and each reaches its island") {
  Domain dds(61);
  const dds_entity_t other_process = dds_create_participant(61, nullptr, nullptr);
  REQUIRE(other_process > 0);
  EchoCoordinator echo;
  DdsSyncServer server(dds.server, [&](std::int64_t id) -> Coordinator* { return id == 7 ? &echo : nullptr; });
  auto channel = std::make_shared<DdsSyncChannel>(dds.islands);
  auto others = std::make_shared<DdsSyncChannel>(other_process);
  REQUIRE(channel->wait_for_server(std::chrono::seconds(5)));
  REQUIRE(others->wait_for_server(std::chrono::seconds(5)));

  constexpr int kIslands = 8, kOthers = 4, kSyncs = 25;
  std::atomic<int> wrong{0}, unanswered{0};
  std::vector<std::thread> threads;
  const auto island = [&](std::shared_ptr<DdsSyncChannel> via, const std::string& id, int k) {
    DdsSyncClient client(via, 7, std::chrono::milliseconds(5000));
    Rng rng(static_cast<std::uint64_t>(k) + 1);
    for (int s = 0; s < kSyncs; ++s) {
      // A claim no other island makes: island k's sync s.
      const double claim = 0.001 * (k * kSyncs + s);
      const SyncReply reply = client.sync({id, random_genome(10, 3, rng), claim, 10});
      if (!reply.answered)
        ++unanswered;
      else if (reply.better_fitness != claim)
        ++wrong;
    }
  };
  for (int k = 0; k < kIslands; ++k) threads.emplace_back(island, channel, "a-" + std::to_string(k), k);
  for (int k = 0; k < kOthers; ++k) threads.emplace_back(island, others, "b-" + std::to_string(k), kIslands + k);
  for (std::thread& t : threads) t.join();

  CHECK(unanswered == 0);
  CHECK(wrong == 0);
  CHECK(echo.served == (kIslands + kOthers) * kSyncs);
  // Each process's reader takes every reply to its own islands, and no reply twice. Replies to the other process's
  // islands reach it too, but a reader that falls behind under load may lose some of them (each island's replies
  // are kept a few deep, request_reply_qos), which costs nothing: no island of its own waits for them.
  constexpr auto kAll = std::uint64_t{(kIslands + kOthers) * kSyncs};
  const auto taken_all_own = [](const DdsSyncChannel& c, std::uint64_t own) {
    return c.replies_taken() >= own && c.replies_taken() <= kAll;
  };
  const bool channel_all = eventually([&] { return channel->replies_taken() == kAll; }, std::chrono::seconds(5));
  const bool others_all = eventually([&] { return others->replies_taken() == kAll; }, std::chrono::seconds(5));
  INFO("replies taken: " << channel->replies_taken() << " and " << others->replies_taken() << " of " << kAll);
  CHECK((channel_all || taken_all_own(*channel, std::uint64_t{kIslands * kSyncs})));
  CHECK((others_all || taken_all_own(*others, std::uint64_t{kOthers * kSyncs})));
  CHECK(channel->replies_taken() <= kAll);
  CHECK(others->replies_taken() <= kAll);
  CHECK(channel->rejected_replies() == 0);
}
