#pragma once
// A whole training run in one process: the job coordinator and N local islands, with a live progress
// line, and the run's outputs written to a folder.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core/types.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/archipelago.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/job_result.hpp"

namespace cgpip {

struct TrainSettings {
  int islands = 8;
  StopCriteria stop;
  std::optional<FitnessType> fitness;  // default: mcc for masks, mae for target images
  int graph_length = kDefaultGraphLength;
  std::uint64_t seed = 1;
  std::size_t cache_mb = 1024;  // node cache for all islands together
  bool progress = true;
  // Export the best detector at the end (write_training_outputs: DIR/export/, see codegen/export_detector.hpp).
  bool export_code = true;
};

struct TrainResult {
  JobSnapshot best;
  std::vector<SyncRecord> history;
  ArchipelagoReport islands;
  FitnessType fitness = FitnessType::mcc;
};

TrainResult run_training(const Dataset& dataset, const TrainSettings& settings);

// best.json, history.csv, summary.json and the validation (or, without one, training) masks/ and
// overlays/ (Type B) or outputs/ (Type A); with settings.export_code also export/, the pruned detector as
// C++ with its graph and report. best.json records the training and validation images
// (codegen/training_images.hpp), so that `cgpip export` can prune against them later.
void write_training_outputs(const std::filesystem::path& dir, const Dataset& dataset, const TrainSettings& settings,
                            const TrainResult& result);

// The same outputs for a job of the cluster (`cgpip results`): its best is scored again on the job's
// images, exactly as the server scored it.
void write_job_results(const std::filesystem::path& dir, const JobResult& job, bool export_code, bool progress);

}  // namespace cgpip
