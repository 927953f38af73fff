#pragma once
// A whole training run in one process: the job coordinator and N local islands, with a live progress
// line. write_report.hpp writes its outputs.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/island/island_pool.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/job_store.hpp"

namespace cgpip {

class Cluster;

struct TrainSettings {
  int islands = 8;
  StopCriteria stop;
  std::optional<FitnessType> fitness;  // default: mcc for masks, mae for target images
  int graph_length = kDefaultGraphLength;
  std::uint64_t seed = 1;
  SearchSettings search;        // the thesis' search unless set (`cgpip train` sets its --preset)
  std::size_t cache_mb = 1024;  // node cache for all islands together
  bool early_rejection = true;  // StrategySettings::early_rejection: the same run, fewer images evaluated
  bool progress = true;         // a live progress line on stderr
  // Called with the run's cluster once its job is submitted, e.g. to serve a dashboard of it; what it returns
  // is kept until the run ends, and let go before the cluster.
  std::function<std::shared_ptr<void>(Cluster&)> observe;
  // A vote (genome/vote.hpp) of this many detectors, each from a search of its own that exchanges no best with
  // the others, run one after the other on all the islands, each with an equal share of the evaluations and of the
  // time that the members before it left. 1: one detector.
  int vote = 1;
  int quorum = 0;  // a pixel is the object where at least this many members mark it; 0: half_quorum(vote)
};

// `cgpip train`'s vote where it can vote (train_command.cpp): chosen on the training halves of the shared tasks.
inline constexpr int kDefaultVote = 4;

// Member k's seed: the run's own for the first, and a stream derived from it for each other, so that the members of
// runs with neighbouring seeds are not each other's.
std::uint64_t vote_member_seed(std::uint64_t seed, int member);
// Member k's share of `total` evaluations split among `members`; the first ones take the remainder.
std::uint64_t vote_member_budget(std::uint64_t total, int members, int member);

struct TrainResult {
  JobSnapshot best;
  std::vector<SyncRecord> history;
  std::vector<StoredBest> bests;  // every accepted best in order, with its evaluations and seconds
  IslandPoolReport islands;
  FitnessType fitness = FitnessType::mcc;
  // A vote: each member's run, in order, and the quorum; best, history and bests above are then the first
  // member's, and islands the counters of them all. Empty for one detector. A run stopped early holds the members
  // trained until then.
  std::vector<TrainResult> vote;
  int quorum = 1;
};

// The detector a run trained: its best, or with a vote the vote of its members' bests.
Vote trained_vote(const TrainResult& result);
// The vote of these members' bests (their runs' snapshots, in order).
Vote vote_of_bests(const std::vector<const JobSnapshot*>& members, int quorum, FitnessType type);
// What a vote's members counted together, where they ran in groups of `at_once` at a time, one group after the
// other (`cgpip train`: 1, a member at a time; a cluster's member jobs: all at once). Evaluations, syncs and rejected
// claims add up; seconds are the groups' added up, each group's its longest member's. The last improvement is the
// last group's latest, after the groups before it (its evaluations: theirs, and the group's members' at their
// bests). The stop reason is the last member's; the rest is the first member's.
JobSnapshot vote_totals(const std::vector<const JobSnapshot*>& members, int at_once = 1);

// Runs until a stop criterion is met (each member of a vote until its share is spent), or `stop` becomes true: the job is then cancelled as "interrupted"
// and the result holds its best so far. A library must leave signals to its program, so the caller
// decides what sets `stop` (`cgpip train`: SIGINT and SIGTERM).
TrainResult run_training(const Dataset& dataset, const TrainSettings& settings, const std::atomic<bool>& stop);

}  // namespace cgpip
