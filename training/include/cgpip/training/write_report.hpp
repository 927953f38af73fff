#pragma once
// A run's outputs in a folder: the detector, its scores and history, its masks and overlays, its export.

#include <filesystem>

#include "cgpip/server/job_result.hpp"
#include "cgpip/training/run_training.hpp"

namespace cgpip {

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
