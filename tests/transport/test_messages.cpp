#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>

#include <dds/dds.h>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/transport/loopback_domain.hpp"
#include "cgpip/transport/messages.hpp"
#include "support/wait.hpp"

using namespace cgpip;
using namespace cgpip::transport;

namespace {

SyncRequest some_request(std::uint64_t seed) {
  Rng rng(seed);
  SyncRequest r;
  r.island = "host-a/island-3";
  r.best = random_genome(50, 7, rng);
  r.fitness = 0.125;
  r.new_evaluations = 40;
  return r;
}

}  // namespace

TEST_CASE("a sync request round-trips through the message type") {
  const SyncRequest r = some_request(1);
  MessageText text;
  cgpip_msg_SyncRequest m;
  to_message(r, 7, 5, text, m);
  const ReceivedRequest back = from_message(m);
  CHECK(back.job == 7);
  CHECK(back.seq == 5);
  CHECK(back.request.island == r.island);
  CHECK(back.request.best == r.best);
  CHECK(back.request.fitness == r.fitness);
  CHECK(back.request.new_evaluations == 40);
}

TEST_CASE("malformed and forged messages are refused with the cause named") {
  const SyncRequest r = some_request(2);
  MessageText text;
  cgpip_msg_SyncRequest m;
  to_message(r, 1, 1, text, m);

  cgpip_msg_SyncRequest bad = m;
  bad.version = kProtocolVersion + 1;
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("protocol version " + std::to_string(kProtocolVersion + 1)));

  bad = m;
  std::string junk = "{\"format\": \"cgpip-genome\", \"nodes\": [";
  bad.genome = junk.data();
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("not valid JSON"));

  bad = m;
  const std::size_t levels = (kMaxGenomeBytes - 64) / 2;
  std::string deep = "{\"format\": " + std::string(levels, '[') + std::string(levels, ']') + "}";
  bad.genome = deep.data();
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("genome: nested deeper than"));

  bad = m;
  std::string huge(kMaxGenomeBytes + 10, ' ');
  bad.genome = huge.data();
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("longer than"));

  bad = m;
  Genome out_of_range = r.best;
  out_of_range.nodes[3].params.p1 = 99;
  std::string forged = genome_to_json(out_of_range).dump();
  bad.genome = forged.data();
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("nodes[3].p1"));

  bad = m;
  bad.fitness = -0.5;
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("fitness"));
  bad.fitness = std::nan("");
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("fitness"));

  bad = m;
  std::string long_id(kMaxIdBytes + 1, 'x');
  bad.island = long_id.data();
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("island"));
  bad.island = nullptr;
  CHECK_THROWS_WITH(from_message(bad), Catch::Contains("island"));
}

TEST_CASE("a sync request crosses real DDS participants and arrives intact") {
  const dds_domainid_t domain = 37;
  const dds_entity_t dom = create_loopback_domain(domain);
  REQUIRE(dom > 0);
  const dds_entity_t server = dds_create_participant(domain, nullptr, nullptr);
  const dds_entity_t island = dds_create_participant(domain, nullptr, nullptr);
  REQUIRE(server > 0);
  REQUIRE(island > 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t server_topic =
      dds_create_topic(server, &cgpip_msg_SyncRequest_desc, "cgpip_test_sync", nullptr, nullptr);
  const dds_entity_t island_topic =
      dds_create_topic(island, &cgpip_msg_SyncRequest_desc, "cgpip_test_sync", nullptr, nullptr);
  const dds_entity_t reader = dds_create_reader(server, server_topic, qos, nullptr);
  const dds_entity_t writer = dds_create_writer(island, island_topic, qos, nullptr);
  dds_delete_qos(qos);
  REQUIRE(reader > 0);
  REQUIRE(writer > 0);

  // Wait for discovery, bounded.
  dds_publication_matched_status_t matched{};
  cgpip::test::eventually(
      [&] {
        dds_get_publication_matched_status(writer, &matched);
        return matched.current_count > 0;
      },
      std::chrono::seconds(2));
  REQUIRE(matched.current_count == 1);

  const SyncRequest sent = some_request(3);
  MessageText text;
  cgpip_msg_SyncRequest m;
  to_message(sent, 11, 1, text, m);
  REQUIRE(dds_write(writer, &m) == DDS_RETCODE_OK);

  void* samples[1] = {nullptr};
  dds_sample_info_t infos[1];
  dds_return_t n = 0;
  cgpip::test::eventually(
      [&] {
        n = dds_take(reader, samples, infos, 1, 1);
        return n > 0;
      },
      std::chrono::seconds(2));
  REQUIRE(n == 1);
  REQUIRE(infos[0].valid_data);
  const ReceivedRequest got = from_message(*static_cast<const cgpip_msg_SyncRequest*>(samples[0]));
  dds_return_loan(reader, samples, n);
  CHECK(got.job == 11);
  CHECK(got.request.island == sent.island);
  CHECK(got.request.best == sent.best);
  CHECK(got.request.fitness == sent.fitness);
  dds_delete(dom);
}

TEST_CASE("a reply's address (database, job, island, sync) is read from its plain fields") {
  SyncReply reply;
  Rng rng(5);
  reply.better = random_genome(20, 7, rng);  // never parsed: another process's reply costs no parse
  MessageText text;
  cgpip_msg_SyncReply m;
  to_message(reply, 3, "host-1-0", 17, text, m, 99);
  CHECK(reply_address(m) == ReplyAddress{99, 3, "host-1-0", 17});
  CHECK(reply_address(m) != ReplyAddress{99, 3, "host-1-", 17});    // a prefix is another island
  CHECK(reply_address(m) != ReplyAddress{99, 3, "host-1-00", 17});  // and so is a longer name
  m.version = 12345;  // not read: a reply of a wrong version is refused when its island parses it
  CHECK(reply_address(m).island == "host-1-0");
  const std::string too_long(kMaxIdBytes + 1, 'x');
  m.island = const_cast<char*>(too_long.c_str());
  CHECK(reply_address(m).island.empty());
  const std::string longest(kMaxIdBytes, 'x');
  m.island = const_cast<char*>(longest.c_str());
  CHECK(reply_address(m).island == longest);
  m.island = nullptr;
  CHECK(reply_address(m).island.empty());
}
