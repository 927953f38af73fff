// DDS Security on the cluster, with real processes and Cyclone's own plugins over loopback: the keys and
// signed documents of scripts/pki.sh, a server, islands and users started with --security, and peers that
// have no certificate of the cluster's authority. Cyclone gives every participant of one domain in a process
// the permissions of the first, so each identity here has a process (or a domain) of its own.
// Domains 61 to 66, used by no other test.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <dds/dds.h>
#include <catch2/catch.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/dds_sync.hpp"
#include "cgpip/transport/loopback_domain.hpp"
#include "cgpip/transport/security.hpp"
#include "cluster_processes.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::test::cluster;
namespace transport = cgpip::transport;

namespace {

// Makes the cluster's authorities and principals in `dir` (one folder each), and a second authority with
// one user, `dir/other/mallory`, that the cluster does not trust. False, with the reason, where it cannot.
std::optional<std::string> make_pki(const fs::path& dir) {
  if (transport::security_plugin_dir().empty()) return "this build found no DDS Security plugins";
  const std::string script = std::string(CGPIP_SOURCE_DIR) + "/scripts/pki.sh";
  const auto cluster = run_child({"/bin/bash", script, (dir / "pki").string(), "--server", "srv", "--island", "isl",
                                  "--user", "alice", "--reader", "bob", "--days", "2"},
                                 dir, 120);
  if (cluster.status != 0) return "scripts/pki.sh failed (" + std::to_string(cluster.status) + "): " + cluster.err;
  const auto other = run_child({"/bin/bash", script, (dir / "other").string(), "--user", "mallory"}, dir, 120);
  if (other.status != 0) return "scripts/pki.sh failed: " + other.err;
  return std::nullopt;
}

#define REQUIRE_PKI(dir)                                  \
  if (const auto why = make_pki(dir)) {                   \
    if (why->rfind("scripts/pki.sh", 0) == 0) FAIL(*why); \
    WARN("  skipped: " << *why);                          \
    return;                                               \
  }

std::vector<std::string> secure(std::vector<std::string> args, const std::string& domain, const fs::path& principal) {
  auto c = command(std::move(args), domain);
  c.insert(c.end(), {"--security", principal.string()});
  return c;
}

fs::path make_scenes(const fs::path& dir) {
  const fs::path scenes = dir / "scenes";
  const auto r = run_child(
      command({"demo-scenes", "--out", scenes.string(), "--train", "4", "--validation", "2"}, "", false), dir);
  REQUIRE(r.status == 0);
  return scenes;
}

std::optional<nlohmann::json> status_as(const fs::path& dir, const std::string& domain, const fs::path& who) {
  const auto r = run_child(secure({"status", "--json"}, domain, who), dir, 30);
  if (r.status != 0) return std::nullopt;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::int64_t submitted_id(const cgpip::ChildResult& r) {
  INFO("submit: " << r.out << r.err);
  REQUIRE(r.status == 0);
  return std::stoll(r.out);
}

// A participant of this process on `domain` over loopback, secured by `principal` when one is given.
class Participant {
 public:
  Participant(dds_domainid_t domain, const std::optional<fs::path>& principal)
      : domain_(transport::create_loopback_domain(domain)),
        participant_(transport::create_participant(domain, principal)) {
    REQUIRE(participant_ > 0);
  }
  ~Participant() {
    dds_delete(participant_);
    dds_delete(domain_);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return participant_; }

  // The return code of creating a writer (or a reader) of `topic`: an entity, or a negative DDS code.
  dds_entity_t endpoint(const dds_topic_descriptor_t* type, const char* topic, bool writer) const {
    const dds_entity_t t = dds_create_topic(participant_, type, topic, nullptr, nullptr);
    if (t < 0) return t;
    return writer ? dds_create_writer(participant_, t, nullptr, nullptr)
                  : dds_create_reader(participant_, t, nullptr, nullptr);
  }

 private:
  dds_entity_t domain_, participant_;
};

// Everything that crosses the loopback interface while it runs, as raw frames (an AF_PACKET socket, which
// needs CAP_NET_RAW), capped at 256 MiB.
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) {
      why_ = std::string("no raw socket for a capture (needs CAP_NET_RAW): ") + std::strerror(errno);
      return;
    }
    sockaddr_ll at{};
    at.sll_family = AF_PACKET;
    at.sll_protocol = htons(ETH_P_ALL);
    at.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (at.sll_ifindex == 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0) {
      why_ = std::string("cannot capture on lo: ") + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      return;
    }
    const int size = 8 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    reader_ = std::thread([this] { read(); });
  }
  ~LoopbackCapture() { stop(); }
  const std::optional<std::string>& unavailable() const { return why_; }
  void stop() {
    stopping_ = true;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  std::size_t frames() const { return frames_; }
  bool contains(const std::vector<unsigned char>& needle) const {
    return std::search(bytes_.begin(), bytes_.end(), needle.begin(), needle.end()) != bytes_.end();
  }

 private:
  void read() {
    std::vector<unsigned char> frame(1 << 16);
    while (!stopping_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const ssize_t n = ::recv(fd_, frame.data(), frame.size(), 0);
      if (n <= 0 || bytes_.size() > (std::size_t{256} << 20)) continue;
      bytes_.insert(bytes_.end(), frame.begin(), frame.begin() + n);
      ++frames_;
    }
  }
  int fd_ = -1;
  std::optional<std::string> why_;
  std::atomic<bool> stopping_{false};
  std::vector<unsigned char> bytes_;
  std::size_t frames_ = 0;
  std::thread reader_;
};

std::vector<unsigned char> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST_CASE("security: a secured cluster trains a job; a read-only user sees it but can neither submit nor cancel",
          "[cluster][security]") {
  cgpip::test::TempDir tmp("security-cluster");
  const fs::path dir = tmp.path();
  REQUIRE_PKI(dir);
  const fs::path pki = dir / "pki";
  const std::string domain = "61";
  const fs::path scenes = make_scenes(dir);
  LogsOnFailure logs{{dir / "server.err", dir / "island.err"}};
  Process server(secure({"server", "--db", (dir / "jobs.db").string()}, domain, pki / "srv"), dir / "server.out",
                 dir / "server.err");
  Process island(secure({"island", "--threads", "1", "--cache-mb", "0"}, domain, pki / "isl"), dir / "island.out",
                 dir / "island.err");

  const std::int64_t job = submitted_id(
      run_child(secure({"submit", scenes.string(), "--name", "secured", "--max-evals", "1500", "--graph-length", "20"},
                       domain, pki / "alice"),
                dir, 60));
  // The reader follows the job to its end: status and results are queries, which it may send.
  std::optional<nlohmann::json> seen;
  const auto t0 = Clock::now();
  while (since(t0) < 120) {
    seen = status_as(dir, domain, pki / "bob");
    const nlohmann::json* j = seen ? find_job(*seen, job) : nullptr;
    if (j && j->value("state", "") == "done") break;
    sleep_s(0.5);
  }
  REQUIRE(seen);
  const nlohmann::json* j = find_job(*seen, job);
  REQUIRE(j);
  CHECK(j->value("state", "") == "done");
  CHECK(j->value("evaluations", 0) >= 1500);
  const auto results = run_child(
      secure({"results", std::to_string(job), "--out", (dir / "out").string()}, domain, pki / "bob"), dir, 60);
  INFO("results: " << results.out << results.err);
  CHECK(results.status == 0);

  // Submit and cancel need the control topic, which the reader's permissions do not let it publish: the
  // client cannot even create the writer, and says so.
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"submit", scenes.string(), "--name", "not-allowed", "--max-evals", "100"},
                                             {"cancel", std::to_string(job)}}) {
    const auto r = run_child(secure(args, domain, pki / "bob"), dir, 60);
    INFO(args[0] << ": " << r.out << r.err);
    CHECK(r.status != 0);
    CHECK(r.err.find("may not submit or cancel jobs") != std::string::npos);
  }
  const auto after = status_as(dir, domain, pki / "alice");
  REQUIRE(after);
  CHECK(after->size() == 1);  // nothing the reader tried reached the server
}

TEST_CASE(
    "security: peers without a certificate of the cluster's authority can neither submit, ask, sync nor read shards",
    "[cluster][security]") {
  cgpip::test::TempDir tmp("security-outsiders");
  const fs::path dir = tmp.path();
  REQUIRE_PKI(dir);
  const fs::path pki = dir / "pki";
  const std::string domain = "62";
  const fs::path scenes = make_scenes(dir);
  LogsOnFailure logs{{dir / "server.err", dir / "outsider-island.err"}};
  Process server(secure({"server", "--db", (dir / "jobs.db").string()}, domain, pki / "srv"), dir / "server.out",
                 dir / "server.err");
  // A job that only an island could advance; no island of the cluster runs.
  const std::int64_t job = submitted_id(run_child(
      secure({"submit", scenes.string(), "--name", "guarded", "--max-evals", "100000"}, domain, pki / "alice"), dir,
      60));

  struct Outsider {
    const char* what;
    std::vector<std::string> extra;
  };
  for (const Outsider& o :
       {Outsider{"no certificate", {}},
        Outsider{"a certificate of another authority", {"--security", (dir / "other" / "mallory").string()}}}) {
    INFO(o.what);
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"status", "--timeout", "3"},
             {"submit", scenes.string(), "--name", "intruder", "--max-evals", "100", "--timeout", "3"},
             {"cancel", std::to_string(job), "--timeout", "3"}}) {
      auto c = command(args, domain);
      c.insert(c.end(), o.extra.begin(), o.extra.end());
      const auto r = run_child(c, dir, 60);
      INFO(args[0] << ": " << r.out << r.err);
      CHECK(r.status != 0);
      CHECK(r.err.find("no cgpip server") != std::string::npos);
    }
    // An island process of the outsider: it never hears of the job, so it is never assigned and never syncs.
    auto c = command({"island", "--threads", "1", "--cache-mb", "0", "--name", "outsider-"}, domain);
    c.insert(c.end(), o.extra.begin(), o.extra.end());
    Process outsider(c, dir / "outsider-island.out", dir / "outsider-island.err");
    sleep_s(4);
    const auto seen = status_as(dir, domain, pki / "alice");
    REQUIRE(seen);
    const nlohmann::json* j = find_job(*seen, job);
    REQUIRE(j);
    CHECK(j->value("state", "") == "running");
    CHECK(j->value("evaluations", -1) == 0);
    CHECK_FALSE(any_island_with_prefix(*seen, "outsider"));
    outsider.stop();
  }

  // A reader of shards in this process, with no certificate: the server's shards never reach it, though they
  // are kept for late joiners (transient-local), and an island of the cluster would get them at once.
  {
    Participant outsider(std::stoi(domain), std::nullopt);
    const dds_entity_t shards = outsider.endpoint(&cgpip_msg_Shard_desc, transport::kShardTopic, false);
    REQUIRE(shards > 0);
    const dds_entity_t sync_writer = outsider.endpoint(&cgpip_msg_SyncRequest_desc, transport::kSyncRequestTopic, true);
    REQUIRE(sync_writer > 0);
    sleep_s(3);
    dds_subscription_matched_status_t sub{};
    dds_get_subscription_matched_status(shards, &sub);
    dds_publication_matched_status_t pub{};
    dds_get_publication_matched_status(sync_writer, &pub);
    CHECK(sub.total_count == 0);
    CHECK(pub.total_count == 0);
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    CHECK(dds_take(shards, samples, info, 1, 1) == 0);
  }
}

TEST_CASE("security: each role may publish only its own topics", "[cluster][security]") {
  cgpip::test::TempDir tmp("security-roles");
  const fs::path dir = tmp.path();
  REQUIRE_PKI(dir);
  const fs::path pki = dir / "pki";
  using transport::kAssignmentTopic, transport::kJobTopic, transport::kShardTopic, transport::kIslandTopic,
      transport::kControlRequestTopic, transport::kQueryRequestTopic, transport::kSyncRequestTopic,
      transport::kSyncReplyTopic;
  constexpr dds_return_t kDenied = DDS_RETCODE_NOT_ALLOWED_BY_SECURITY;
  // One domain per identity: Cyclone checks a process's endpoints against its first participant's permissions.
  {
    Participant island(63, pki / "isl");
    CHECK(island.endpoint(&cgpip_msg_Assignment_desc, kAssignmentTopic, true) == kDenied);
    CHECK(island.endpoint(&cgpip_msg_JobInfo_desc, kJobTopic, true) == kDenied);
    CHECK(island.endpoint(&cgpip_msg_Shard_desc, kShardTopic, true) == kDenied);
    CHECK(island.endpoint(&cgpip_msg_SyncReply_desc, kSyncReplyTopic, true) == kDenied);
    CHECK(island.endpoint(&cgpip_msg_ControlRequest_desc, kControlRequestTopic, true) == kDenied);
    // What an island does need.
    CHECK(island.endpoint(&cgpip_msg_IslandStatus_desc, kIslandTopic, true) > 0);
    CHECK(island.endpoint(&cgpip_msg_SyncRequest_desc, kSyncRequestTopic, true) > 0);
    CHECK(island.endpoint(&cgpip_msg_Assignment_desc, kAssignmentTopic, false) > 0);
    CHECK(island.endpoint(&cgpip_msg_Shard_desc, kShardTopic, false) > 0);
  }
  {
    Participant reader(64, pki / "bob");
    CHECK(reader.endpoint(&cgpip_msg_ControlRequest_desc, kControlRequestTopic, true) == kDenied);
    CHECK(reader.endpoint(&cgpip_msg_Shard_desc, kShardTopic, false) == kDenied);
    CHECK(reader.endpoint(&cgpip_msg_ControlRequest_desc, kQueryRequestTopic, true) > 0);
  }
  {
    Participant user(65, pki / "alice");
    CHECK(user.endpoint(&cgpip_msg_ControlRequest_desc, kControlRequestTopic, true) > 0);
    CHECK(user.endpoint(&cgpip_msg_Assignment_desc, kAssignmentTopic, true) == kDenied);
    CHECK(user.endpoint(&cgpip_msg_SyncRequest_desc, kSyncRequestTopic, true) == kDenied);
  }
}

TEST_CASE("security: on the wire, a job's name and images are encrypted, where without security they are not",
          "[cluster][security]") {
  cgpip::test::TempDir tmp("security-wire");
  const fs::path dir = tmp.path();
  REQUIRE_PKI(dir);
  const fs::path pki = dir / "pki";
  const fs::path scenes = make_scenes(dir);
  // A window from the middle of the first training image as the client encodes it.
  const std::vector<cgpip::EncodedShard> shards = transport::encode_dataset(cgpip::load_dataset(scenes));
  REQUIRE_FALSE(shards.empty());
  const std::vector<unsigned char>& png = shards.front().image_png;
  REQUIRE(png.size() > 256);
  const std::vector<unsigned char> image_bytes(png.begin() + png.size() / 2, png.begin() + png.size() / 2 + 48);

  for (const bool secured : {false, true}) {
    INFO((secured ? "with" : "without") << " DDS Security");
    const std::string domain = "66";
    const std::string name = std::string("wire-canary-") + (secured ? "secured" : "plain") + "-5e1f0c";
    LoopbackCapture capture;
    if (capture.unavailable()) {
      WARN("  skipped: " << *capture.unavailable());
      return;
    }
    const auto as = [&](std::vector<std::string> args, const char* who) {
      return secured ? secure(std::move(args), domain, pki / who) : command(std::move(args), domain);
    };
    const fs::path db = dir / (std::string(secured ? "secured" : "plain") + ".db");
    Process server(as({"server", "--db", db.string()}, "srv"), dir / "server.out", dir / "server.err");
    Process island(as({"island", "--threads", "1", "--cache-mb", "0"}, "isl"), dir / "island.out", dir / "island.err");
    const std::int64_t job = submitted_id(
        run_child(as({"submit", scenes.string(), "--name", name, "--max-evals", "300"}, "alice"), dir, 60));
    // Until the island trained on the images: they crossed the wire twice (to the server, then to it).
    const auto t0 = Clock::now();
    bool done = false;
    while (!done && since(t0) < 60) {
      const auto r = run_child(as({"status", "--json"}, "alice"), dir, 30);
      try {
        const auto jobs = nlohmann::json::parse(r.out);
        const nlohmann::json* j = find_job(jobs, job);
        done = j && j->value("state", "") == "done";
      } catch (const nlohmann::json::exception&) {}
      if (!done) sleep_s(0.5);
    }
    capture.stop();
    REQUIRE(done);
    INFO(capture.frames() << " frames captured on lo");
    CHECK(capture.contains(bytes_of(name)) == !secured);
    CHECK(capture.contains(image_bytes) == !secured);
    island.stop();
    server.stop();
  }
}
