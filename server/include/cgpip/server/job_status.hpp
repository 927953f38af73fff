#pragma once
// What `cgpip status` shows of a job: Cluster::status gives it, the transport carries it (as the JSON
// that `cgpip status --json` prints) and the command formats it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/server/job_state.hpp"

namespace cgpip {

struct JobStatus {
  std::int64_t id = 0;
  std::string name;
  JobState state = JobState::queued;
  nlohmann::json settings = nlohmann::json::object();  // as stored, also when they no longer parse (failed)
  std::size_t shards = 0;
  std::uint64_t evaluations = 0;
  double seconds = 0;
  std::optional<double> best_fitness;  // none before the first accepted best
  // MCC (Type B) or mean absolute error (Type A) of the best; NaN when undefined (no validation images).
  double training_score = 0, validation_score = 0;
  std::uint64_t rejected_claims = 0;
  std::string stop_reason;
  std::vector<std::string> islands;  // the ids of the islands working on it now
};

}  // namespace cgpip
