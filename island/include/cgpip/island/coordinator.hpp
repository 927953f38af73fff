#pragma once
// What an island needs from the server, and nothing more: the thesis' sync. Every few generations an
// island offers its best individual; the coordinator keeps the better of the two and answers with its
// own when that one is better. Plain values only, so a network transport can carry this unchanged.

#include <cstdint>
#include <optional>
#include <string>

#include "cgpip/genome/genome.hpp"

namespace cgpip {

struct SyncRequest {
  std::string island;                 // sender id, for logs and for rejecting false claims
  Genome best;                        // the island's best (its parent)
  double fitness = 1.0;               // the island's claim for it
  std::uint64_t new_evaluations = 0;  // evaluations since the island's previous sync
};

struct SyncReply {
  std::optional<Genome> better;  // the coordinator's best, when it is better than the offer
  double better_fitness = 1.0;
  bool stop = false;  // the job is over: target, budget or time reached, or cancelled
  // False when no coordinator answered (a server away, a reply lost): the island then claims these
  // evaluations again at its next sync, so that work done while the server is away still counts.
  bool answered = true;
  // The coordinator found the claim false: a fitness it did not measure, or a genome unfit for the job. An
  // honest island never gets this (a count of evaluations cut by the claim rule is not one: an island back
  // from a long outage may claim more than the rule counts); a transport may hold it against the sender.
  bool refused_claim = false;
};

class Coordinator {
 public:
  virtual ~Coordinator() = default;
  // Called concurrently by islands on different threads.
  virtual SyncReply sync(const SyncRequest& request) = 0;
};

}  // namespace cgpip
