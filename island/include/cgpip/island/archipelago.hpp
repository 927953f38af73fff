#pragma once
// N islands on N threads, each with its own evaluator and cache, all syncing with one coordinator.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cgpip/island/island.hpp"

namespace cgpip {

struct ArchipelagoSettings {
  int islands = 8;
  std::uint64_t seed = 1;  // island k draws from Rng::derive(seed, k)
  IslandSettings island;
  EvaluatorOptions evaluator;  // cache_bytes is per island
  std::optional<Genome> start;  // every island starts from this genome instead of a random one
};

struct ArchipelagoReport {
  std::vector<IslandReport> islands;
  EvaluatorStats stats;          // summed over islands
  std::size_t peak_cache_bytes = 0;  // summed over islands
  std::uint64_t evaluations() const;
};

// Returns when the coordinator has told every island to stop (to cancel a run, make the coordinator
// say stop). An exception on an island thread stops the others and is rethrown here.
ArchipelagoReport run_archipelago(std::span<const Sample> training, FitnessType type, Coordinator& coordinator,
                                  const ArchipelagoSettings& settings);

}  // namespace cgpip
