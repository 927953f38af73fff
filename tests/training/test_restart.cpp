// Restart on stagnation through a whole run: the job's best is never one that a restart lost.

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>

#include "cgpip/training/run_training.hpp"
#include "support/demo_samples.hpp"

using namespace cgpip;

TEST_CASE("a run whose island restarts keeps the best it gave up, and reports the restarts") {
  Dataset d;
  d.name = "demo";
  d.train = test::demo_samples(0, 5, {80, 60});
  TrainSettings s;
  s.islands = 1;
  s.stop.max_evaluations = 6000;
  s.seed = 4;
  s.progress = false;
  s.search = SearchSettings::thesis();
  const std::atomic<bool> stop{false};
  const TrainResult plain = run_training(d, s, stop);
  s.search.restart_after = 25;
  const TrainResult restarted = run_training(d, s, stop);

  auto restarts = [](const TrainResult& r) {
    std::uint64_t n = 0;
    for (const IslandReport& i : r.islands.runs) n += i.restarts;
    return n;
  };
  CHECK(restarts(plain) == 0);
  REQUIRE(restarts(restarted) > 0);
  // The accepted bests only ever improve, and the job's best is the last of them: the abandoned lineages'
  // bests were kept.
  REQUIRE_FALSE(restarted.bests.empty());
  for (std::size_t k = 1; k < restarted.bests.size(); ++k)
    CHECK(restarted.bests[k].fitness < restarted.bests[k - 1].fitness);
  CHECK(restarted.best.training.fitness == restarted.bests.back().fitness);
  CHECK(restarted.islands.runs.front().fitness == restarted.best.training.fitness);
  // The restarts change the search: the same seed ends elsewhere.
  CHECK_FALSE(restarted.best.best == plain.best.best);
}
