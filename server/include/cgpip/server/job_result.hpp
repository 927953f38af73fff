#pragma once
// Everything `cgpip results` needs to write a job's outputs: the job, its images, its best and its
// history. The server sends it over the network; with the database at hand it is read directly.
//
// A cluster job with the time objective has a front too, made of its accepted bests: each was verified by the
// server, whereas an island's own archive of offspring (pareto_front.hpp) never leaves the island. So it holds
// the fittest program and the faster bests on the way to it, not the fast but less fit offspring that `cgpip
// train`'s front also holds.

#include <optional>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/pareto_front.hpp"
#include "cgpip/server/job_settings.hpp"
#include "cgpip/server/job_store.hpp"

namespace cgpip {

struct JobResult {
  JobRecord record;
  JobSettings settings;
  JobProgress progress;
  std::optional<StoredBest> best;
  std::vector<SyncRecord> history;
  Dataset dataset;  // without images when loaded without them: name and kind only
  // With the time objective: the accepted bests that no other beats in both fitness and estimated time, fastest
  // first; else empty.
  std::vector<StoredBest> front;
};

JobResult load_job_result(const JobStore& store, std::int64_t id, bool with_images = true);

// The front of `bests` in fitness against estimated time per frame (program_cost.hpp), as ParetoFront keeps it;
// each point's time is estimated here, from its genome alone.
ParetoFront front_of_bests(const std::vector<StoredBest>& bests);
// The bests on that front, fastest first, with their evaluations and seconds.
std::vector<StoredBest> bests_on_front(const std::vector<StoredBest>& bests);

}  // namespace cgpip
