#pragma once
// How sure a table's "cgpip beats the baseline" is, given which images happened to be the validation images.
// With 4 to 10 validation images a task's MCC moves with the draw of those images as much as with the
// method: a difference of 0.01 on 10 images may be the images. The paired bootstrap answers that: draw the
// validation images again with replacement, score cgpip's runs and the baseline on the same draw, and see how
// far the difference between them moves. It measures the images' share of the uncertainty only; the runs are
// the runs made (their own spread is in the table beside it).

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cgpip/genome/rng.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip::bench {

struct PairedInterval {
  double difference = 0;     // on the images as drawn: mean over runs of each run's pooled MCC − the baseline's
  double low = 0, high = 0;  // the central 95% of that difference over the resamples
  int resamples = 0;
  std::size_t images = 0;
};

// The pooled MCC of the images at `draw` (indices into per_image, repeats counted again).
inline double pooled_mcc(const std::vector<Confusion>& per_image, const std::vector<std::size_t>& draw) {
  Confusion sum;
  for (const std::size_t i : draw) sum += per_image[i];
  return sum.mcc();
}

// runs[r][i]: run r's confusion on validation image i; baseline[i]: the baseline's on the same image. Every run
// must score the same images, in the same order, as the baseline. Throws std::invalid_argument otherwise, or
// when there are no runs, no images or fewer than 1 resample.
inline PairedInterval paired_bootstrap(const std::vector<std::vector<Confusion>>& runs,
                                       const std::vector<Confusion>& baseline, int resamples, std::uint64_t seed) {
  const std::size_t n = baseline.size();
  if (runs.empty() || n == 0 || resamples < 1) throw std::invalid_argument("paired_bootstrap: nothing to resample");
  for (const auto& r : runs)
    if (r.size() != n) throw std::invalid_argument("paired_bootstrap: a run scored other images than the baseline");
  const auto difference = [&](const std::vector<std::size_t>& draw) {
    double mean = 0;
    for (const auto& r : runs) mean += pooled_mcc(r, draw);
    return mean / static_cast<double>(runs.size()) - pooled_mcc(baseline, draw);
  };
  std::vector<std::size_t> draw(n);
  for (std::size_t i = 0; i < n; ++i) draw[i] = i;
  PairedInterval out;
  out.difference = difference(draw);
  out.resamples = resamples;
  out.images = n;
  Rng rng(seed);
  std::vector<double> d(static_cast<std::size_t>(resamples));
  for (double& x : d) {
    for (std::size_t& i : draw) i = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(n) - 1));
    x = difference(draw);
  }
  std::sort(d.begin(), d.end());
  // Percentile interval: the values at ranks 2.5% and 97.5% of the sorted resamples.
  const auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(resamples - 1) + 0.5);
    return d[std::min(k, d.size() - 1)];
  };
  out.low = at(0.025);
  out.high = at(0.975);
  return out;
}

}  // namespace cgpip::bench
