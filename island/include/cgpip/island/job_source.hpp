#pragma once
// What a pool of islands needs from whoever hands out work, and nothing more: which job an island works
// on, that job's training images, and the job's coordinator for the sync. The in-process server
// (server/cluster.hpp) is a JobSource; so is the DDS client of a remote server (transport/). Islands
// therefore run the same code whether the server is a function call or a network away.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/coordinator.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/search_settings.hpp"

namespace cgpip {

// A job as an island sees it.
struct JobBrief {
  std::int64_t id = 0;
  FitnessType fitness = FitnessType::mcc;
  int graph_length = 50;
  int sync_interval = 10;
  std::uint64_t seed = 1;
  SearchSettings search;
  // The images to evolve on: search_samples(...).evolution of the job's training images, never empty.
  std::shared_ptr<const std::vector<Sample>> training;
};

// An island's news for the server: it is alive, and what it is doing.
struct IslandHeartbeat {
  std::string island;
  std::int64_t job = 0;           // 0: idle
  std::uint64_t evaluations = 0;  // on its current job
  double fitness = 1.0;
  // measure_island_speed() of its thread (island_speed.hpp): what the island is worth when jobs share islands.
  // 0: not measured, counted as a typical island.
  double speed = 0;
};

class JobSource {
 public:
  virtual ~JobSource() = default;
  // Called by every island at least once a second, also while idle; a silent island is taken for dead.
  virtual void report(const IslandHeartbeat& heartbeat) = 0;
  // The job the island should work on now, once its training images are all here; nullopt: wait.
  virtual std::optional<JobBrief> assigned(const std::string& island) = 0;
  // Cheap, called every generation: false once the island should leave `job` (done, cancelled, moved).
  virtual bool still_assigned(const std::string& island, std::int64_t job) = 0;
  // The coordinator `island` syncs with for `job`; valid while the source lives. One per island, so
  // that islands never wait for each other's round trips (a network source may take seconds to give
  // up on a server that is away).
  virtual Coordinator& coordinator(const std::string& island, std::int64_t job) = 0;
};

}  // namespace cgpip
