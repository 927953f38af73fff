#pragma once
// What a finished (or stopped) job is, as far as its outputs tell: the images, the settings the outputs
// record, the best individual with its scores, the history of syncs, and the islands' own report when the
// islands ran in this process. `cgpip train` makes one from its run, `cgpip results` from a cluster job,
// and write_report.hpp writes either the same way.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/island_pool.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/job_result.hpp"
#include "cgpip/training/run_training.hpp"

namespace cgpip {

struct ReportSettings {
  int islands = 0;  // islands of this process; 0 for a cluster job, whose islands come and go
  int graph_length = kDefaultGraphLength;
  std::uint64_t seed = 1;
  StopCriteria stop;
  std::size_t cache_mb = 0;
  SearchSettings search;
};

struct TrainingReport {
  Dataset dataset;  // the images the best was scored on; best.json names them
  ReportSettings settings;
  FitnessType fitness = FitnessType::mcc;
  JobSnapshot best;
  std::vector<SyncRecord> history;
  std::optional<IslandPoolReport> islands;  // only when the islands ran in this process
  // A cluster job with the time objective: the front of its accepted bests (job_result.hpp). A run of this
  // process has its islands' fronts in `islands` instead.
  std::optional<ParetoFront> job_front;
  // A vote (`cgpip train --vote N`): each member's run, in order, and the quorum; best and history above are then
  // the first member's. Empty for one detector.
  struct VoteMember {
    std::uint64_t seed = 0;
    JobSnapshot best;
    std::vector<SyncRecord> history;
  };
  std::vector<VoteMember> vote;
  int quorum = 1;
  // The members ran this many at a time, in order (vote_totals): 1 for `cgpip train`, all for a cluster's jobs.
  int members_at_once = 1;
};

// The report of a run of this process.
TrainingReport training_report(const Dataset& dataset, const TrainSettings& settings, TrainResult result);

// The report of a cluster job. Its images are written as a dataset folder at `images_root`, since they
// may exist nowhere else on this machine; the report's dataset is that folder, so best.json names it and
// `cgpip export` can prune against it later. The best is scored again on them, exactly as the server
// scored it, and the counters are the job's.
TrainingReport job_report(const JobResult& job, const std::filesystem::path& images_root);

// The job's best scored again on `images` (a report's images, as job_report saved them), exactly as the server
// scored it, with the job's counters.
JobSnapshot rescored_job(const JobResult& job, const Dataset& images);

}  // namespace cgpip
