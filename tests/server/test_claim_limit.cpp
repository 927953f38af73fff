#include <catch2/catch.hpp>

#include <cstdint>

#include "cgpip/server/claim_limit.hpp"

using namespace cgpip;
using namespace std::chrono_literals;

namespace {

const auto t0 = ClaimLimit::Clock::time_point{} + 10000s;

// Small numbers, so that the expected values can be worked out by hand.
ClaimRule small_rule() {
  ClaimRule rule;
  rule.evaluations_per_second = 1000;
  rule.burst = 100;
  rule.unseen_window = 60s;
  return rule;
}

}  // namespace

TEST_CASE("claim limit: an island may claim a burst, plus its rate for the time since its last sync") {
  ClaimLimit limit(t0, small_rule());
  // First sync, at the job's start: the burst.
  CHECK(limit.admit("a", 40, t0) == 40);
  CHECK(limit.admit("b", 5000, t0) == 100);
  CHECK(limit.clipped() == 1);
  // Two seconds later: burst + 2 s at the rate.
  CHECK(limit.admit("a", 2100, t0 + 2s) == 2100);
  CHECK(limit.admit("a", 2101, t0 + 4s) == 2100);
  CHECK(limit.clipped() == 2);
  // One message can neither end a budget nor wrap a counter.
  CHECK(limit.admit("a", UINT64_MAX, t0 + 5s) == 1100);
}

TEST_CASE("claim limit: an id first seen is credited from the job's start, for at most the unseen window") {
  ClaimRule rule = small_rule();
  rule.max_islands = 2;
  ClaimLimit limit(t0, rule);
  // Work done while a restarted server was away counts, up to the window.
  CHECK(limit.admit("old", 30'100, t0 + 30s) == 30'100);
  CHECK(limit.admit("forger", UINT64_MAX, t0 + 3600s) == 100 + 60'000);
  // Beyond the ids it tracks, a new id gets the burst only: made-up ids buy nothing.
  CHECK(limit.admit("third", UINT64_MAX, t0 + 3600s) == 100);
  CHECK(limit.admit("third", UINT64_MAX, t0 + 3601s) == 100);
  // Time that runs backwards (a claim racing another) allows the burst, not a negative amount.
  CHECK(limit.admit("old", 50, t0 + 10s) == 50);
}
