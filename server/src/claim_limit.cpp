#include "cgpip/server/claim_limit.hpp"

#include <algorithm>
#include <cmath>

namespace cgpip {

std::uint64_t ClaimLimit::admit(const std::string& island, std::uint64_t claimed, Clock::time_point now) {
  auto it = last_sync_.find(island);
  Clock::time_point since = std::max(start_, now - rule_.unseen_window);
  if (it != last_sync_.end()) {
    since = it->second;
    it->second = now;
  } else if (last_sync_.size() < rule_.max_islands) {
    last_sync_.emplace(island, now);
  } else {
    since = now;
  }
  const double seconds = std::max(0.0, std::chrono::duration<double>(now - since).count());
  // Doubles up to 2^53 are exact; a larger allowance is no allowance at all, so it saturates there.
  const double allowed = std::min(static_cast<double>(rule_.burst) + rule_.evaluations_per_second * seconds, 0x1p53);
  const auto limit = static_cast<std::uint64_t>(allowed);
  if (claimed <= limit) return claimed;
  ++clipped_;
  return limit;
}

}  // namespace cgpip
