#include "cgpip/server/job_state.hpp"

#include <string>

namespace cgpip {

namespace {

constexpr JobState kAll[] = {JobState::queued, JobState::running, JobState::done, JobState::cancelled,
                             JobState::failed};

}  // namespace

std::string_view to_string(JobState state) {
  switch (state) {
    case JobState::queued:
      return "queued";
    case JobState::running:
      return "running";
    case JobState::done:
      return "done";
    case JobState::cancelled:
      return "cancelled";
    case JobState::failed:
      return "failed";
  }
  return "?";
}

JobState job_state_from_string(std::string_view text) {
  for (const JobState s : kAll)
    if (text == to_string(s)) return s;
  // Quoted whole, for a store someone edited by hand; the transport reads untrusted text and names
  // the field instead of passing this on.
  throw JobStateError("unknown job state '" + std::string(text) +
                      "' (expected queued, running, done, cancelled or failed)");
}

}  // namespace cgpip
