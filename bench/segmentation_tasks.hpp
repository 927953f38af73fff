#pragma once
// The shared segmentation tasks as the benchmarks load them, their inner folds, and the names their saved
// detectors get: one definition, so that a tool re-scoring saved detectors splits and names as the runs did.

#include <string>
#include <vector>

#include "cgpip/datasets/dataset.hpp"

namespace cgpip::bench {

struct Task {
  std::string label, folder, prefix;
};

inline const std::vector<Task> kSegmentationTasks = {{"weizmann_horse", "weizmann_horse", ""},
                                                     {"dsb2018 stained", "dsb2018_nuclei", "stain_"},
                                                     {"dsb2018 fluorescence", "dsb2018_nuclei", "fluo_"},
                                                     {"magnetic_tile blowhole", "magnetic_tile", "blowhole_"},
                                                     {"magnetic_tile break", "magnetic_tile", "break_"},
                                                     {"magnetic_tile crack", "magnetic_tile", "crack_"},
                                                     {"magnetic_tile fray", "magnetic_tile", "fray_"},
                                                     {"magnetic_tile uneven", "magnetic_tile", "uneven_"}};

// The inner protocol: the training images in two halves, each trained on and scored on in turn. Fold 0 trains on
// the first half and holds out the second; run r (from 1) uses fold (r - 1) % 2, so every training image is held
// out by some runs and no validation image is used.
inline std::vector<Dataset> inner_folds(const Dataset& d) {
  const auto half = static_cast<std::ptrdiff_t>((d.train.size() + 1) / 2);
  Dataset a = d, b = d;
  a.validation.assign(d.train.begin() + half, d.train.end());
  a.train.assign(d.train.begin(), d.train.begin() + half);
  b.validation.assign(d.train.begin(), d.train.begin() + half);
  b.train.assign(d.train.begin() + half, d.train.end());
  return {std::move(a), std::move(b)};
}

// The file a run's best is saved to: "<task>[_<search>]_seed<r>.json", spaces and '+' made '_'.
inline std::string genome_file(const std::string& task, const std::string& search, int seed) {
  std::string stem = task + (search.empty() ? "" : "_" + search);
  for (char& ch : stem)
    if (ch == ' ' || ch == '+') ch = '_';
  return stem + "_seed" + std::to_string(seed) + ".json";
}

}  // namespace cgpip::bench
