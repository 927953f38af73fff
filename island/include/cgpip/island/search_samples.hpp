#pragma once
// The images a job's evolution runs on, and those it holds out to choose what it returns (search_settings.hpp).
// Made from the training images and the job's seed alone, so the server, which checks every claim, and every
// island, wherever it runs, make the same sets from the same shards.

#include <cstdint>
#include <span>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/search_settings.hpp"

namespace cgpip {

struct SearchSamples {
  // The training images minus the held-out ones, then their photometric copies, then their mirror copies.
  std::vector<Sample> evolution;
  std::vector<Sample> selection;  // held out; empty when selection_share is 0 or there are fewer than 3 images
};

// Holds out round(share · n) images (at least 1, and always leaving 2) chosen by the seed; copies each of the
// others `augment` times with a change drawn from the seed: gain 0.75..1.25, shift −30..30, noise sigma 0..6;
// then mirrors each of them `mirror` times (left-right, upside down, both).
SearchSamples search_samples(std::span<const Sample> training, const SearchSettings& settings, std::uint64_t seed);

}  // namespace cgpip
