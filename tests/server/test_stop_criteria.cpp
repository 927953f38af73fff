#include <catch2/catch.hpp>

#include "cgpip/server/stop_criteria.hpp"

using namespace cgpip;

TEST_CASE("describe_limits says what stops a run, and that a budget of 0 is none") {
  StopCriteria s;
  s.max_evaluations = 4000;
  s.time_limit_seconds = 0;
  CHECK(describe_limits(s) == "budget 4000 evaluations");
  s.time_limit_seconds = 240;
  CHECK(describe_limits(s) == "budget 4000 evaluations, at most 240 s");
  s.max_evaluations = 0;
  CHECK(describe_limits(s) == "no evaluation budget, at most 240 s");
  // A vote's member has its share of the time left: short ones keep a decimal, long ones none.
  s.time_limit_seconds = 0.494818;
  CHECK(describe_limits(s) == "no evaluation budget, at most 0.5 s");
  s.time_limit_seconds = 59.98;
  CHECK(describe_limits(s) == "no evaluation budget, at most 60 s");
}
