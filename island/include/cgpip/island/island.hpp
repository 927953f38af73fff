#pragma once
// One island: a 1+4 evolution strategy that syncs with a coordinator every few generations.

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "cgpip/genome/genome.hpp"
#include "cgpip/island/coordinator.hpp"
#include "cgpip/island/evolution_strategy.hpp"

namespace cgpip {

struct IslandSettings {
  int graph_length = kDefaultGraphLength;
  int sync_interval = 10;  // generations between syncs
  StrategySettings strategy;
  // A ceiling on generations, as a safety net when no coordinator ever says stop (0 = none).
  std::uint64_t max_generations = 0;
  // Restart on stagnation (0 = never): at the first answered sync after this many generations in which the
  // parent's fitness did not improve, the island starts again from a random genome. A 1+4 lineage can sit in a
  // poor optimum for the rest of a long run; the coordinator already holds the abandoned best, so nothing is lost
  // but the lineage. Offers no better than what the island gave up are declined, or the coordinator would hand
  // the abandoned optimum straight back.
  std::uint64_t restart_after = 0;
};

struct IslandReport {
  std::uint64_t generations = 0;
  std::uint64_t evaluations = 0;
  std::uint64_t computed = 0;
  // Times the coordinator answered with an individual it holds better. Each is evaluated here (and counts
  // as an evaluation), and replaces the island's parent only when it is at least as fit here too.
  std::uint64_t offers = 0;
  std::uint64_t adoptions = 0;  // the offers that replaced the island's parent
  std::uint64_t declined = 0;   // offers no better than the best a restart gave up, not evaluated
  std::uint64_t restarts = 0;   // each evaluates a random genome, and counts as an evaluation
  double fitness = 1.0;         // the best the island held, its parent's or what a restart gave up
  ParetoFront front;            // the island's front with the time objective, else empty
};

class Island {
 public:
  Island(std::string id, Evaluator& evaluator, Coordinator& coordinator, Rng rng, IslandSettings settings);

  // Evolves until the coordinator says stop or `cancel` becomes true. Starts from a random genome,
  // or from `start` when given; the first sync happens before the first generation, so an island that
  // joins late starts from the job's best.
  IslandReport run(const std::atomic<bool>* cancel = nullptr, const std::optional<Genome>& start = std::nullopt);
  // The same, with `cancelled` asked once every generation.
  IslandReport run(const std::function<bool()>& cancelled, const std::optional<Genome>& start = std::nullopt);

  const Individual& best() const { return strategy_.parent(); }

 private:
  bool sync(IslandReport& report);
  void restart_if_stagnant(IslandReport& report);

  std::string id_;
  Evaluator& evaluator_;
  Coordinator& coordinator_;
  IslandSettings settings_;
  EvolutionStrategy strategy_;
  std::uint64_t synced_evaluations_ = 0;
  std::uint64_t last_improvement_ = 0;  // the generation at which the parent's fitness last improved
  double given_up_ = std::numeric_limits<double>::infinity();  // the best fitness a restart abandoned
};

}  // namespace cgpip
