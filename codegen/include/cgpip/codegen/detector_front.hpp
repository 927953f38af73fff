#pragma once
// The quality-against-time front of a run with --objectives quality,time, as `cgpip train` writes it (front.json,
// front.svg) and `cgpip export --max-ms` reads it. The search ranks programs by an estimated time
// (genome/program_cost.hpp); every point here is also timed for real after the run, on this machine, and the
// choice by a time budget reads the measured time and the training fitness: never the validation images.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/detector.hpp"
#include "cgpip/island/pareto_front.hpp"

namespace cgpip::codegen {

struct FrontEntry {
  Detector detector;
  double training_fitness = 1.0;         // on the training images as given; lower is better
  std::optional<double> training_mcc;    // Type B
  std::optional<double> validation_mcc;  // shown beside, never used to choose
  double estimated_ms = 0;               // the search's estimate of the operations at 320x240
  double measured_ms = 0;                // the whole filter (planes, operations, endpoint) at `size`, one core
  int operations = 0;
  cv::Size size;  // of the timed frames
};

inline constexpr std::size_t kMaxFrontEntries = 256;
inline constexpr std::uintmax_t kMaxFrontFileBytes = 32u << 20;

// The entries of a run's front: scored on the dataset's images with the polarity training gives each, and timed
// side by side on its first training image at that image's size. Fastest (by measurement) first.
std::vector<FrontEntry> front_entries(const ParetoFront& front, const Dataset& dataset, FitnessType type,
                                      double timing_seconds = 1.0);

nlohmann::json front_to_json(std::span<const FrontEntry> entries);
// Refuses, naming the cause, a file larger than kMaxFrontFileBytes, more than kMaxFrontEntries entries, or an
// entry that is not a valid detector with finite non-negative times (genome_json.hpp's checks apply).
std::vector<FrontEntry> front_from_json(const nlohmann::json& json);
void save_front(const std::filesystem::path& file, std::span<const FrontEntry> entries);
std::vector<FrontEntry> load_front(const std::filesystem::path& file);

// The entry a frame budget picks: the lowest training fitness among those measured within `max_ms` (the faster
// of equals). nullopt when none is.
std::optional<std::size_t> pick_by_time(std::span<const FrontEntry> entries, double max_ms);

// A scatter plot: measured time per frame across, training quality (MCC, or mean absolute error) up, the
// validation MCC as hollow marks beside; `chosen` is ringed.
std::string front_svg(std::span<const FrontEntry> entries, std::optional<std::size_t> chosen = std::nullopt);

}  // namespace cgpip::codegen
