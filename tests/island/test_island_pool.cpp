#include <catch2/catch.hpp>

#include <mutex>
#include <vector>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/island/island_pool.hpp"
#include "cgpip/island/island_speed.hpp"
#include "island/single_job.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

// Trusts every claim, keeps the best and stops each island at its first sync after the budget is spent.
struct BudgetCoordinator : Coordinator {
  explicit BudgetCoordinator(std::uint64_t budget) : budget(budget) {}
  SyncReply sync(const SyncRequest& request) override {
    std::lock_guard lock(mutex);
    evaluations += request.new_evaluations;
    SyncReply reply;
    if (evaluations >= budget) {
      reply.stop = true;
      ++stops;
    } else if (!best || request.fitness < fitness) {
      best = request.best, fitness = request.fitness;
    } else if (fitness < request.fitness) {
      reply.better = best, reply.better_fitness = fitness;
    }
    return reply;
  }
  std::mutex mutex;
  std::uint64_t budget, evaluations = 0;
  int stops = 0;
  std::optional<Genome> best;
  double fitness = 1.0;
};

// Two islands on small synthetic images: the pool the tests below run.
SingleJob two_islands() {
  SingleJob job;
  job.islands = 2;
  job.graph_length = 30;
  return job;
}

}  // namespace

TEST_CASE("a pool of islands on one job ends when its coordinator has stopped them all, with its counts") {
  const auto samples = synthetic_samples(3, {32, 24}, 24);
  const SingleJob job = two_islands();
  BudgetCoordinator coordinator(1000);
  const IslandPoolReport report = run_single_job(samples, FitnessType::mcc, coordinator, job);
  CHECK(coordinator.stops == 2);
  REQUIRE(report.runs.size() == 2);
  CHECK(report.evaluations() == coordinator.evaluations);
  CHECK(coordinator.evaluations >= 1000);
  CHECK(report.stats.evaluations > 0);

  SECTION("one island and one seed give one result") {
    auto once = [&] {
      SingleJob one = job;
      one.islands = 1;
      one.seed = 7;
      BudgetCoordinator c(600);
      run_single_job(samples, FitnessType::mcc, c, one);
      return std::make_pair(genome_to_json(*c.best).dump(), c.evaluations);
    };
    CHECK(once() == once());
  }
}

namespace {

class HeartbeatRecorder : public SingleJobSource {
 public:
  using SingleJobSource::SingleJobSource;
  void report(const IslandHeartbeat& heartbeat) override {
    std::lock_guard lock(mutex);
    heartbeats.push_back(heartbeat);
  }
  std::mutex mutex;
  std::vector<IslandHeartbeat> heartbeats;
};

}  // namespace

TEST_CASE("every heartbeat of a pool's islands carries the island's measured speed, within what a server accepts") {
  const auto samples = synthetic_samples(3, {32, 24}, 24);
  const SingleJob job = two_islands();
  BudgetCoordinator coordinator(400);
  HeartbeatRecorder source(samples, FitnessType::mcc, coordinator, job);
  IslandPoolSettings pool;
  pool.islands = job.islands;
  run_island_pool(source, pool, source.all_stopped());
  REQUIRE(!source.heartbeats.empty());
  for (const IslandHeartbeat& h : source.heartbeats) {
    INFO(h.island << " reported speed " << h.speed);
    // Measured before the first heartbeat: never the "not measured" 0, and never what the server refuses.
    CHECK(h.speed > 0);
    CHECK(h.speed <= kMaxIslandSpeed);
  }
}
