#pragma once
// What one sender of sync requests may make the server do, whatever island ids it writes into them. The
// claim rule (claim_limit.hpp) bounds each island id, but an id is only a string in a message: one peer
// that makes up thousands of ids would get thousands of budgets, and each false "better" claim costs the
// server a verification (an evaluation on every training image). So the transport names the sender (the
// DDS participant, which DDS Security authenticates), and this bounds, per sender:
//   - the island ids it may speak for;
//   - its requests per second (a token bucket);
//   - its refused claims: after a few, it is not served for a while, twice as long each time.
// Honest islands make no refused claims: the server re-evaluates with the same code and images.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace cgpip {

struct PeerRule {
  std::size_t islands_per_peer = 256;  // a process runs one island a core, far fewer than this
  double requests_per_second = 2000;   // an island syncs every 10 generations, a few times a second
  double burst = 4000;
  std::uint32_t strikes = 3;  // refused claims before a pause
  std::chrono::seconds pause{30};
  std::chrono::seconds max_pause{3600};
  std::size_t max_peers = 1024;  // tracked; the one seen longest ago is forgotten for a new one
};

class PeerLimit {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PeerLimit(PeerRule rule = {}) : rule_(rule) {}

  // Nothing when `peer` may send a request for `island` at `now`; else why not (for the log and the count).
  std::optional<std::string> refuse(const std::string& peer, const std::string& island, Clock::time_point now);
  // A claim of `peer` that the coordinator found false.
  void strike(const std::string& peer, Clock::time_point now);

  std::size_t peers() const;
  std::uint64_t refused() const;

 private:
  struct Peer {
    std::set<std::string> islands;
    double tokens = 0;
    Clock::time_point last;
    std::uint32_t strikes = 0, pauses = 0;
    Clock::time_point paused_until{};
  };
  Peer& find_or_add(const std::string& peer, Clock::time_point now);

  PeerRule rule_;
  mutable std::mutex mutex_;  // the transport's reader thread asks, its workers strike
  std::map<std::string, Peer> peers_;
  std::uint64_t refused_ = 0;
};

}  // namespace cgpip
