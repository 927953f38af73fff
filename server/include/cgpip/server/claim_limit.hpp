#pragma once
// What an island may claim to have evaluated. A sync request carries the island's count of evaluations
// since its previous sync, and the job's budget is spent from those counts, so an unchecked count lets one
// message end a job (or, near 2^64, wrap its counter). Each island id gets a token bucket: a burst, plus
// a rate per second of wall time since that id's previous sync. A claim beyond it is cut to what the bucket
// allows, and counted.
//
// The rate is generous: one island id is one lineage on one core, which runs hundreds to a few thousand
// evaluations a second (bench_evaluator), so that honest work done while the server was away is still
// counted when it syncs again. An id not seen before is credited from the job's start in this process,
// but for at most kUnseenWindow: a server that restarted counts the islands' last minutes of work, and a
// made-up id gains no more than that. Telling real islands from forgers is DDS Security's job; this bounds
// what any one sender can do to the budget.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace cgpip {

struct ClaimRule {
  double evaluations_per_second = 50'000;  // per island id
  std::uint64_t burst = 10'000;            // allowed at once, whatever the time since the last sync
  std::chrono::seconds unseen_window{600};
  std::size_t max_islands = 4096;  // ids tracked; a new id beyond them is allowed the burst only
};

class ClaimLimit {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ClaimLimit(Clock::time_point start, ClaimRule rule = {}) : start_(start), rule_(rule) {}

  // The part of `claimed` that counts: at most what `island` may have done by `now`.
  std::uint64_t admit(const std::string& island, std::uint64_t claimed, Clock::time_point now);
  std::uint64_t clipped() const { return clipped_; }  // claims cut so far

 private:
  Clock::time_point start_;
  ClaimRule rule_;
  std::map<std::string, Clock::time_point> last_sync_;
  std::uint64_t clipped_ = 0;
};

}  // namespace cgpip
