#pragma once
// Every island of a pool on one job with one coordinator, for tests that drive a coordinator (local or
// over DDS) with real islands. It goes through run_island_pool, the runner of every real island, so these
// tests check the code that runs, not a second runner beside it.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "cgpip/island/island_pool.hpp"

namespace cgpip::test {

struct SingleJob {
  int islands = 1;
  std::uint64_t seed = 1;  // island k draws from Rng::derive(seed, k), as in `cgpip train`
  int graph_length = 50;
  int sync_interval = 10;
  EvaluatorOptions evaluator;  // cache_bytes is per island
};

// Hands the one job to every island until the coordinator has told that island to stop; once it has told
// them all, the pool's stop flag is set.
class SingleJobSource : public JobSource {
 public:
  SingleJobSource(std::span<const Sample> training, FitnessType type, Coordinator& coordinator, const SingleJob& job)
      : coordinator_(coordinator), islands_(job.islands < 1 ? 1 : job.islands) {
    brief_.id = 1;
    brief_.fitness = type;
    brief_.graph_length = job.graph_length;
    brief_.sync_interval = job.sync_interval;
    brief_.seed = job.seed;
    brief_.training = std::make_shared<const std::vector<Sample>>(training.begin(), training.end());
  }

  void report(const IslandHeartbeat&) override {}
  std::optional<JobBrief> assigned(const std::string& island) override {
    std::lock_guard lock(mutex_);
    if (stopped_.count(island)) return std::nullopt;
    return brief_;
  }
  bool still_assigned(const std::string& island, std::int64_t) override {
    std::lock_guard lock(mutex_);
    return !stopped_.count(island);
  }
  Coordinator& coordinator(const std::string& island, std::int64_t) override {
    std::lock_guard lock(mutex_);
    auto& relay = relays_[island];
    if (!relay) relay = std::make_unique<Relay>(*this, island);
    return *relay;
  }
  const std::atomic<bool>& all_stopped() const { return all_stopped_; }

 private:
  struct Relay : Coordinator {
    Relay(SingleJobSource& source, std::string island) : source(source), island(std::move(island)) {}
    SyncReply sync(const SyncRequest& request) override {
      SyncReply reply = source.coordinator_.sync(request);
      if (reply.stop) source.stopped(island);
      return reply;
    }
    SingleJobSource& source;
    std::string island;
  };
  void stopped(const std::string& island) {
    std::lock_guard lock(mutex_);
    stopped_.insert(island);
    if (stopped_.size() >= static_cast<std::size_t>(islands_)) all_stopped_ = true;
  }

  Coordinator& coordinator_;
  const int islands_;
  JobBrief brief_;
  std::mutex mutex_;
  std::set<std::string> stopped_;
  std::map<std::string, std::unique_ptr<Relay>> relays_;
  std::atomic<bool> all_stopped_{false};
};

// Returns when the coordinator has told every island to stop (to cancel a run, make the coordinator say
// stop). An exception on an island thread stops the others and is rethrown here.
inline IslandPoolReport run_single_job(std::span<const Sample> training, FitnessType type, Coordinator& coordinator,
                                       const SingleJob& job) {
  SingleJobSource source(training, type, coordinator, job);
  IslandPoolSettings pool;
  pool.islands = job.islands;
  pool.evaluator = job.evaluator;
  return run_island_pool(source, pool, source.all_stopped());
}

}  // namespace cgpip::test
