#pragma once
// How far to trust an MCC measured on a few images. People bring 5 to 20 images, so a detector's validation
// MCC rests on a handful of them, and another handful would give another figure: a difference of 0.01 may be
// the images and not the detector. The bootstrap says how much: draw the images again with replacement, pool
// their pixels as the score does, and see how far the MCC moves. It measures the images' share of the
// uncertainty only, the one the figure's reader cannot see; with 4 images it is itself rough.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct ScoreInterval {
  double value = 0;          // on the images as they are
  double low = 0, high = 0;  // the central 95% of the value over the redrawn sets
  int resamples = 0;
  std::size_t images = 0;
};

inline constexpr int kDefaultResamples = 10000;

// The pooled MCC of per_image (one confusion per image), and its interval over the images redrawn. The draws
// come from `seed` (cgpip::Rng), so an interval is the same on every machine. Throws std::invalid_argument for
// no images or fewer than 1 resample.
ScoreInterval mcc_interval(const std::vector<Confusion>& per_image, int resamples = kDefaultResamples,
                           std::uint64_t seed = 1);

// A comparison on the same images: the mean over `runs` of each run's pooled MCC minus the baseline's, with
// each redrawn set of images scored by both (a paired bootstrap). runs[r][i] and baseline[i] are confusions on
// image i. Throws std::invalid_argument when a run scored other images than the baseline, or there are none.
ScoreInterval paired_mcc_interval(const std::vector<std::vector<Confusion>>& runs,
                                  const std::vector<Confusion>& baseline, int resamples = kDefaultResamples,
                                  std::uint64_t seed = 1);

// Whether a paired interval tells its two sides apart: "above", "below" or "not told apart".
const char* reading(const ScoreInterval& difference);

}  // namespace cgpip
