#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cgpip/island/island_pool.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "cgpip/transport/dds_job_source.hpp"
#include "dds_cluster_fixture.hpp"

using namespace cgpip;
using namespace cgpip::test;
using namespace cgpip::transport;

namespace {

JobState state_of(DdsControlClient& control, std::int64_t job) {
  const std::vector<JobStatus> status = control.status(job);
  REQUIRE(status.size() == 1);
  CHECK(status[0].id == job);
  return status[0].state;
}

}  // namespace

TEST_CASE("a job submitted over DDS runs on a remote island pool and its result comes back") {
  const dds_domainid_t id = 40;
  DdsDomain dds(id);
  ClusterServer server(dds.participant(id));
  DdsControlClient control(dds.participant(id), std::chrono::seconds(10));
  REQUIRE(control.wait_for_server(std::chrono::seconds(5)));

  const Dataset dataset = small_dataset();
  const std::int64_t job = control.submit("demo", small_job(), dataset);
  CHECK(job > 0);
  CHECK(state_of(control, job) == JobState::running);

  std::optional<DdsJobSource> source(std::in_place, dds.participant(id), std::chrono::seconds(2));
  IslandPoolSettings pool;
  pool.islands = 2;
  pool.id_prefix = "t40-";
  std::atomic<bool> stop{false};
  auto islands = std::async(std::launch::async, [&] { return run_island_pool(*source, pool, stop); });

  CHECK(eventually([&] { return state_of(control, job) != JobState::running; }, std::chrono::seconds(30)));
  stop = true;
  const IslandPoolReport report = islands.get();
  CHECK(report.evaluations() >= 400);
  CHECK(state_of(control, job) == JobState::done);

  const JobResult result = control.result(job);
  const JobResult truth = server.cluster.result(job);
  CHECK(result.record.id == job);
  CHECK(result.record.state == JobState::done);
  REQUIRE(result.best);
  REQUIRE(truth.best);
  CHECK(result.best->fitness == truth.best->fitness);
  CHECK(result.best->genome == truth.best->genome);
  CHECK_FALSE(result.history.empty());
  CHECK(result.history.size() == truth.history.size());
  CHECK(result.progress.evaluations == truth.progress.evaluations);
  REQUIRE(result.dataset.train.size() == 3);
  REQUIRE(result.dataset.validation.size() == 1);
  CHECK(cv::countNonZero(cv::Mat(result.dataset.train[2].target != dataset.train[2].target)) == 0);
  CHECK(result.dataset.train[0].planes.size() == 7);

  const ServerCounters c = server.server.counters();
  CHECK(c.syncs_served > 0);
  CHECK(c.syncs_rejected == 0);
  CHECK(c.controls_rejected == 0);
  CHECK(c.heartbeats_rejected == 0);
  CHECK(source->counters().messages_rejected == 0);

  // A process that closes its source takes its islands with it, and the server notices.
  source.reset();
  CHECK(eventually([&] { return server.server.counters().islands_lost == 2; }, std::chrono::seconds(5)));
  CHECK(server.cluster.assignments().empty());
}

TEST_CASE("the control client names the domain when no server answers, and reports refusals") {
  const dds_domainid_t id = 41;
  DdsDomain dds(id);
  {
    DdsControlClient alone(dds.participant(id), std::chrono::milliseconds(300));
    CHECK_THROWS_WITH(alone.status(), Catch::Contains("no cgpip server answered on DDS domain 41 within 0.3 s"));
  }
  ClusterServer server(dds.participant(id));
  DdsControlClient control(dds.participant(id), std::chrono::seconds(5));
  CHECK(control.status().empty());
  CHECK_THROWS_WITH(control.cancel(99), Catch::Contains("no job 99"));
  CHECK_THROWS_WITH(control.result(99), Catch::Contains("no job 99"));
  JobSettings mae = small_job();
  mae.fitness = FitnessType::mae;
  CHECK_THROWS_WITH(control.submit("x", mae, small_dataset()), Catch::Contains("mcc needs masks"));
  const std::int64_t job = control.submit("y", small_job(0), small_dataset());
  control.cancel(job);
  CHECK(state_of(control, job) == JobState::cancelled);
  CHECK(server.server.counters().controls_rejected == 0);
}

TEST_CASE("islands keep their job while the server is away, and follow a restarted server") {
  const dds_domainid_t id = 45;
  DdsDomain dds(id);
  TempDir dir("dds_restart");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store, ClusterOptions{30.0, {}});
  const std::int64_t job = cluster.submit("long", small_job(0), small_dataset());
  std::optional<DdsClusterServer> server(std::in_place, dds.participant(id), cluster);

  DdsJobSource source(dds.participant(id), std::chrono::milliseconds(300));
  IslandPoolSettings pool;
  pool.islands = 2;
  pool.id_prefix = "t45-";
  std::atomic<bool> stop{false};
  auto islands = std::async(std::launch::async, [&] { return run_island_pool(source, pool, stop); });
  REQUIRE(eventually([&] { return source.still_assigned("t45-0", job) && source.still_assigned("t45-1", job); }));
  REQUIRE(eventually([&] { return cluster.snapshot(job)->syncs > 4; }));

  // The server's writers vanish; the islands evolve on, and their syncs time out.
  server.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  CHECK(source.still_assigned("t45-0", job));
  CHECK(source.still_assigned("t45-1", job));
  CHECK(source.counters().sync_timeouts > 0);

  // A new server publishes the same job again; the islands sync with it, and leave when it ends.
  server.emplace(dds.participant(id), cluster);
  const std::uint64_t syncs = cluster.snapshot(job)->syncs;
  CHECK(eventually([&] { return cluster.snapshot(job)->syncs > syncs + 2; }));
  cluster.cancel(job);
  CHECK(eventually([&] { return !source.still_assigned("t45-0", job) && !source.still_assigned("t45-1", job); }));
  CHECK_FALSE(source.assigned("t45-0"));
  stop = true;
  islands.get();
  CHECK(source.counters().messages_rejected == 0);
}

TEST_CASE("a second server on the same domain refuses to start and names the first; a stopped one does not count") {
  constexpr dds_domainid_t kDomain = 47;
  test::DdsDomain domain(kDomain);
  const dds_entity_t first_participant = domain.participant(kDomain);
  auto first = std::make_unique<test::ClusterServer>(first_participant);
  const dds_entity_t second_participant = domain.participant(kDomain);
  TempDir dir("second_server");
  JobStore store(dir.path() / "other.db");
  Cluster cluster(store);
  CHECK_THROWS_WITH(transport::DdsClusterServer(second_participant, cluster),
                    Catch::Contains("another cgpip server is serving this DDS domain") &&
                        Catch::Contains(first->store.file().string()));
  first.reset();
  dds_delete(first_participant);
  // Deleting the first one's writer takes its announcement away at once.
  CHECK_NOTHROW(transport::DdsClusterServer(second_participant, cluster));
  dds_delete(second_participant);
}

TEST_CASE("two servers that started together find each other: the newer one steps down, the older serves on") {
  constexpr dds_domainid_t kDomain = 52;
  test::DdsDomain domain(kDomain);
  TempDir dir("two_servers");
  JobStore store_a(dir.path() / "a.db"), store_b(dir.path() / "b.db");
  Cluster cluster_a(store_a), cluster_b(store_b);
  std::mutex log_mutex;
  std::vector<std::string> lines;
  const auto log = [&](const std::string& line) {
    std::lock_guard lock(log_mutex);
    lines.push_back(line);
  };
  // Both look for another server at the same moment, before either announces itself: each starts, as
  // two servers started together do, or two that a network partition hid from each other.
  const auto start = [&](Cluster& cluster) {
    return std::async(std::launch::async, [&, p = domain.participant(kDomain)] {
      return std::make_unique<transport::DdsClusterServer>(p, cluster, log, std::chrono::milliseconds(0));
    });
  };
  auto fa = start(cluster_a);
  auto fb = start(cluster_b);
  const auto a = fa.get();
  const auto b = fb.get();
  CHECK(eventually([&] { return a->stepped_down() || b->stepped_down(); }, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // Exactly one steps down, and names the other's database.
  REQUIRE(a->stepped_down().has_value() != b->stepped_down().has_value());
  const bool a_stays = !a->stepped_down();
  transport::DdsClusterServer& newer = a_stays ? *b : *a;
  Cluster& older_cluster = a_stays ? cluster_a : cluster_b;
  const std::string older_db = (a_stays ? store_a : store_b).file().string();
  CHECK_THAT(*newer.stepped_down(), Catch::Contains("an older cgpip server serves this DDS domain") &&
                                        Catch::Contains(older_db) && Catch::Contains("stepped down"));
  {
    std::lock_guard lock(log_mutex);
    CHECK(std::count_if(lines.begin(), lines.end(),
                        [](const std::string& l) { return l.find("stepped down") != std::string::npos; }) == 1);
  }
  // The older one serves on alone: a client's status request gets one answer, from its database.
  older_cluster.submit("kept", test::small_job(), test::small_dataset());
  transport::DdsControlClient client(domain.participant(kDomain), std::chrono::seconds(5));
  const auto jobs = client.status();
  REQUIRE(jobs.size() == 1);
  CHECK(jobs[0].name == "kept");
}
