#include "cgpip/server/peer_limit.hpp"

#include <algorithm>

namespace cgpip {

PeerLimit::Peer& PeerLimit::find_or_add(const std::string& peer, Clock::time_point now) {
  auto it = peers_.find(peer);
  if (it != peers_.end()) return it->second;
  if (peers_.size() >= rule_.max_peers) {
    // A paused peer is kept, so that forgetting it is no way out of its pause.
    auto oldest = peers_.end();
    for (auto p = peers_.begin(); p != peers_.end(); ++p)
      if (p->second.paused_until <= now && (oldest == peers_.end() || p->second.last < oldest->second.last)) oldest = p;
    if (oldest == peers_.end())
      oldest = std::min_element(peers_.begin(), peers_.end(),
                                [](const auto& a, const auto& b) { return a.second.last < b.second.last; });
    peers_.erase(oldest);
  }
  Peer& p = peers_[peer];
  p.tokens = rule_.burst;
  p.last = now;
  return p;
}

std::optional<std::string> PeerLimit::refuse(const std::string& peer, const std::string& island,
                                             Clock::time_point now) {
  std::lock_guard lock(mutex_);
  Peer& p = find_or_add(peer, now);
  const double elapsed = std::chrono::duration<double>(now - p.last).count();
  p.tokens = std::min(rule_.burst, p.tokens + std::max(0.0, elapsed) * rule_.requests_per_second);
  p.last = std::max(p.last, now);
  std::optional<std::string> why;
  if (now < p.paused_until) {
    why = "paused for " +
          std::to_string(std::chrono::duration_cast<std::chrono::seconds>(p.paused_until - now).count() + 1) +
          " s more after " + std::to_string(rule_.strikes) + " false claims";
  } else if (!p.islands.count(island) && p.islands.size() >= rule_.islands_per_peer) {
    why = "speaks for more than " + std::to_string(rule_.islands_per_peer) + " island ids";
  } else if (p.tokens < 1) {
    why = "sends more than " + std::to_string(static_cast<long>(rule_.requests_per_second)) + " requests a second";
  }
  if (why) {
    ++refused_;
    return why;
  }
  p.islands.insert(island);
  p.tokens -= 1;
  return std::nullopt;
}

void PeerLimit::strike(const std::string& peer, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  Peer& p = find_or_add(peer, now);
  if (++p.strikes < rule_.strikes) return;
  p.strikes = 0;
  const auto pause =
      std::min<std::chrono::seconds>(rule_.max_pause, rule_.pause * (std::int64_t{1} << std::min(p.pauses, 20u)));
  ++p.pauses;
  p.paused_until = now + pause;
}

std::size_t PeerLimit::peers() const {
  std::lock_guard lock(mutex_);
  return peers_.size();
}

std::uint64_t PeerLimit::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

}  // namespace cgpip
