#pragma once
// Where a job is in its life. The store keeps these as text (`sqlite3 jobs.db` shows them), and status
// and results carry the same text over the network, so the names below are a file and wire format.

#include <stdexcept>
#include <string_view>

namespace cgpip {

// queued: stored, not started yet. failed: its stored settings could not be read, so it never resumes.
enum class JobState { queued, running, done, cancelled, failed };

class JobStateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string_view to_string(JobState state);
// The inverse of to_string; any other text is a JobStateError that quotes it.
JobState job_state_from_string(std::string_view text);

// Done, cancelled or failed: nothing will run it again.
constexpr bool has_ended(JobState state) { return state != JobState::queued && state != JobState::running; }

}  // namespace cgpip
