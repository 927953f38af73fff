#pragma once
// Everything `cgpip results` needs to write a job's outputs: the job, its images, its best and its
// history. The server sends it over the network; with the database at hand it is read directly.

#include <optional>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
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
};

JobResult load_job_result(const JobStore& store, std::int64_t id, bool with_images = true);

}  // namespace cgpip
