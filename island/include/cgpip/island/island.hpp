#pragma once
// One island: a 1+4 evolution strategy that syncs with a coordinator every few generations.

#include <atomic>
#include <functional>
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
};

struct IslandReport {
  std::uint64_t generations = 0;
  std::uint64_t evaluations = 0;
  std::uint64_t computed = 0;
  // Times the coordinator answered with an individual it holds better. Each is evaluated here (and counts
  // as an evaluation), and replaces the island's parent only when it is at least as fit here too.
  std::uint64_t offers = 0;
  std::uint64_t adoptions = 0;  // the offers that replaced the island's parent
  double fitness = 1.0;
  ParetoFront front;  // the island's front with the time objective, else empty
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

  std::string id_;
  Evaluator& evaluator_;
  Coordinator& coordinator_;
  IslandSettings settings_;
  EvolutionStrategy strategy_;
  std::uint64_t synced_evaluations_ = 0;
};

}  // namespace cgpip
