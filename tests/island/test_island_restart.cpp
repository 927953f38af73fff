#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include "cgpip/island/island.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

// Keeps the best claim, as the job coordinator does, and offers it to an island that holds worse; optionally
// offers `outside` (another island's best) once the island has restarted. Stops the island after `syncs` syncs.
struct BestKeeper : Coordinator {
  explicit BestKeeper(int syncs) : limit(syncs) {}
  SyncReply sync(const SyncRequest& request) override {
    evaluations += request.new_evaluations;
    claims.push_back(request.fitness);
    if (request.fitness < best_fitness) best_fitness = request.fitness, best = request.best;
    SyncReply reply;
    reply.stop = ++count == limit;
    const bool restarted = claims.size() > 1 && request.fitness > claims[claims.size() - 2];
    if (restarted && outside && !outside_offered) {
      outside_offered = true;
      given_up_when_offered = best_fitness;
      reply.better = outside->first, reply.better_fitness = outside->second;
    } else if (request.fitness > best_fitness) {
      reply.better = best, reply.better_fitness = best_fitness;
    }
    return reply;
  }
  int limit, count = 0;
  std::uint64_t evaluations = 0;
  std::vector<double> claims;
  Genome best;
  double best_fitness = std::numeric_limits<double>::infinity();
  std::optional<std::pair<Genome, double>> outside;
  bool outside_offered = false;
  double given_up_when_offered = 0;
};

IslandSettings restarting(std::uint64_t after) {
  IslandSettings s;
  s.graph_length = 30;
  s.restart_after = after;
  return s;
}

}  // namespace

TEST_CASE("a stagnant island restarts from a random genome; the best it gave up stays with the coordinator") {
  const auto samples = synthetic_samples(3, {32, 24}, 31);
  Evaluator ev(samples, FitnessType::mcc);
  BestKeeper coordinator(300);  // the first sync comes before the first generation: 2,990 generations
  Island island("i", ev, coordinator, Rng(32), restarting(40));
  const IslandReport report = island.run(nullptr);
  REQUIRE(report.restarts > 0);
  // A restart shows as a claim worse than the one before it, which the strategy alone never makes (unless the
  // random genome happens to be no worse than the stagnant parent).
  std::size_t rises = 0;
  for (std::size_t k = 1; k < coordinator.claims.size(); ++k)
    rises += coordinator.claims[k] > coordinator.claims[k - 1];
  CHECK(rises > 0);
  CHECK(rises <= report.restarts);
  // The island's own abandoned best comes back as an offer, and is declined rather than adopted (or the restart
  // would be undone at once); every evaluation is counted once, the random genomes of the restarts with them.
  CHECK(report.declined > 0);
  CHECK(report.adoptions == 0);
  CHECK(coordinator.evaluations == report.evaluations);
  CHECK(report.evaluations == 2990 * 4 + 1 + report.offers + report.restarts);
  // The report gives the best the island held, not its last parent.
  CHECK(report.fitness == coordinator.best_fitness);
  CHECK(report.fitness == *std::min_element(coordinator.claims.begin(), coordinator.claims.end()));
}

TEST_CASE("an island restarts only after the stagnation it is given, and never with restarts off") {
  const auto samples = synthetic_samples(3, {32, 24}, 31);
  auto run = [&](std::uint64_t after, std::uint64_t seed) {
    Evaluator ev(samples, FitnessType::mcc);
    BestKeeper coordinator(200);
    Island island("i", ev, coordinator, Rng(seed), restarting(after));
    return std::pair{island.run(nullptr), coordinator.claims};
  };
  const auto [off, off_claims] = run(0, 33);
  CHECK(off.restarts == 0);
  CHECK(std::is_sorted(off_claims.rbegin(), off_claims.rend()));  // never worse than before
  // Restarts after a long stagnation are rarer than after a short one.
  const auto [short_wait, c1] = run(30, 33);
  const auto [long_wait, c2] = run(300, 33);
  CHECK(short_wait.restarts > long_wait.restarts);
  // Restarts draw from the island's own stream: the same seed gives the same run.
  const auto [again, c3] = run(30, 33);
  CHECK(c3 == c1);
  CHECK(again.restarts == short_wait.restarts);
}

TEST_CASE("after a restart, an island still adopts a better best from elsewhere") {
  const auto samples = synthetic_samples(3, {32, 24}, 34);
  // Another island's best: a longer run from another seed.
  Evaluator ev(samples, FitnessType::mcc);
  BestKeeper long_run(400);
  Island other("other", ev, long_run, Rng(35), restarting(0));
  other.run(nullptr);
  BestKeeper coordinator(300);
  coordinator.outside = std::pair{long_run.best, long_run.best_fitness};
  Island island("i", ev, coordinator, Rng(36), restarting(10));
  const IslandReport report = island.run(nullptr);
  REQUIRE(coordinator.outside_offered);
  REQUIRE(long_run.best_fitness < coordinator.given_up_when_offered);  // better than what the island gave up
  CHECK(report.adoptions >= 1);
  CHECK(report.fitness <= long_run.best_fitness);
}
