#include <catch2/catch.hpp>

#include <chrono>
#include <string>

#include "cgpip/server/peer_limit.hpp"

using namespace cgpip;
using Clock = PeerLimit::Clock;
using std::chrono::seconds;

TEST_CASE("peer limit: a sender speaks for a bounded number of island ids, others are not affected") {
  PeerRule rule;
  rule.islands_per_peer = 3;
  PeerLimit limit(rule);
  const auto t = Clock::now();
  for (int k = 0; k < 3; ++k) CHECK_FALSE(limit.refuse("a", std::to_string(k), t));
  CHECK(limit.refuse("a", "3", t).value_or("").find("more than 3 island ids") != std::string::npos);
  CHECK_FALSE(limit.refuse("a", "1", t));  // an id it already speaks for
  CHECK_FALSE(limit.refuse("b", "3", t));
  CHECK(limit.refused() == 1);
}

TEST_CASE("peer limit: requests beyond the burst wait for the rate to refill the bucket") {
  PeerRule rule;
  rule.burst = 5;
  rule.requests_per_second = 10;
  PeerLimit limit(rule);
  const auto t = Clock::now();
  for (int k = 0; k < 5; ++k) CHECK_FALSE(limit.refuse("a", "i", t));
  CHECK(limit.refuse("a", "i", t).value_or("").find("requests a second") != std::string::npos);
  // 0.25 s later, two more tokens.
  const auto later = t + std::chrono::milliseconds(250);
  CHECK_FALSE(limit.refuse("a", "i", later));
  CHECK_FALSE(limit.refuse("a", "i", later));
  CHECK(limit.refuse("a", "i", later));
}

TEST_CASE("peer limit: false claims pause a sender, twice as long each time, and the pause ends") {
  PeerRule rule;
  rule.strikes = 2;
  rule.pause = seconds(10);
  PeerLimit limit(rule);
  const auto t = Clock::now();
  limit.strike("a", t);
  CHECK_FALSE(limit.refuse("a", "i", t));  // one strike is not yet a pause
  limit.strike("a", t);
  CHECK(limit.refuse("a", "i", t + seconds(9)).value_or("").find("paused") != std::string::npos);
  CHECK_FALSE(limit.refuse("b", "i", t + seconds(9)));
  CHECK_FALSE(limit.refuse("a", "i", t + seconds(10)));
  limit.strike("a", t + seconds(11));
  limit.strike("a", t + seconds(11));
  CHECK(limit.refuse("a", "i", t + seconds(30)));  // the second pause lasts 20 s
  CHECK_FALSE(limit.refuse("a", "i", t + seconds(31)));
}

TEST_CASE("peer limit: the table of senders is bounded, and forgetting a sender does not end its pause") {
  PeerRule rule;
  rule.max_peers = 4;
  rule.strikes = 1;
  rule.pause = seconds(100);
  PeerLimit limit(rule);
  auto t = Clock::now();
  limit.strike("paused", t);
  for (int k = 0; k < 50; ++k) {
    t += std::chrono::milliseconds(10);
    limit.refuse(std::to_string(k), "i", t);
    CHECK(limit.peers() <= 4);
  }
  CHECK(limit.refuse("paused", "i", t));
}
