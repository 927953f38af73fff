#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/detail/take_each.hpp"
#include "dds_cluster_fixture.hpp"

using namespace cgpip;
using namespace cgpip::test;
using namespace cgpip::transport;

namespace {

// A writer and a reader of assignments that keep every sample, on one participant.
struct Topic {
  dds_entity_t writer = 0, reader = 0;
  explicit Topic(dds_entity_t participant) {
    const dds_entity_t t =
        dds_create_topic(participant, &cgpip_msg_Assignment_desc, "cgpip_take_each_test", nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    writer = dds_create_writer(participant, t, q, nullptr);
    reader = dds_create_reader(participant, t, q, nullptr);
    dds_delete_qos(q);
  }
  // Island "i<k>" for job k, each its own instance.
  void write(int k) const {
    std::string island = "i";
    island += std::to_string(k);  // not "i" + ...: GCC 12 warns wrongly (-Wrestrict) on that
    cgpip_msg_Assignment m{};
    m.version = kProtocolVersion;
    m.island = island.data();
    m.job = k;
    REQUIRE(dds_write(writer, &m) == DDS_RETCODE_OK);
  }
  // Waits until the reader holds `n` samples (reading them does not take them). It reads up to 16 at
  // once, more than the takes below, so that the reader's loan holds more samples than they ask for.
  void wait_for(int n) const {
    REQUIRE(eventually([&] {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t got = dds_read(reader, samples, infos, 16, 16);
      if (got > 0) dds_return_loan(reader, samples, got);
      return got == n;
    }));
  }
};

using Message = cgpip_msg_Assignment;

}  // namespace

TEST_CASE("take_each hands every sample to its callback in order, a batch at a time, until the reader is empty") {
  DdsDomain dds(49);
  Topic topic(dds.participant(49));
  for (int k = 1; k <= 7; ++k) topic.write(k);
  topic.wait_for(7);
  std::vector<std::int64_t> jobs;
  const std::size_t taken =
      detail::take_each<Message, 3>(topic.reader, [&](const Message& m, const dds_sample_info_t& info) {
        CHECK(info.valid_data);
        jobs.push_back(m.job);
      });
  CHECK(taken == 7);
  CHECK(jobs == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7});
  CHECK(detail::take_each<Message, 3>(topic.reader, [&](const Message&, const dds_sample_info_t&) { FAIL("empty"); }) ==
        0);
}

TEST_CASE("take_each stops when its callback says so, dropping the rest of that batch only") {
  DdsDomain dds(49);
  Topic topic(dds.participant(49));
  for (int k = 1; k <= 7; ++k) topic.write(k);
  topic.wait_for(7);
  std::vector<std::int64_t> jobs;
  auto until_two = [&](const Message& m, const dds_sample_info_t&) {
    jobs.push_back(m.job);
    return m.job != 2;
  };
  CHECK(detail::take_each<Message, 3>(topic.reader, until_two) == 3);
  CHECK(jobs == std::vector<std::int64_t>{1, 2});
  CHECK(detail::take_each<Message, 3>(topic.reader, until_two) == 4);
  CHECK(jobs == std::vector<std::int64_t>{1, 2, 4, 5, 6, 7});
}

TEST_CASE("take_each lets an exception through, and the reader goes on with the next batch") {
  DdsDomain dds(49);
  Topic topic(dds.participant(49));
  for (int k = 1; k <= 4; ++k) topic.write(k);
  topic.wait_for(4);
  auto throws = [](const Message& m, const dds_sample_info_t&) {
    if (m.job == 1) throw std::runtime_error("bad sample");
  };
  std::string thrown;
  try {
    detail::take_each<Message, 2>(topic.reader, throws);
  } catch (const std::runtime_error& e) {
    thrown = e.what();
  }
  CHECK(thrown == "bad sample");
  std::vector<std::int64_t> jobs;
  CHECK(detail::take_each<Message, 2>(topic.reader,
                                      [&](const Message& m, const dds_sample_info_t&) { jobs.push_back(m.job); }) == 2);
  CHECK(jobs == std::vector<std::int64_t>{3, 4});
}

TEST_CASE("take_each also hands over samples without data, such as a disposal, with their key") {
  DdsDomain dds(49);
  Topic topic(dds.participant(49));
  std::vector<std::pair<bool, std::string>> seen;
  auto note = [&](const Message& m, const dds_sample_info_t& info) {
    seen.emplace_back(info.valid_data, m.island ? m.island : "");
    if (!info.valid_data) CHECK(info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED);
  };
  topic.write(5);
  topic.wait_for(1);
  CHECK(detail::take_each<Message, 4>(topic.reader, note) == 1);
  // Disposed with no sample left to read: the reader gets one that carries the key alone.
  std::string island = "i5";
  cgpip_msg_Assignment key{};
  key.island = island.data();
  REQUIRE(dds_dispose(topic.writer, &key) == DDS_RETCODE_OK);
  topic.wait_for(1);
  CHECK(detail::take_each<Message, 4>(topic.reader, note) == 1);
  CHECK(seen == std::vector<std::pair<bool, std::string>>{{true, "i5"}, {false, "i5"}});
}
