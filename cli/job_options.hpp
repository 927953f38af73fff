#pragma once
// The options that `cgpip train` and `cgpip submit` share: which images, and how the job runs.

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/search_settings.hpp"
#include "cgpip/server/stop_criteria.hpp"

namespace cgpip {

struct DatasetArgs {
  std::string folder;
  std::string resize;
  std::string prefix;
  std::size_t train_count = 0;
  std::optional<std::size_t> validation_count;
};

struct JobArgs {
  StopCriteria stop;
  std::string fitness;  // empty: from the dataset
  int graph_length = 50;
  std::uint64_t seed = 1;
  // The search: a preset, then any lever set on its own over it.
  std::string preset = "default";
  std::optional<std::string> endpoints, parsimony, per_image;
  std::string objectives = "quality";
  std::optional<int> augment;
  std::optional<int> mirror;
  std::optional<double> selection_share, parsimony_price;
  std::optional<std::uint64_t> restart_after;
  bool ap50 = false;
};

void add_dataset_options(CLI::App& cmd, DatasetArgs& args);
void add_job_options(CLI::App& cmd, JobArgs& args);

// Loads the dataset as the options say (half of the images kept for validation when there is no
// validation/ folder), prints its warnings and a one-line description.
Dataset load_dataset_args(const DatasetArgs& args);
// The fitness type: the one asked for, or mcc for masks and mae for target images.
FitnessType fitness_of(const JobArgs& args, const Dataset& dataset);
// The search settings the options ask for.
SearchSettings search_of(const JobArgs& args);

}  // namespace cgpip
