#pragma once
// A whole training run in one process: the job coordinator and N local islands, with a live progress
// line. write_report.hpp writes its outputs.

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

}  // namespace cgpip
