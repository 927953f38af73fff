#pragma once
// N islands on N threads that take their work from a JobSource: each waits for an assignment, evolves
// that job until it ends or the island is moved, and then waits again. `cgpip island` runs a pool
// against a remote server, `cgpip train` against the server in its own process.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/island.hpp"
#include "cgpip/island/job_source.hpp"

namespace cgpip {

struct IslandPoolSettings {
  int islands = 1;
  std::string id_prefix = "island-";  // island k is id_prefix + k
  // Island k draws from Rng::derive(job seed, first_stream + k), so one seed gives one run in-process,
  // and islands of different processes (different first_stream) search differently.
  std::uint64_t first_stream = 0;
  EvaluatorOptions evaluator;                   // cache_bytes is per island
  bool early_rejection = true;                  // StrategySettings::early_rejection
  std::uint64_t max_generations = 0;            // per job, 0: until the job ends
  std::function<void(const std::string&)> log;  // an island starts or leaves a job
};

struct IslandPoolReport {
  std::vector<IslandReport> runs;    // one per job an island worked on, in no particular order
  EvaluatorStats stats;              // summed over every island and job
  std::size_t peak_cache_bytes = 0;  // summed over islands (each island's largest)
  std::uint64_t evaluations() const;
};

// Runs until `stop` becomes true. An exception on one island thread stops the others and is rethrown.
IslandPoolReport run_island_pool(JobSource& source, const IslandPoolSettings& settings, const std::atomic<bool>& stop);

}  // namespace cgpip
