#include <catch2/catch.hpp>

#include <string>

#include "cgpip/server/job_state.hpp"

using namespace cgpip;

TEST_CASE("every job state reads back from the text the store and the wire keep") {
  const std::pair<JobState, const char*> all[] = {{JobState::queued, "queued"},
                                                  {JobState::running, "running"},
                                                  {JobState::done, "done"},
                                                  {JobState::cancelled, "cancelled"},
                                                  {JobState::failed, "failed"}};
  for (const auto& [state, text] : all) {
    CHECK(to_string(state) == text);
    CHECK(job_state_from_string(text) == state);
  }
  CHECK_FALSE(has_ended(JobState::queued));
  CHECK_FALSE(has_ended(JobState::running));
  CHECK(has_ended(JobState::done));
  CHECK(has_ended(JobState::cancelled));
  CHECK(has_ended(JobState::failed));
}

TEST_CASE("a text that is no job state is refused, and the error quotes it") {
  for (const std::string text : {"paused", "", "Running", "done "})
    CHECK_THROWS_MATCHES(
        job_state_from_string(text), JobStateError,
        Catch::Message("unknown job state '" + text + "' (expected queued, running, done, cancelled or failed)"));
}
